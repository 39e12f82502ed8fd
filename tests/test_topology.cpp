// Topology and hull invariants: boundary of a boundary is empty, Euler characteristics,
// neighbours, hull volumes on the shared meshes, interfaces.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/sample_meshes.h"
#include "core/topology.h"
#include "core/errors.h"
#include "test_support.h"

using namespace amesh;

namespace {

// Applies the boundary operator twice to every cell and sums the oriented (p-2)-faces: the sum
// must vanish (each appears once with each orientation).
bool boundary_of_boundary_vanishes(const Mesh& m) {
  Mesh faces;
  faces.dimension = m.dimension;
  faces.cell_dimension = m.cell_dimension - 1;
  faces.points = m.points;
  faces.cells = boundary_faces(m);
  if (faces.cell_dimension < 1) return true;
  const std::vector<Index> ridges = boundary_faces(faces);
  const auto k = static_cast<std::size_t>(faces.cell_dimension);  // vertices per ridge
  std::map<std::vector<Index>, int> sum;
  for (std::size_t r = 0; r < ridges.size() / k; ++r) {
    std::vector<Index> v(ridges.begin() + static_cast<std::ptrdiff_t>(r * k),
                         ridges.begin() + static_cast<std::ptrdiff_t>((r + 1) * k));
    // Orientation sign of the permutation that sorts v.
    int sign = 1;
    for (std::size_t i = 0; i < v.size(); ++i)
      for (std::size_t j = i + 1; j < v.size(); ++j)
        if (v[i] > v[j]) sign = -sign;
    std::sort(v.begin(), v.end());
    if (k == 1) sign = (r % 2 == 0) ? 1 : -1;  // a segment's boundary: +end - start
    sum[v] += sign;
  }
  for (const auto& [ridge, s] : sum)
    if (s != 0) return false;
  return true;
}

Mesh shared_or_generated(const QString& file) {
  if (file.isEmpty()) return box_tetrahedra({});
  return io::read_mesh(test::shared_file(file.toStdString()));
}

}  // namespace

class TestTopology : public QObject {
  Q_OBJECT
 private slots:
  void boundary_operator_orients_faces_outwards() {
    const Mesh tet = test::regular_tetrahedron();
    const Mesh h = hull(tet);
    QCOMPARE(h.cell_count(), std::size_t{4});
    const double* c = tet.points.data();
    const double centre[3] = {(c[0] + c[3] + c[6] + c[9]) / 4, (c[1] + c[4] + c[7] + c[10]) / 4,
                              (c[2] + c[5] + c[8] + c[11]) / 4};
    for (std::size_t f = 0; f < 4; ++f) {
      // The normal (b-a)x(c-a) of an outward face points away from the centre, so the centre
      // lies on its negative side: orient3d(a, b, c, centre) < 0.
      double pts[12];
      for (int i = 0; i < 3; ++i)
        for (int x = 0; x < 3; ++x)
          pts[i * 3 + x] = h.points[static_cast<std::size_t>(h.cells[f * 3 + static_cast<std::size_t>(i)]) * 3 +
                                    static_cast<std::size_t>(x)];
      for (int x = 0; x < 3; ++x) pts[9 + x] = centre[x];
      QCOMPARE(orientation(pts, 3), -1);
    }
  }

