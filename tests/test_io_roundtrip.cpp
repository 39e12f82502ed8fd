// Round trips through every format: vertices, cells and regions come back (attributes where the
// format holds them); shared meshes read with the expected counts.
#include <QElapsedTimer>

#include <vtkNew.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cmath>

#include "core/errors.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/vtk_grid.h"
#include "core/io/poly_io.h"
#include "core/quality.h"
#include "core/sample_meshes.h"
#include "test_support.h"

using namespace amesh;
using io::MeshFormat;

Q_DECLARE_METATYPE(amesh::io::MeshFormat)

namespace {

// A vertex colour attribute (RGBA bytes) whose red channel varies with the vertex id.
void add_colour(Mesh& m, int modulus, std::array<double, 3> gba) {
  Attribute colour{kColourAttribute, 4, {}};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    colour.values.insert(colour.values.end(), {double(v % static_cast<std::size_t>(modulus)), gba[0], gba[1], gba[2]});
  }
  m.set_vertex_attribute(colour);
}

Mesh tet_mesh() {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = 3;
  Mesh m = box_tetrahedra(p);
  m.set_cell_attribute({"quality", 1, cell_quality(m)});
  add_colour(m, 256, {10, 20, 255});
  return m;
}

Mesh triangle_mesh_2d() {
  SquareSampleParams p;
  p.nx = p.ny = 5;
  Mesh m = square_triangles(p);
  for (std::size_t c = 0; c < m.cell_count(); ++c) m.regions.push_back(static_cast<Index>(c % 3 + 1));
  return m;
}

Mesh surface_mesh() {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = 2;
  Mesh m = hull(box_tetrahedra(p));
  m.cell_attributes.clear();
  add_colour(m, 200, {0, 255, 128});
  return m;
}

Mesh segment_mesh() {
  SquareSampleParams p;
  p.nx = p.ny = 3;
  Mesh m = hull(square_triangles(p));
  m.cell_attributes.clear();
  m.regions.resize(m.cell_count());
  for (std::size_t c = 0; c < m.cell_count(); ++c) m.regions[c] = static_cast<Index>(c % 2 + 5);
  return m;
}

Mesh by_name(const QString& name) {
  if (name == "tets") return tet_mesh();
  if (name == "triangles2d") return triangle_mesh_2d();
  if (name == "surface") return surface_mesh();
  return segment_mesh();
}

std::array<double, 3> vertex(const Mesh& m, Index v) {
  std::array<double, 3> x{0, 0, 0};
  for (int c = 0; c < m.dimension; ++c)
    x[static_cast<std::size_t>(c)] =
        m.points[static_cast<std::size_t>(v) * static_cast<std::size_t>(m.dimension) + static_cast<std::size_t>(c)];
  return x;
}

}  // namespace

class TestIoRoundTrip : public QObject {
  Q_OBJECT
 private slots:
  // Gmsh writes binary files in its machine's byte order and with its size_t: a big-endian 4.1
  // file with 4-byte size_t (made here byte by byte) reads as the same triangle with its region.
  void msh41_binary_big_endian_with_4_byte_sizes() {
    std::string b = "$MeshFormat\n4.1 1 4\n";
    auto be = [&](auto value) {
      unsigned char bytes[sizeof value];
      std::memcpy(bytes, &value, sizeof value);
      for (std::size_t i = sizeof value; i-- > 0;) b += static_cast<char>(bytes[i]);
    };
    using i32 = std::int32_t;
    using u32 = std::uint32_t;
    be(i32{1});
    b += "\n$EndMeshFormat\n$Entities\n";
    for (u32 count : {0u, 0u, 1u, 0u}) be(count);
    be(i32{7});  // surface 7
    for (double x : {0.0, 0.0, 0.0, 1.0, 1.0, 0.0}) be(x);
    be(u32{1});
    be(i32{42});  // physical 42
    be(u32{0});
    b += "\n$EndEntities\n$Nodes\n";
    for (u32 v : {1u, 3u, 10u, 12u}) be(v);
    be(i32{2});
    be(i32{7});
    be(i32{0});
    be(u32{3});
    for (u32 tag : {10u, 11u, 12u}) be(tag);
    for (double x : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) be(x);
    b += "\n$EndNodes\n$Elements\n";
    for (u32 v : {1u, 1u, 5u, 5u}) be(v);
    be(i32{2});
    be(i32{7});
    be(i32{2});  // triangle
    be(u32{1});
    for (u32 v : {5u, 12u, 10u, 11u}) be(v);
    b += "\n$EndElements\n";
    test::TempDir dir;
    const std::string path = dir.file("be.msh");
    std::ofstream(path, std::ios::binary) << b;
    const Mesh m = io::read_mesh(path);
    QCOMPARE(m.dimension, 2);
    QCOMPARE(m.cell_count(), std::size_t{1});
    QCOMPARE(m.cells, (std::vector<Index>{2, 0, 1}));
    QCOMPARE(m.regions, (std::vector<Index>{42}));
    QCOMPARE(m.points[2], 1.0);
  }

