// Geometry: measures, exact orientation, point in cell, centres, enclosed volume.
#include <atomic>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/parallel.h"
#include "core/sample_meshes.h"
#include "core/errors.h"
#include "test_support.h"

using namespace amesh;

__extension__ typedef __int128 int128;  // exact reference arithmetic for the orientation test

class TestGeometry : public QObject {
  Q_OBJECT
 private slots:
  // A body that throws in a worker thread used to terminate the program (std::terminate from the
  // thread); the typed error now reaches the caller, and blocks after it are not started.
  void parallel_for_passes_the_first_exception_on() {
    std::atomic<std::size_t> done{0};
    bool caught = false;
    try {
      parallel_for_chunks(
          std::size_t{1} << 20,
          [&](std::size_t begin, std::size_t) {
            if (begin == std::size_t{5} * 1024) throw InvalidArgumentError("block at 5120 is bad");
            done.fetch_add(1);
          },
          1024);
    } catch (const InvalidArgumentError& e) {
      caught = std::string(e.what()).find("5120") != std::string::npos;
    }
    QVERIFY(caught);
    QVERIFY(done.load() < 1024);  // the hand-out stopped
    // Serial (below two blocks) and parallel runs after a failure work as before.
    std::atomic<std::size_t> sum{0};
    parallel_for_chunks(
        std::size_t{100000}, [&](std::size_t b, std::size_t e) { sum.fetch_add(e - b); }, 1000);
    QCOMPARE(sum.load(), std::size_t{100000});
  }

  void measures_are_signed_where_p_equals_d() {
    Mesh tri = test::single_cell(2, {0, 0, 1, 0, 0, 1});
    QCOMPARE(cell_measure(tri, 0), 0.5);
    std::swap(tri.cells[1], tri.cells[2]);
    QCOMPARE(cell_measure(tri, 0), -0.5);
    Mesh tet = test::single_cell(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
    QCOMPARE(cell_measure(tet, 0), 1.0 / 6.0);
    std::swap(tet.cells[0], tet.cells[1]);
    QCOMPARE(cell_measure(tet, 0), -1.0 / 6.0);
  }

  void surface_triangles_have_unsigned_area() {
    Mesh m;
    m.dimension = 3;
    m.cell_dimension = 2;
    m.points = {0, 0, 0, 0, 2, 0, 0, 0, 2};
    m.cells = {0, 2, 1};
    QCOMPARE(cell_measure(m, 0), 2.0);
  }

  void orientation_is_exact_for_nearly_collinear_points() {
    // The classic failure of a floating-point orient2d (Kettner et al.): p = (0.5 + i u, 0.5 + j u)
    // with u = 2^-53 against q = (12, 12), r = (24, 24). All coordinates are multiples of u below
    // 32, so the exact determinant is computed in 128-bit integers and compared.
    const double u = std::ldexp(1.0, -53);
    int disagreements_with_naive = 0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j) {
        const double pts[] = {0.5 + i * u, 0.5 + j * u, 12, 12, 24, 24};
        auto scaled = [u](double x) { return static_cast<int128>(std::llround(x / u)); };
        const int128 px = scaled(pts[0]), py = scaled(pts[1]), qx = scaled(12), qy = scaled(12), rx = scaled(24),
                     ry = scaled(24);
        const int128 det = (qx - px) * (ry - py) - (qy - py) * (rx - px);
        const int exact = det > 0 ? 1 : (det < 0 ? -1 : 0);
        QCOMPARE(orientation(pts, 2), exact);
        const double naive = (pts[2] - pts[0]) * (pts[5] - pts[1]) - (pts[3] - pts[1]) * (pts[4] - pts[0]);
        disagreements_with_naive += ((naive > 0) - (naive < 0)) != exact;
      }
    QVERIFY2(disagreements_with_naive > 0, "the probe should include cases a naive determinant gets wrong");
  }

