// The thesis method in 3D (core/volume/thesis_method.h) and the conforming method
// (core/volume/conforming_method.h). Thesis: the simple-voxel test on known blocks,
// the important voxels of labels and grey values, thinning that thins a thick band to its middle
// without breaking it, the whole method on synthetic volumes with known labels (nested blocks,
// three labels meeting at a line, a grey ball), and `amesh volume --method thesis` against the
// library. Conforming: the interfaces of one voxel, exact volumes, Dice and interfaces on nested
// labels meeting at a line, a plate and a tube two voxels thick kept whole.
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>

#include <cmath>
#include <set>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/io/mesh_io.h"
#include "core/io/volume_io.h"
#include "core/volume/conforming_method.h"
#include "core/volume/thesis_method.h"
#include "core/topology.h"
#include "core/volume/volume_mesher.h"
#include "test_support.h"
#include "volume_test_support.h"

using namespace amesh;
using volume::Volume;
using volume::VoxelType;

namespace {

constexpr int at(int x, int y, int z) { return (x + 1) + 3 * (y + 1) + 9 * (z + 1); }

// 24^3 voxels: label 1 the block 4..19 in every axis, label 2 the block 8..13 inside it, label 3 the
// part of label 1 with x >= 16 and y >= 16 (three labels meet along the line x = y = 16 ... the
// inner block does not reach it).
Volume nested_blocks() {
  Volume v = volume::make_volume({24, 24, 24}, VoxelType::U8);
  v.spacing = {0.5, 0.5, 1.0};
  v.origin = {1, 2, 3};
  v.source = "nested";
  for (std::int64_t k = 0; k < 24; ++k)
    for (std::int64_t j = 0; j < 24; ++j)
      for (std::int64_t i = 0; i < 24; ++i) {
        auto in = [&](std::int64_t lo, std::int64_t hi) {
          return i >= lo && i <= hi && j >= lo && j <= hi && k >= lo && k <= hi;
        };
        std::uint8_t l = 0;
        if (in(4, 19)) l = (i >= 16 && j >= 16) ? 3 : 1;
        if (in(8, 13)) l = 2;
        v.bytes[v.index(i, j, k)] = l;
      }
  return v;
}

}  // namespace

class TestVolumeThesis : public QObject {
  Q_OBJECT