  // Issue 12.7: a failed write destroyed the old file at the target (it was truncated first).
  void a_failed_write_leaves_the_old_file_intact() {
    test::TempDir dir;
    const std::string target = dir.file("out.off");
    const Mesh surface = hull(box_tetrahedra({}));
    io::write_mesh(surface, target);
    std::string before = test::file_bytes(target);
    QVERIFY(!before.empty());
    // OFF cannot hold tetrahedra: the writer fails after the write began.
    QVERIFY_THROWS_EXCEPTION(Error, io::write_mesh(box_tetrahedra({}), target));
    std::string after = test::file_bytes(target);
    QVERIFY(after == before);
    // No hidden folder is left behind, and the message names the target's folder.
    for (const auto& entry : std::filesystem::directory_iterator(dir.file("")))
      QVERIFY2(entry.path().filename() == "out.off", entry.path().c_str());
    try {
      io::write_mesh(box_tetrahedra({}), target);
    } catch (const Error& e) {
      QVERIFY2(std::string(e.what()).find(".amesh-write") == std::string::npos, e.what());
    }
    // A missing folder is named.
    try {
      io::write_mesh(surface, dir.file("no/such/folder/x.off"));
      QFAIL("wrote into a missing folder");
    } catch (const FileError& e) {
      QVERIFY2(std::string(e.what()).find("does not exist") != std::string::npos, e.what());
    }
    // TetGen's two files arrive together.
    io::write_mesh(box_tetrahedra({}), dir.file("t.node"), io::MeshFormat::TetGen);
    QCOMPARE(io::read_mesh(dir.file("t.ele")).cell_count(), box_tetrahedra({}).cell_count());
  }

  // Issue 12.6: legacy VTK BINARY files in the classic layout (CELLS n size), as VTK 9.1's own
  // writer makes them for version 4.2 (and 3.0, the same layout), were rejected; the 5.1 layout
  // and ASCII worked. Written here by VTK's vtkUnstructuredGridWriter, read back by ours. Issue
  // 28.13: with component names and information keys on the arrays (as a grid read from any
  // .vtu has them), VTK writes METADATA blocks, which were refused as an unknown section.
  void reads_what_vtks_legacy_writer_writes() {
    test::TempDir dir;
    for (const Mesh& m : {box_tetrahedra({}), square_triangles({})}) {
      vtkSmartPointer<vtkUnstructuredGrid> grid = io::mesh_to_grid(m);
      vtkDataArray* points = grid->GetPoints()->GetData();
      points->SetComponentName(0, "x");
      points->GetRange(-1);  // (stores the L2 norm range as an information key)
      if (vtkDataArray* regions = grid->GetCellData()->GetArray("region")) {
        regions->SetComponentName(0, "region id");
        regions->GetRange(-1);
      }
      for (int version : {42, 51, 30}) {
        for (bool binary : {true, false}) {
          const std::string path = dir.file("v" + std::to_string(version) + (binary ? "b" : "a") + ".vtk");
          vtkNew<vtkUnstructuredGridWriter> w;
          w->SetInputData(grid);
          w->SetFileName(path.c_str());
          if (binary)
            w->SetFileTypeToBinary();
          else
            w->SetFileTypeToASCII();
          w->SetFileVersion(version == 51 ? 51 : 42);
          QVERIFY(w->Write());
          if (version == 30) {
            // VTK 9.1 writes no 3.0 header; 3.0 files have the 4.2 layout: change the header.
            std::string bytes = test::file_bytes(path);
            const auto at = bytes.find("Version 4.2");
            QVERIFY(at != std::string::npos);
            bytes.replace(at, 11, "Version 3.0");
            std::ofstream(path, std::ios::binary) << bytes;
          }
          Mesh back;
          try {
            back = io::read_mesh(path);
          } catch (const Error& e) {
            QFAIL((std::to_string(version) + (binary ? " binary: " : " ascii: ") + e.what()).c_str());
          }
          QCOMPARE(back.cell_count(), m.cell_count());
          QCOMPARE(back.cells, m.cells);
          QCOMPARE(back.vertex_count(), m.vertex_count());
          // Binary files carry the doubles exactly; VTK's ASCII writer prints about 9 digits.
          for (std::size_t i = 0; i < m.points.size(); ++i)
            QVERIFY(binary ? back.points[i] == m.points[i]
                           : std::fabs(back.points[i] - m.points[i]) <= 1e-7 * std::max(1.0, std::fabs(m.points[i])));
          QCOMPARE(back.regions, m.regions);
        }
      }
    }
  }