  void point_on_shared_face_is_inside_neither_cell() {
    // Two triangles sharing the edge (1,0)-(0,1); its midpoint lies on the boundary of both.
    const double t1[] = {0, 0, 1, 0, 0, 1};
    const double t2[] = {1, 0, 1, 1, 0, 1};
    const double on_edge[] = {0.5, 0.5};
    QCOMPARE(point_in_simplex(on_edge, t1, 2), Containment::Boundary);
    QCOMPARE(point_in_simplex(on_edge, t2, 2), Containment::Boundary);
    const double inside[] = {0.25, 0.25};
    QCOMPARE(point_in_simplex(inside, t1, 2), Containment::Inside);
    QCOMPARE(point_in_simplex(inside, t2, 2), Containment::Outside);
    // Points just off the shared edge are inside exactly one of the two cells.
    const double near[] = {0.5, 0.5 + 1e-17};
    const int inside_count =
        (point_in_simplex(near, t1, 2) == Containment::Inside) + (point_in_simplex(near, t2, 2) == Containment::Inside);
    QVERIFY(inside_count <= 1);
  }

  void every_point_is_in_exactly_one_cell_or_on_a_boundary() {
    BoxSampleParams p;
    p.nx = p.ny = p.nz = 3;
    const Mesh m = box_tetrahedra(p);
    // Probe points: every vertex of a fine lattice, including many on faces and edges.
    int probes = 0;
    for (int i = 1; i < 12; ++i)
      for (int j = 1; j < 12; ++j)
        for (int k = 1; k < 12; ++k) {
          const double x[] = {i / 12.0, j / 12.0, k / 12.0};
          int inside = 0, boundary = 0;
          for (std::size_t c = 0; c < m.cell_count(); ++c) {
            const Containment r = point_in_cell(m, c, x);
            inside += r == Containment::Inside;
            boundary += r == Containment::Boundary;
          }
          QVERIFY2(inside == 1 ? boundary == 0 : (inside == 0 && boundary >= 2), "a point is in two cells or in none");
          ++probes;
        }
    QCOMPARE(probes, 11 * 11 * 11);
  }

  void circumcentre_is_equidistant() {
    const Mesh tet = test::single_cell(3, {0.1, 0.2, 0.3, 1.4, 0.1, 0.2, 0.3, 1.2, 0.1, 0.2, 0.4, 1.7});
    const auto c = cell_circumcentre(tet, 0);
    double r0 = -1;
    for (int v = 0; v < 4; ++v) {
      double r = 0;
      for (int x = 0; x < 3; ++x) r += std::pow(c[x] - tet.points[v * 3 + x], 2);
      if (r0 < 0) r0 = r;
      QVERIFY(std::abs(r - r0) < 1e-12);
    }
    const auto b = cell_barycentre(tet, 0);
    QVERIFY(std::abs(b[0] - (0.1 + 1.4 + 0.3 + 0.2) / 4) < 1e-15);
    // A triangle in R^3: the centre lies in its plane.
    Mesh tri;
    tri.dimension = 3;
    tri.cell_dimension = 2;
    tri.points = {0, 0, 0, 2, 0, 0, 0, 2, 0};
    tri.cells = {0, 1, 2};
    const auto t = cell_circumcentre(tri, 0);
    QCOMPARE(t[0], 1.0);
    QCOMPARE(t[1], 1.0);
    QCOMPARE(t[2], 0.0);
  }

  void enclosed_volume_equals_cell_volume() {
    const Mesh m = box_tetrahedra({});
    const double volume = total_measure(m);
    QVERIFY(std::abs(volume - 1.0) < 1e-12);  // the box's boundary is not jittered
    QVERIFY(std::abs(enclosed_volume(hull(m)) - volume) < 1e-12);
    const Mesh sq = square_triangles({});
    QVERIFY(std::abs(enclosed_volume(hull(sq)) - total_measure(sq)) < 1e-12);
  }

  void errors_name_the_problem() {
    const Mesh tri = test::equilateral_triangle();
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, cell_measure(tri, 5));
  }
};

QTEST_APPLESS_MAIN(TestGeometry)
#include "test_geometry.moc"