  void boundary_of_boundary_is_empty_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("generated box") << "";
    QTest::newRow("elephant.1.ele") << "meshes/tet/elephant.1.ele";
    QTest::newRow("sphere_cgal.mesh") << "meshes/tet/sphere_cgal.mesh";
    QTest::newRow("cow.off") << "meshes/surface/cow.off";
  }
  void boundary_of_boundary_is_empty() {
    QFETCH(QString, file);
    if (!file.isEmpty()) AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = shared_or_generated(file);
    QVERIFY(boundary_of_boundary_vanishes(m));
    // The hull of a hull is empty.
    const Mesh h = hull(m);
    if (m.cell_dimension == 3) {
      QVERIFY(h.cell_count() > 0);
      QCOMPARE(hull(h).cell_count(), std::size_t{0});
    } else {
      QCOMPARE(h.cell_count(), std::size_t{0});  // closed surfaces have no boundary
    }
  }

  void hull_encloses_the_cell_volume_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("euler");
    QTest::newRow("elephant.1.ele") << "meshes/tet/elephant.1.ele" << -4;  // the elephant surface has genus 3
    QTest::newRow("sphere.1.ele") << "meshes/tet/sphere.1.ele" << 2;
    QTest::newRow("sphere_cgal.mesh") << "meshes/tet/sphere_cgal.mesh" << 2;
    QTest::newRow("generated box") << "" << 2;
  }
  void hull_encloses_the_cell_volume() {
    QFETCH(QString, file);
    QFETCH(int, euler);
    if (!file.isEmpty()) AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = shared_or_generated(file);
    const Mesh h = hull(m);
    const double volume = total_measure(m);
    QVERIFY(volume > 0);
    QVERIFY2(std::abs(enclosed_volume(h) - volume) <= 1e-12 * std::max(1.0, volume),
             qPrintable(QString("cells %1, hull %2").arg(volume, 0, 'g', 17).arg(enclosed_volume(h), 0, 'g', 17)));
    QCOMPARE(euler_characteristic(h), std::int64_t{euler});
    // A tetrahedral ball has Euler characteristic 1 (V - E + F - T).
    if (euler == 2) QCOMPARE(euler_characteristic(m), std::int64_t{1});
    // Every hull vertex is used and the hull is a closed 2-manifold: each edge in two faces.
    const SubCells edges = unique_sub_cells(h, 1);
    for (auto count : edges.incidence) QCOMPARE(count, 2);
  }

  void neighbours_are_symmetric() {
    const Mesh m = box_tetrahedra({});
    const auto n = cell_neighbours(m);
    std::size_t boundary = 0;
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      for (int i = 0; i < 4; ++i) {
        const Index o = n[c * 4 + static_cast<std::size_t>(i)];
        if (o < 0) {
          ++boundary;
          continue;
        }
        bool back = false;
        for (int j = 0; j < 4; ++j)
          back = back || n[static_cast<std::size_t>(o) * 4 + static_cast<std::size_t>(j)] == static_cast<Index>(c);
        QVERIFY(back);
        // Neighbours across face i share exactly the three vertices other than vertex i.
        int shared = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b)
            shared += m.cells[c * 4 + static_cast<std::size_t>(a)] ==
                      m.cells[static_cast<std::size_t>(o) * 4 + static_cast<std::size_t>(b)];
        QCOMPARE(shared, 3);
      }
    }
    QCOMPARE(boundary, hull(m).cell_count());
  }

  // Against a plain map from sorted face to slots, on a real mesh and on a face shared by three
  // tetrahedra (non-manifold: no neighbour across it for any of the three).
  void neighbours_match_a_face_map() {
    auto check = [](const Mesh& m) {
      std::map<std::array<Index, 3>, std::vector<std::size_t>> faces;
      for (std::size_t c = 0; c < m.cell_count(); ++c)
        for (int i = 0; i < 4; ++i) {
          std::array<Index, 3> f{};
          int k = 0;
          for (int j = 0; j < 4; ++j)
            if (j != i) f[static_cast<std::size_t>(k++)] = m.cells[4 * c + static_cast<std::size_t>(j)];
          std::sort(f.begin(), f.end());
          faces[f].push_back(4 * c + static_cast<std::size_t>(i));
        }
      std::vector<Index> expected(4 * m.cell_count(), -1);
      for (const auto& [face, list] : faces)
        if (list.size() == 2) {
          expected[list[0]] = static_cast<Index>(list[1] / 4);
          expected[list[1]] = static_cast<Index>(list[0] / 4);
        }
      return cell_neighbours(m) == expected;
    };
    // (The shared elephant where the shared data is there; the generated cases below always.)
    if (const std::string elephant = test::shared_file("meshes/tet/elephant.1.ele"); std::filesystem::exists(elephant))
      QVERIFY(check(io::read_mesh(elephant)));
    Mesh fan;
    fan.dimension = fan.cell_dimension = 3;
    fan.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1, 0.3, 0.3, 2};
    fan.cells = {0, 1, 2, 3, 0, 1, 2, 4, 1, 0, 2, 5};
    QVERIFY(check(fan));
    const auto n = cell_neighbours(fan);
    QCOMPARE(n[3], Index{-1});
    QCOMPARE(n[7], Index{-1});
    QCOMPARE(n[11], Index{-1});
  }

  void vertex_cells_lists_every_incidence() {
    const Mesh m = square_triangles({});
    const VertexCells vc = vertex_cells(m);
    QCOMPARE(vc.offsets.size(), m.vertex_count() + 1);
    QCOMPARE(static_cast<std::size_t>(vc.offsets.back()), m.cells.size());
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      for (auto k = vc.offsets[v]; k < vc.offsets[v + 1]; ++k) {
        const auto c = static_cast<std::size_t>(vc.cells[static_cast<std::size_t>(k)]);
        QVERIFY(std::count(m.cells.begin() + static_cast<std::ptrdiff_t>(3 * c),
                           m.cells.begin() + static_cast<std::ptrdiff_t>(3 * c + 3), static_cast<Index>(v)) == 1);
      }
  }

  void sub_cells_count_a_cube() {
    BoxSampleParams cube;
    cube.nx = cube.ny = cube.nz = 1;
    cube.jitter = 0;
    cube.bad_fraction = 0;
    const Mesh m = box_tetrahedra(cube);
    QCOMPARE(unique_sub_cells(m, 0).count(), std::size_t{8});
    QCOMPARE(unique_sub_cells(m, 1).count(), std::size_t{19});  // 12 cube edges + 6 face diagonals + 1 body diagonal
    QCOMPARE(unique_sub_cells(m, 2).count(), std::size_t{18});  // 12 boundary + 6 interior
    QCOMPARE(unique_sub_cells(m, 3).count(), std::size_t{6});
    QCOMPARE(euler_characteristic(m), std::int64_t{1});
  }

  void interfaces_separate_regions() {
    BoxSampleParams four;
    four.nx = four.ny = four.nz = 4;
    const Mesh m = box_tetrahedra(four);
    HullOptions only_interfaces;
    only_interfaces.boundary = false;
    only_interfaces.interfaces = true;
    const Mesh i = hull(m, only_interfaces);
    // The plane x = 1/2 cuts 4 x 4 cube faces, two triangles each.
    QCOMPARE(i.cell_count(), std::size_t{32});
    const Attribute* other = i.find_cell_attribute("neighbour_region");
    QVERIFY(other);
    for (std::size_t f = 0; f < i.cell_count(); ++f) {
      QCOMPARE(i.regions[f], 1);
      QCOMPARE(other->values[f], 2.0);
    }
    // The interface is a square sheet: its boundary is the 16 segments around it.
    QCOMPARE(hull(i).cell_count(), std::size_t{16});
    HullOptions both;
    both.interfaces = true;
    QCOMPARE(hull(m, both).cell_count(), hull(m).cell_count() + 32);
  }
};

QTEST_APPLESS_MAIN(TestTopology)
#include "test_topology.moc"