  void round_trip_data() {
    QTest::addColumn<QString>("mesh");
    QTest::addColumn<MeshFormat>("format");
    QTest::addColumn<QString>("extension");
    QTest::addColumn<bool>("regions");
    QTest::addColumn<bool>("attributes");
    QTest::addColumn<bool>("renumbers");  // vertices merged by coordinates (STL)
    QTest::addColumn<double>("tolerance");
    struct Row {
      const char* mesh;
      MeshFormat format;
      const char* ext;
      bool regions, attributes, renumbers;
      double tolerance;
    };
    const Row rows[] = {
        {"tets", MeshFormat::Vtu, ".vtu", true, true, false, 0},
        {"tets", MeshFormat::VtkLegacy, ".vtk", true, true, false, 0},
        {"tets", MeshFormat::Msh22, ".msh", true, false, false, 0},
        {"tets", MeshFormat::Msh41, ".msh", true, false, false, 0},
        {"tets", MeshFormat::Msh22Binary, ".msh", true, false, false, 0},
        {"tets", MeshFormat::Msh41Binary, ".msh", true, false, false, 0},
        {"tets", MeshFormat::TetGen, ".ele", true, false, false, 0},
        {"tets", MeshFormat::Medit, ".mesh", true, false, false, 0},
        {"triangles2d", MeshFormat::Vtu, ".vtu", true, false, false, 0},
        {"triangles2d", MeshFormat::VtkLegacy, ".vtk", true, false, false, 0},
        {"triangles2d", MeshFormat::Msh22, ".msh", true, false, false, 0},
        {"triangles2d", MeshFormat::Msh41, ".msh", true, false, false, 0},
        {"triangles2d", MeshFormat::Msh22Binary, ".msh", true, false, false, 0},
        {"triangles2d", MeshFormat::Msh41Binary, ".msh", true, false, false, 0},
        {"triangles2d", MeshFormat::TetGen, ".node", true, false, false, 0},
        {"triangles2d", MeshFormat::Medit, ".mesh", true, false, false, 0},
        {"surface", MeshFormat::Vtu, ".vtu", true, true, false, 0},
        {"surface", MeshFormat::VtkLegacy, ".vtk", true, true, false, 0},
        {"surface", MeshFormat::Msh41, ".msh", true, false, false, 0},
        {"surface", MeshFormat::Msh41Binary, ".msh", true, false, false, 0},
        {"surface", MeshFormat::TetGen, ".face", true, false, false, 0},
        {"surface", MeshFormat::Poly, ".poly", true, false, false, 0},
        {"surface", MeshFormat::Medit, ".mesh", true, false, false, 0},
        {"surface", MeshFormat::Off, ".off", false, false, false, 0},
        {"surface", MeshFormat::Obj, ".obj", true, false, false, 0},
        {"surface", MeshFormat::StlAscii, ".stl", true, false, true, 0},
        {"surface", MeshFormat::StlBinary, ".stl", false, false, true, 1e-6},
        {"surface", MeshFormat::PlyAscii, ".ply", true, true, false, 0},
        {"surface", MeshFormat::PlyBinary, ".ply", true, true, false, 0},
        {"segments", MeshFormat::Vtu, ".vtu", true, false, false, 0},
        {"segments", MeshFormat::VtkLegacy, ".vtk", true, false, false, 0},
        {"segments", MeshFormat::Msh22, ".msh", true, false, false, 0},
        {"segments", MeshFormat::Msh22Binary, ".msh", true, false, false, 0},
        {"segments", MeshFormat::Msh41Binary, ".msh", true, false, false, 0},
        {"segments", MeshFormat::Poly, ".poly", true, false, false, 0},
        {"segments", MeshFormat::Medit, ".mesh", true, false, false, 0},
    };
    for (const Row& r : rows) {
      const QString name =
          QString("%1 as %2").arg(r.mesh, QString::fromStdString(std::string(io::format_info(r.format).name)));
      QTest::newRow(qPrintable(name)) << r.mesh << r.format << r.ext << r.regions << r.attributes << r.renumbers
                                      << r.tolerance;
    }
  }