 private slots:
  void simple_voxels() {
    // One neighbour: an end, simple. None: an isolated voxel, not simple (it is a component).
    QVERIFY(volume::simple_voxel(1u << at(1, 0, 0)));
    QVERIFY(!volume::simple_voxel(0));
    // Inside a full block: no background face neighbour, not simple.
    QVERIFY(!volume::simple_voxel((1u << 27) - 1));
    // The middle of a line: two foreground components.
    QVERIFY(!volume::simple_voxel(1u << at(-1, 0, 0) | 1u << at(1, 0, 0)));
    // The middle of a sheet z = 0: background above and below, two components.
    std::uint32_t sheet = 0;
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) sheet |= 1u << at(x, y, 0);
    QVERIFY(!volume::simple_voxel(sheet));
    // On the face of a solid half space z <= 0: simple.
    std::uint32_t half = 0;
    for (int z = -1; z <= 0; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) half |= 1u << at(x, y, z);
    QVERIFY(volume::simple_voxel(half));
    // Two voxels that touch only through the centre (corners): not simple.
    QVERIFY(!volume::simple_voxel(1u << at(-1, -1, -1) | 1u << at(1, 1, 1)));
    // A ring around the centre in z = 0 with a voxel below: removing the centre leaves a dent, not a
    // tunnel (simple); with the voxel above as well it would leave a cavity (not simple).
    const std::uint32_t ring = sheet & ~(1u << 13);
    QVERIFY(volume::simple_voxel(ring | 1u << at(0, 0, -1)));
    QVERIFY(!volume::simple_voxel(ring | 1u << at(0, 0, -1) | 1u << at(0, 0, 1)));
  }

  void important_voxels_of_labels_and_grey_values() {
    const Volume v = nested_blocks();
    volume::ThesisInput in{&v, nullptr, 0};
    const std::vector<std::uint8_t> m = volume::important_voxels(in);
    QCOMPARE(m[v.index(0, 0, 0)], std::uint8_t{0});    // outside
    QCOMPARE(m[v.index(4, 10, 10)], std::uint8_t{2});  // next to the outside
    QCOMPARE(m[v.index(5, 10, 10)], std::uint8_t{0});  // inside label 1
    QCOMPARE(m[v.index(7, 10, 10)], std::uint8_t{1});  // label 1 next to label 2
    QCOMPARE(m[v.index(8, 10, 10)], std::uint8_t{1});  // label 2 next to label 1
    QCOMPARE(m[v.index(10, 10, 10)], std::uint8_t{0});
    // The slice version agrees with the whole.
    for (const std::int64_t n : {0, 4, 8, 12, 23}) {
      const std::vector<std::uint8_t> z = volume::important_voxels_slice(in, 2, n);
      const std::vector<std::uint8_t> y = volume::important_voxels_slice(in, 1, n);
      const std::vector<std::uint8_t> x = volume::important_voxels_slice(in, 0, n);
      for (std::int64_t b = 0; b < 24; ++b)
        for (std::int64_t a = 0; a < 24; ++a) {
          const auto at = static_cast<std::size_t>(b * 24 + a);
          QCOMPARE(z[at], m[v.index(a, b, n)]);
          QCOMPARE(y[at], m[v.index(a, n, b)]);
          QCOMPARE(x[at], m[v.index(n, a, b)]);
        }
    }
    // Grey: a ramp along x, 10 per voxel; a tolerance of 5 makes every inner voxel important, 15 none.
    Volume g = volume::make_volume({8, 8, 8}, VoxelType::F32);
    Volume all = volume::make_volume({8, 8, 8}, VoxelType::U8);
    for (std::size_t i = 0; i < g.voxel_count(); ++i) {
      volume::set_voxel(g, i, 10.0 * static_cast<double>(i % 8));
      all.bytes[i] = 1;
    }
    volume::ThesisInput grey{&all, &g, 5};
    QCOMPARE(volume::important_voxels(grey)[g.index(3, 3, 3)], std::uint8_t{1});
    QCOMPARE(volume::important_voxels(grey)[g.index(0, 3, 3)], std::uint8_t{2});  // the image's border
    grey.tolerance = 15;
    QCOMPARE(volume::important_voxels(grey)[g.index(3, 3, 3)], std::uint8_t{0});
    QCOMPARE(volume::grey_tolerance(g, 10), 7.0);  // 10 % of the range 0..70
    Volume bytes = volume::make_volume({2, 2, 2}, VoxelType::U8);
    QCOMPARE(volume::grey_tolerance(bytes, 4), 10.24);  // the 2D pipeline's scale
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::grey_tolerance(g, 101));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::important_voxels_slice(in, 2, 24));
  }

  // A band of important voxels 7 thick (x = 10..16) across a 30^3 box thins to its middle: after
  // three rounds one voxel (x = 13) per row, every row still crossed (the band is not broken).
  void thinning_keeps_the_middle_of_a_band() {
    const std::array<std::int64_t, 3> dims{30, 30, 30};
    std::vector<std::uint8_t> m(30 * 30 * 30, 0);
    auto idx = [](std::int64_t i, std::int64_t j, std::int64_t k) {
      return static_cast<std::size_t>((k * 30 + j) * 30 + i);
    };
    for (std::int64_t k = 0; k < 30; ++k)
      for (std::int64_t j = 0; j < 30; ++j)
        for (std::int64_t i = 10; i <= 16; ++i) m[idx(i, j, k)] = (j == 0 || k == 0 || j == 29 || k == 29) ? 2 : 1;
    std::vector<std::uint8_t> once = m;
    QCOMPARE(volume::thin_voxels(once, dims, 1), 1);
    QCOMPARE(volume::thin_voxels(m, dims, 10), 3);
    for (std::int64_t k = 1; k < 29; ++k)
      for (std::int64_t j = 1; j < 29; ++j) {
        int count = 0;
        for (std::int64_t i = 0; i < 30; ++i) count += m[idx(i, j, k)] != 0;
        QCOMPARE(count, 1);
        QVERIFY(m[idx(13, j, k)]);
        // After one round: x = 11..15.
        QVERIFY(!once[idx(10, j, k)] && once[idx(11, j, k)] && once[idx(15, j, k)] && !once[idx(16, j, k)]);
      }
    // A band two thick (a sharp edge between two values) is not peeled; a sheet one thick neither.
    std::vector<std::uint8_t> two(30 * 30 * 30, 0);
    for (std::int64_t k = 1; k < 29; ++k)
      for (std::int64_t j = 1; j < 29; ++j) two[idx(12, j, k)] = two[idx(13, j, k)] = 1;
    const std::vector<std::uint8_t> before = two;
    QCOMPARE(volume::thin_voxels(two, dims, 5), 0);
    QVERIFY(two == before);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::thin_voxels(two, {30, 30, 29}, 1));
    // 1-voxels on the image's border (importance never makes them) stay, and nothing is read
    // outside (a review finding).
    std::vector<std::uint8_t> full(27, 1);
    volume::thin_voxels(full, {3, 3, 3}, 2);
    QCOMPARE(full[0], std::uint8_t{1});
  }

  // Labels: every cell in one label, the label at its centroid; the volumes lose about half a voxel
  // around each boundary (the points are voxel centres), Dice stays high.
  void nested_labels() {
    const Volume v = nested_blocks();
    volume::VolumeMeshParams p;
    p.method = volume::VolumeMethod::Thesis;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    QCOMPARE(r.report.method, std::string("thesis"));
    QVERIFY(r.report.thesis);
    QVERIFY(!r.report.thesis->psnr);
    QVERIFY(r.report.refinement.empty());  // no refinement by default after thesis
    QVERIFY(r.mesh.cell_count() > 1000);
    std::set<Index> regions(r.mesh.regions.begin(), r.mesh.regions.end());
    QCOMPARE(regions, (std::set<Index>{1, 2, 3}));
    for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) {
      QVERIFY(cell_measure(r.mesh, c) > 0);
      std::array<std::int64_t, 3> vox{};
      for (std::size_t a = 0; a < 3; ++a) {
        double s = 0;
        for (std::size_t k = 0; k < 4; ++k)
          s += r.mesh.points[3 * static_cast<std::size_t>(r.mesh.cells[4 * c + k]) + a];
        vox[a] = std::llround((s / 4 - v.origin[a]) / v.spacing[a]);
      }
      QCOMPARE(static_cast<double>(r.mesh.regions[c]), v.at(vox[0], vox[1], vox[2]));
    }
    // Label 2 (6^3 voxels): the points are its outer voxels' centres and those of label 1 around it;
    // the cells between the two layers go to the label at their centroid.
    const auto* inner = test::find_label(r.report.labels, 2);
    QVERIFY(inner);
    QCOMPARE(inner->voxels, std::size_t{216});
    QVERIFY2(std::abs(inner->relative_error) < 0.1, qPrintable(QString::number(inner->relative_error)));
    for (const std::int64_t l : {1, 2, 3}) {
      const auto* f = test::find_label(r.report.labels, l);
      QVERIFY(f);
      // The outer voxels of a label are vertices: their centres lie on the interface, probed into
      // either side. Label 2's outer layer is 152 of its 216 voxels.
      QVERIFY2(f->dice > (l == 2 ? 0.8 : 0.9), qPrintable(QString("label %1 Dice %2").arg(l).arg(f->dice)));
    }
    QVERIFY(r.report.interface.max <= 1.0 + 1e-9);
    // What the image has left: no voxel inside, no voxel on a label change, is a point.
    QCOMPARE(r.report.thesis->kept, r.report.thesis->important + r.report.thesis->boundary);
  }

  // Grey values: a ball whose value falls smoothly from the centre; thinning keeps fewer points
  // and costs some PSNR, both measured.
  void grey_ball_psnr() {
    Volume v = volume::make_volume({32, 32, 32}, VoxelType::F32);
    v.source = "grey ball";
    for (std::int64_t k = 0; k < 32; ++k)
      for (std::int64_t j = 0; j < 32; ++j)
        for (std::int64_t i = 0; i < 32; ++i) {
          const double x = static_cast<double>(i) - 15.5, y = static_cast<double>(j) - 15.5,
                       z = static_cast<double>(k) - 15.5;
          const double r = std::sqrt(x * x + y * y + z * z);
          volume::set_voxel(v, v.index(i, j, k), 100.0 / (1.0 + std::exp((r - 9) * 1.5)));
        }
    volume::VolumeMeshParams p;
    p.method = volume::VolumeMethod::Thesis;
    p.threshold = 2;
    const volume::VolumeMeshResult plain = volume::mesh_volume(v, p);
    QVERIFY(plain.report.thesis && plain.report.thesis->psnr);
    QCOMPARE(plain.report.thesis->psnr_voxels, v.voxel_count());  // the whole box is meshed
    QVERIFY2(*plain.report.thesis->psnr > 30, qPrintable(QString::number(*plain.report.thesis->psnr)));
    const Attribute* value = plain.mesh.find_vertex_attribute("value");
    const Attribute* colour = plain.mesh.find_vertex_attribute(kColourAttribute);
    QVERIFY(value && colour && colour->components == 4);
    // The grey colour follows the value over the image's range (0 .. 100 here, nearly).
    const volume::VolumeSummary range = volume::summarize(v);
    for (std::size_t q = 0; q < plain.mesh.vertex_count(); q += 97)
      QVERIFY(std::abs(colour->values[4 * q] - 255 * (value->values[q] - range.min) / (range.max - range.min)) < 1e-9);
    p.thinning = 2;
    const volume::VolumeMeshResult thinned = volume::mesh_volume(v, p);
    QVERIFY(thinned.report.thesis->thinning >= 1);
    QVERIFY(thinned.report.thesis->kept < plain.report.thesis->kept);
    QVERIFY(*thinned.report.thesis->psnr > 20);
    // Above an isovalue: one region, the voxels above it.
    p.thinning = 0;
    p.isovalue = 50;
    const volume::VolumeMeshResult above = volume::mesh_volume(v, p);
    const auto* ball = test::find_label(above.report.labels, 1);
    QVERIFY(ball);
    QVERIFY2(ball->dice > 0.95, qPrintable(QString::number(ball->dice)));
    // Errors: a threshold outside 0..100, an image one voxel thin.
    p.threshold = 200;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::mesh_volume(v, p));
    Volume flat = volume::make_volume({8, 8, 1}, VoxelType::U8);
    for (auto& b : flat.bytes) b = 1;
    volume::VolumeMeshParams q;
    q.method = volume::VolumeMethod::Thesis;
    try {
      (void)volume::mesh_volume(flat, q);
      QFAIL("a flat image was accepted");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("two voxels along every axis") != std::string::npos, e.what());
    }
    QCOMPARE(std::string(volume::method_name(volume::method_from_name("thesis"))), std::string("thesis"));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::method_from_name("voxels"));
  }

  void conforming_interfaces_of_one_voxel() {
    Volume v = volume::make_volume({3, 3, 3}, VoxelType::U8);
    v.bytes[v.index(1, 1, 1)] = 4;
    std::size_t squares = 0;
    const Plc plc = volume::interface_plc(v, &squares);
    QCOMPARE(squares, std::size_t{6});
    QCOMPARE(plc.point_count(), std::size_t{8});
    for (const double x : plc.points) QVERIFY(x == 0.5 || x == 1.5);  // the voxel's corners
    QCOMPARE(plc.facets[0].marker, 4 << 16);
    // Two labels side by side: their shared face once, 11 squares in all.
    v.bytes[v.index(2, 1, 1)] = 5;
    QCOMPARE(volume::interface_plc(v).facets.size(), std::size_t{11});
    Volume empty = volume::make_volume({3, 3, 3}, VoxelType::U8);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::interface_plc(empty));
  }

  // Every label's volume and voxels exactly, its interfaces on the voxel faces, where three labels
  // meet along a line too.
  void conforming_is_exact_on_nested_labels() {
    const Volume v = nested_blocks();
    volume::VolumeMeshParams p;
    p.method = volume::VolumeMethod::Conforming;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    QCOMPARE(r.report.method, std::string("conforming"));
    QVERIFY(r.report.refinement.empty());
    QCOMPARE(std::set<Index>(r.mesh.regions.begin(), r.mesh.regions.end()), (std::set<Index>{1, 2, 3}));
    QCOMPARE(r.report.labels.size(), std::size_t{3});
    for (const auto& f : r.report.labels) {
      QVERIFY2(std::abs(f.relative_error) < 1e-9, qPrintable(QString::number(f.relative_error)));
      QCOMPARE(f.dice, 1.0);
    }
    QCOMPARE(r.report.outside_probed, std::size_t{0});
    QVERIFY2(r.report.interface.max < 1e-9, qPrintable(QString::number(r.report.interface.max)));
    // TetGen's bound holds.
    for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) QVERIFY(cell_measure(r.mesh, c) > 0);
  }

  // Issue 29's thin structures: a plate and a tube two voxels thick stay one piece with their
  // exact volume.
  void conforming_keeps_thin_structures() {
    Volume v = volume::make_volume({32, 32, 32}, VoxelType::U8);
    v.spacing = {0.7, 0.7, 0.7};
    for (std::int64_t k = 15; k < 17; ++k)
      for (std::int64_t j = 4; j < 28; ++j)
        for (std::int64_t i = 4; i < 28; ++i) v.bytes[v.index(i, j, k)] = 1;  // the plate
    for (std::int64_t k = 20; k < 22; ++k)
      for (std::int64_t j = 14; j < 16; ++j)
        for (std::int64_t i = 2; i < 30; ++i) v.bytes[v.index(i, j, k)] = 2;  // the tube (2 x 2 voxels)
    volume::VolumeMeshParams p;
    p.method = volume::VolumeMethod::Conforming;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    for (const std::int64_t l : {1, 2}) {
      const auto* f = test::find_label(r.report.labels, l);
      QVERIFY(f);
      QVERIFY2(std::abs(f->relative_error) < 1e-9, qPrintable(QString::number(f->relative_error)));
      QVERIFY(test::one_piece(r.mesh, static_cast<Index>(l)));  // its cells joined across shared faces
    }
  }

  // A volume whose file turns its axes (90 degrees about z, the z axis reflected): the mesh is the
  // axis-aligned one placed in that frame, cells still positive, the report unchanged; the
  // fidelity of the placed mesh, measured back in the axes' frame, is the same.
  void turned_volume_places_its_mesh() {
    Volume v = nested_blocks();
    volume::VolumeMeshParams p;
    p.method = volume::VolumeMethod::Conforming;
    const volume::VolumeMeshResult plain = volume::mesh_volume(v, p);
    v.direction = {0, -1, 0, 1, 0, 0, 0, 0, -1};
    const volume::VolumeMeshResult turned = volume::mesh_volume(v, p);
    QCOMPARE(turned.mesh.cell_count(), plain.mesh.cell_count());
    QCOMPARE(turned.mesh.regions, plain.mesh.regions);
    const auto& o = v.origin;
    for (std::size_t q = 0; q < plain.mesh.vertex_count(); ++q) {
      const double* a = &plain.mesh.points[3 * q];
      const double* b = &turned.mesh.points[3 * q];
      // x axis -> world +y, y axis -> world -x, z axis -> world -z (about the origin)
      QVERIFY(std::abs(b[0] - (o[0] - (a[1] - o[1]))) < 1e-9);
      QVERIFY(std::abs(b[1] - (o[1] + (a[0] - o[0]))) < 1e-9);
      QVERIFY(std::abs(b[2] - (o[2] - (a[2] - o[2]))) < 1e-9);
    }
    for (std::size_t c = 0; c < turned.mesh.cell_count(); ++c) {
      QVERIFY(cell_measure(turned.mesh, c) > 0);
      QVERIFY(std::abs(cell_measure(turned.mesh, c) - cell_measure(plain.mesh, c)) < 1e-9);
    }
    for (std::size_t l = 0; l < plain.report.labels.size(); ++l) {
      QCOMPARE(turned.report.labels[l].dice, plain.report.labels[l].dice);
      QVERIFY(std::abs(turned.report.labels[l].mesh_volume - plain.report.labels[l].mesh_volume) < 1e-9);
    }
    Mesh back = turned.mesh;
    volume::to_axis_frame(v, back);
    for (std::size_t q = 0; q < back.points.size(); ++q)
      QVERIFY(std::abs(back.points[q] - plain.mesh.points[q]) < 1e-9);
    for (std::size_t c = 0; c < back.cell_count(); ++c) QVERIFY(cell_measure(back, c) > 0);
  }

  void cli_thesis_matches_the_library() {
    test::TempDir dir;
    const Volume v = nested_blocks();
    const std::string in = dir.file("nested.nii.gz"), out = dir.file("nested.vtu");
    io::write_inr(v, dir.file("nested.inr"));
    QProcess p;
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(dir.file("nested.inr")), "-o", QString::fromStdString(out),
                           "--method", "thesis", "--json"});
    QVERIFY(p.waitForFinished(120000));
    QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
    const QJsonObject j = QJsonDocument::fromJson(p.readAllStandardOutput()).object();
    volume::VolumeMeshParams params;
    params.method = volume::VolumeMethod::Thesis;
    const volume::VolumeMeshResult r = volume::mesh_volume(io::read_volume(dir.file("nested.inr")), params);
    QCOMPARE(static_cast<std::size_t>(j["cells"].toInteger()), r.mesh.cell_count());
    QCOMPARE(j["method"].toString(), QString("thesis"));
    QCOMPARE(static_cast<std::size_t>(j["thesis"].toObject()["kept_voxels"].toInteger()), r.report.thesis->kept);
    const Mesh written = io::read_mesh(out);
    QVERIFY(written.cells == r.mesh.cells);
    QVERIFY(written.regions == r.mesh.regions);
    // Usage errors: an unknown method, a thesis option with cgal.
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(dir.file("nested.inr")), "-o", QString::fromStdString(out),
                           "--method", "voxels"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
    QVERIFY(QString(p.readAllStandardError()).contains("the methods are cgal"));
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(dir.file("nested.inr")), "-o", QString::fromStdString(out),
                           "--threshold", "5"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
    QVERIFY(QString(p.readAllStandardError()).contains("--threshold is an option of --method thesis"));
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(dir.file("nested.inr")), "-o", QString::fromStdString(out),
                           "--method", "conforming", "--facet-size", "2"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
    QVERIFY(QString(p.readAllStandardError()).contains("--facet-size is one of Mesh_3's criteria"));
  }
};

QTEST_GUILESS_MAIN(TestVolumeThesis)
#include "test_volume_thesis.moc"