  void round_trip() {
    QFETCH(QString, mesh);
    QFETCH(MeshFormat, format);
    QFETCH(QString, extension);
    QFETCH(bool, regions);
    QFETCH(bool, attributes);
    QFETCH(bool, renumbers);
    QFETCH(double, tolerance);
    const Mesh in = by_name(mesh);
    test::TempDir dir;
    const std::string path = dir.file("mesh" + extension.toStdString());
    io::write_mesh(in, path, format);
    QCOMPARE(io::detect_format(path), format);  // what `amesh info` reports
    const Mesh out = io::read_mesh(path, format);
    QCOMPARE(out.dimension, in.dimension);
    QCOMPARE(out.cell_dimension, in.cell_dimension);
    QCOMPARE(out.cell_count(), in.cell_count());
    const auto k = static_cast<std::size_t>(in.vertices_per_cell());
    if (!renumbers) {
      QCOMPARE(out.vertex_count(), in.vertex_count());
      QCOMPARE(out.cells, in.cells);
      for (std::size_t i = 0; i < in.points.size(); ++i) QVERIFY(std::abs(out.points[i] - in.points[i]) <= tolerance);
    } else {
      for (std::size_t i = 0; i < in.cells.size(); ++i) {
        const auto a = vertex(in, in.cells[i]);
        const auto b = vertex(out, out.cells[i]);
        for (std::size_t c = 0; c < 3; ++c) QVERIFY(std::abs(a[c] - b[c]) <= tolerance * std::max(1.0, std::abs(a[c])));
      }
      (void)k;
    }
    if (regions) QCOMPARE(out.regions, in.regions);
    if (attributes) {
      for (const Attribute& a : in.vertex_attributes) {
        const Attribute* b = out.find_vertex_attribute(a.name);
        QVERIFY2(b, qPrintable(QString::fromStdString("vertex attribute " + a.name + " lost")));
        QCOMPARE(b->components, a.components);
        QCOMPARE(b->values, a.values);
      }
      for (const Attribute& a : in.cell_attributes) {
        const Attribute* b = out.find_cell_attribute(a.name);
        QVERIFY2(b, qPrintable(QString::fromStdString("cell attribute " + a.name + " lost")));
        QCOMPARE(b->values, a.values);
      }
    }
  }

  void vtu_is_readable_by_vtk_itself() {
    const Mesh in = tet_mesh();
    test::TempDir dir;
    io::write_mesh(in, dir.file("m.vtu"));
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(dir.file("m.vtu").c_str());
    reader->Update();
    QCOMPARE(reader->GetOutput()->GetNumberOfCells(), static_cast<vtkIdType>(in.cell_count()));
    QCOMPARE(reader->GetOutput()->GetCellType(0), VTK_TETRA);
  }

  void formats_refuse_meshes_they_cannot_hold() {
    test::TempDir dir;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, io::write_mesh(tet_mesh(), dir.file("m.off")));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, io::write_mesh(tet_mesh(), dir.file("m.stl")));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, io::write_mesh(segment_mesh(), dir.file("m.ele")));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, io::format_for_path("m.xyz"));
    QVERIFY_THROWS_EXCEPTION(FileError, io::write_mesh(tet_mesh(), "/nonexistent-dir/m.vtu"));
    QVERIFY_THROWS_EXCEPTION(FileError, io::read_mesh(dir.file("missing.vtk")));
  }

  // Issue 27: 2D image meshes exported as surfaces (PLY, OFF, STL, OBJ) at z = 0, with their colours
  // where the format holds them, so that MeshLab and the like open them.
  void planar_meshes_become_surfaces_at_z_0() {
    test::TempDir dir;
    Mesh flat = triangle_mesh_2d();
    add_colour(flat, 200, {30, 60, 255});
    for (const char* name : {"m.ply", "m.off", "m.stl", "m.obj"}) {
      const std::string path = dir.file(name);
      io::write_mesh(flat, path);
      const Mesh back = io::read_mesh(path);
      QCOMPARE(back.dimension, 3);
      QCOMPARE(back.cell_dimension, 2);
      QCOMPARE(back.cell_count(), flat.cell_count());
      if (std::string(name) == "m.stl") continue;  // (STL repeats vertices per triangle)
      QCOMPARE(back.vertex_count(), flat.vertex_count());
      for (std::size_t v = 0; v < flat.vertex_count(); ++v) {
        QCOMPARE(back.points[3 * v], flat.points[2 * v]);
        QCOMPARE(back.points[3 * v + 1], flat.points[2 * v + 1]);
        QCOMPARE(back.points[3 * v + 2], 0.0);
      }
      if (std::string(name) == "m.obj") continue;  // (OBJ holds no colours)
      const Attribute* colour = back.find_vertex_attribute(kColourAttribute);
      QVERIFY2(colour && colour->components == 4, name);
      QVERIFY(colour->values == flat.find_vertex_attribute(kColourAttribute)->values);
    }
  }

  void plc_round_trip() {
    AMESH_REQUIRE_SHARED_DATA();
    test::TempDir dir;
    for (const char* file : {"meshes/tet/example.poly", "meshes/pslg2d/A.poly", "meshes/pslg2d/face.poly",
                             "meshes/pslg2d/fish_cgal.poly"}) {
      const Plc a = io::read_poly(test::shared_file(file));
      io::write_poly(a, dir.file("p.poly"));
      const Plc b = io::read_poly(dir.file("p.poly"));
      QCOMPARE(b.dimension, a.dimension);
      QCOMPARE(b.points, a.points);
      QCOMPARE(b.segments, a.segments);
      QCOMPARE(b.holes, a.holes);
      QCOMPARE(b.facets.size(), a.facets.size());
      for (std::size_t f = 0; f < a.facets.size(); ++f) {
        QCOMPARE(b.facets[f].polygons, a.facets[f].polygons);
        QCOMPARE(b.facets[f].holes, a.facets[f].holes);
      }
      QCOMPARE(b.regions.size(), a.regions.size());
      for (std::size_t r = 0; r < a.regions.size(); ++r) {
        QCOMPARE(b.regions[r].attribute, a.regions[r].attribute);
        QCOMPARE(b.regions[r].max_size, a.regions[r].max_size);
      }
    }
  }

  void shared_files_read_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("vertices");
    QTest::addColumn<int>("cells");
    QTest::newRow("elephant.1.ele (0-based)") << "meshes/tet/elephant.1.ele" << 2775 << 8284;
    QTest::newRow("sphere.1.ele (1-based)") << "meshes/tet/sphere.1.ele" << 415 << 2036;
    QTest::newRow("sphere_cgal.mesh") << "meshes/tet/sphere_cgal.mesh" << 757 << 3586;
    QTest::newRow("cow.off") << "meshes/surface/cow.off" << 2904 << 5804;
    QTest::newRow("elephant.off") << "meshes/surface/elephant.off" << 2775 << 5558;
    QTest::newRow("part1_netgen.stl") << "meshes/surface/part1_netgen.stl" << 190 << 380;
  }
  void shared_files_read() {
    AMESH_REQUIRE_SHARED_DATA();
    QFETCH(QString, file);
    QFETCH(int, vertices);
    QFETCH(int, cells);
    const Mesh m = io::read_mesh(test::shared_file(file.toStdString()));
    QCOMPARE(static_cast<int>(m.vertex_count()), vertices);
    QCOMPARE(static_cast<int>(m.cell_count()), cells);
  }

  void shared_plcs_read() {
    AMESH_REQUIRE_SHARED_DATA();
    const Plc example = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    QCOMPARE(example.point_count(), std::size_t{28});
    QCOMPARE(example.facets.size(), std::size_t{23});
    QCOMPARE(example.holes.size() / 3, std::size_t{2});
    QCOMPARE(example.regions.size(), std::size_t{2});
    const Plc a = io::read_poly(test::shared_file("meshes/pslg2d/A.poly"));
    QCOMPARE(a.point_count(), std::size_t{29});
    QCOMPARE(a.holes.size() / 2, std::size_t{1});
  }
};

QTEST_APPLESS_MAIN(TestIoRoundTrip)
#include "test_io_roundtrip.moc"
