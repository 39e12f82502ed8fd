// Collision tests (core/collision): the exact simplex overlap rules on hand-made configurations,
// the accelerated collider against the brute force on generated and shared pairs, along paths
// (the walk from last step's answers), the collision-free and merged meshes, errors and cancel.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <random>

#include "core/collision/collision.h"
#include "core/predicates.h"
#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/io/mesh_io.h"
#include "core/sample_meshes.h"
#include "core/topology.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::collision;
using namespace amesh::predicates;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// CGAL's exact orientation, the reference the project's own predicates are checked against.
int cgal_orient2d(const double* a, const double* b, const double* c) {
  return static_cast<int>(
      CGAL::orientation(Kernel::Point_2(a[0], a[1]), Kernel::Point_2(b[0], b[1]), Kernel::Point_2(c[0], c[1])));
}
int cgal_orient3d(const double* a, const double* b, const double* c, const double* d) {
  return static_cast<int>(CGAL::orientation(Kernel::Point_3(a[0], a[1], a[2]), Kernel::Point_3(b[0], b[1], b[2]),
                                            Kernel::Point_3(c[0], c[1], c[2]), Kernel::Point_3(d[0], d[1], d[2])));
}

bool overlap3(std::vector<double> a, std::vector<double> b, bool contact = false) {
  return simplices_overlap(a.data(), static_cast<int>(a.size() / 3) - 1, b.data(), static_cast<int>(b.size() / 3) - 1,
                           3, contact);
}

const std::vector<double> kUnitTet = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

Mesh box(int n, std::uint64_t seed, double size = 1.0, double bad = 0.02) {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = n;
  p.seed = seed;
  p.size = size;
  p.bad_fraction = bad;
  return box_tetrahedra(p);
}

Mesh square(int n, std::uint64_t seed, double size = 1.0) {
  SquareSampleParams p;
  p.nx = p.ny = n;
  p.seed = seed;
  p.size = size;
  return square_triangles(p);
}

// The cells a file's connected pieces: the cells of the component holding cell `first` only.
Mesh component_of(const Mesh& m, std::size_t first) {
  const std::size_t k = static_cast<std::size_t>(m.vertices_per_cell());
  std::vector<int> comp(m.cell_count(), -1);
  std::vector<std::size_t> stack{first};
  comp[first] = 0;
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    for (std::size_t o = 0; o < m.cell_count(); ++o) {
      if (comp[o] >= 0) continue;
      bool shares = false;
      for (std::size_t i = 0; i < k && !shares; ++i)
        for (std::size_t j = 0; j < k && !shares; ++j) shares = m.cells[c * k + i] == m.cells[o * k + j];
      if (shares) {
        comp[o] = 0;
        stack.push_back(o);
      }
    }
  }
  Mesh out = m;
  out.cells.clear();
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (comp[c] == 0)
      out.cells.insert(out.cells.end(), m.cells.begin() + static_cast<std::ptrdiff_t>(c * k),
                       m.cells.begin() + static_cast<std::ptrdiff_t>((c + 1) * k));
  return compact_vertices(out);
}

// Every `stride`-th cell of a mesh (vertices compacted).
Mesh every_nth_cell(const Mesh& m, std::size_t stride) {
  const std::size_t k = static_cast<std::size_t>(m.vertices_per_cell());
  Mesh out = m;
  out.cells.clear();
  out.regions.clear();
  out.cell_attributes.clear();
  for (std::size_t c = 0; c < m.cell_count(); c += stride)
    out.cells.insert(out.cells.end(), m.cells.begin() + static_cast<std::ptrdiff_t>(c * k),
                     m.cells.begin() + static_cast<std::ptrdiff_t>((c + 1) * k));
  return compact_vertices(out);
}

Mesh tetrahedralise(const Mesh& surface, const std::string& name) {
  return engines::remesh(surface, engines::MeshRequest{}, "tetgen", name).mesh;
}

void expect_same(const StepResult& fast, const StepResult& slow, bool compare_involved, const char* what) {
  QVERIFY2(fast.tagged == slow.tagged, (std::string(what) + ": tagged cells differ: " +
                                        std::to_string(fast.tagged_count) + " vs " + std::to_string(slow.tagged_count))
                                           .c_str());
  QCOMPARE(fast.tagged_count, slow.tagged_count);
  QCOMPARE(fast.vertex_rule_count, slow.vertex_rule_count);
  QCOMPARE(fast.vertices_inside, slow.vertices_inside);
  if (compare_involved) QVERIFY2(fast.involved == slow.involved, what);
}

}  // namespace

class TestCollision : public QObject {
  Q_OBJECT

 private slots:
  void predicates_are_exact() {
    // Points on a line through large coordinates: the double determinant is dominated by rounding.
    const double a[3] = {1e8 + 0.1, 1e8 + 0.2, 0.3}, b[3] = {1e8 + 0.4, 1e8 + 0.5, 0.3};
    double c[3] = {0, 0, 0.3};
    c[0] = a[0] + (b[0] - a[0]) * 2;  // exactly representable here: on the line through a and b
    c[1] = a[1] + (b[1] - a[1]) * 2;
    const double fa[2] = {a[0], a[1]}, fb[2] = {b[0], b[1]}, fc[2] = {c[0], c[1]};
    QCOMPARE(orient2d(fa, fb, fc), cgal_orient2d(fa, fb, fc));
    // orient2d / orient3d agree with CGAL's exact predicates on near-degenerate random points, and
    // geometry's orientation (which uses them) with both.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 20000; ++i) {
      double p[6] = {u(rng), u(rng), u(rng), u(rng), 0, 0};
      const double t = u(rng);
      p[4] = p[0] + t * (p[2] - p[0]);  // nearly on the line
      p[5] = p[1] + t * (p[3] - p[1]);
      QCOMPARE(orient2d(p, p + 2, p + 4), cgal_orient2d(p, p + 2, p + 4));
      QCOMPARE(orientation(p, 2), cgal_orient2d(p, p + 2, p + 4));
      double q[12];
      for (double& x : q) x = u(rng);
      for (int k = 0; k < 3; ++k)
        q[9 + k] = q[k] + t * (q[3 + k] - q[k]) + (1 - t) * (q[6 + k] - q[k]);  // nearly in the plane
      QCOMPARE(orient3d(q, q + 3, q + 6, q + 9), cgal_orient3d(q, q + 3, q + 6, q + 9));
      QCOMPARE(orientation(q, 3), cgal_orient3d(q, q + 3, q + 6, q + 9));
    }
    const double z0[3] = {0, 0, 0}, x1[3] = {1, 0, 0}, x2[3] = {2, 0, 0}, y1[3] = {0, 1, 0};
    QVERIFY(cross_is_zero(z0, x1, z0, x2));
    QVERIFY(!cross_is_zero(z0, x1, z0, y1));
  }

  void overlap_rules_in_3d() {
    // Crossing edge through face with no vertex of either inside the other.
    const std::vector<double> needle = {0.2, 0.2, -1, 0.2, 0.2, 2, 0.26, 0.2, -1, 0.2, 0.26, 2};
    QVERIFY(overlap3(kUnitTet, needle));
    {
      Mesh a = test::single_cell(3, kUnitTet), b = test::single_cell(3, needle);
      const StepResult v = brute_force(a, b, {Mode::Vertex, false});
      QCOMPARE(v.tagged_count, std::size_t{0});
      const StepResult o = brute_force(a, b, {Mode::Overlap, false});
      QCOMPARE(o.tagged_count, std::size_t{1});
    }
    // Touching along a face, an edge, at a vertex: contact, not overlap.
    const std::vector<double> below = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1};
    const std::vector<double> edge = {1, 0, 0, 0, 1, 0,
                                      1, 1, 0, 1, 1, 1};  // shares edge (1,0,0)-(0,1,0)? only touches it
    const std::vector<double> corner = {0, 0, 1, 1, 1, 2, -1, 1, 2, 0, -1, 2};
    for (const auto* other : {&below, &edge, &corner}) {
      QVERIFY(!overlap3(kUnitTet, *other));
      QVERIFY(overlap3(kUnitTet, *other, true));
    }
    // Identical, nested, disjoint, separated by a hair.
    QVERIFY(overlap3(kUnitTet, kUnitTet));
    QVERIFY(overlap3(kUnitTet, {0.1, 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 0.2}));
    QVERIFY(!overlap3(kUnitTet, {2, 0, 0, 3, 0, 0, 2, 1, 0, 2, 0, 1}, true));
    const double e = std::nextafter(1.0, 2.0);
    QVERIFY(!overlap3(kUnitTet, {e, 0, 0, 2, 0, 0, e, 1, 0, e, 0, 1}, true));
    // A triangle crossing a tetrahedron; a triangle in one of its faces; one touching an edge.
    QVERIFY(overlap3(kUnitTet, {0.1, 0.1, -1, 0.1, 0.1, 2, 3, 3, 0.5}));
    QVERIFY(!overlap3(kUnitTet, {0.1, 0.1, 0, 0.5, 0.1, 0, 0.1, 0.5, 0}));
    QVERIFY(overlap3(kUnitTet, {0.1, 0.1, 0, 0.5, 0.1, 0, 0.1, 0.5, 0}, true));
    // Two surface triangles: crossing, sharing an edge at an angle, coplanar overlapping.
    const std::vector<double> t0 = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    QVERIFY(overlap3(t0, {0.2, 0.2, -1, 0.2, 0.2, 1, 2, 2, 0.5}));
    QVERIFY(!overlap3(t0, {0, 0, 0, 1, 0, 0, 0, 0, 1}));
    QVERIFY(overlap3(t0, {0, 0, 0, 1, 0, 0, 0, 0, 1}, true));
    QVERIFY(!overlap3(t0, {0.1, 0.1, 0, 2, 0.1, 0, 0.1, 2, 0}));
    QVERIFY(overlap3(t0, {0.1, 0.1, 0, 2, 0.1, 0, 0.1, 2, 0}, true));
    QVERIFY(!overlap3(t0, {1, 1, 0, 2, 1, 0, 1, 2, 0}, true));  // coplanar, apart
  }

  void overlap_rules_in_2d() {
    auto tri = [](std::vector<double> xy) {
      std::vector<double> out;
      for (std::size_t i = 0; i < 3; ++i) out.insert(out.end(), {xy[2 * i], xy[2 * i + 1], 0.0});
      return out;
    };
    const auto a = tri({0, 0, 1, 0, 0, 1});
    auto ov = [&](const std::vector<double>& b, bool contact) {
      return simplices_overlap(a.data(), 2, b.data(), 2, 2, contact);
    };
    QVERIFY(ov(tri({0.2, 0.2, 2, 0.2, 0.2, 2}), false));
    QVERIFY(!ov(tri({1, 0, 0, 1, 1, 1}), false));  // shares the edge
    QVERIFY(ov(tri({1, 0, 0, 1, 1, 1}), true));
    QVERIFY(!ov(tri({1, 0, 2, 0, 2, 1}), false));  // a vertex
    QVERIFY(ov(tri({1, 0, 2, 0, 2, 1}), true));
    // Star of David: no vertex of either inside the other... (they are: use a crossing pair)
    QVERIFY(ov(tri({-0.5, 0.3, 1.5, 0.3, 0.5, -1}), false));
  }

  void accelerated_equals_brute_force_on_generated_pairs() {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    for (int trial = 0; trial < 6; ++trial) {
      const Mesh a = box(5, 1 + static_cast<std::uint64_t>(trial));
      const Mesh b = box(4, 100 + static_cast<std::uint64_t>(trial), 0.7, 0.1);
      const Transform place = Transform::translation(u(rng), u(rng), u(rng)) *
                              Transform::rotation(60 * u(rng), {u(rng), u(rng), 1}, {0.35, 0.35, 0.35});
      for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
        for (bool contact : {false, true}) {
          const Options o{mode, contact};
          Collider collider(a, b, o);
          const StepResult fast = collider.run(place);
          const StepResult slow = brute_force(a, b, o, place);
          expect_same(fast, slow, mode == Mode::Vertex && !contact, "box pair");
          QVERIFY(mode == Mode::Vertex || fast.vertex_rule_count <= fast.tagged_count);
        }
      }
    }
    // 2D squares.
    for (int trial = 0; trial < 4; ++trial) {
      const Mesh a = square(12, 3 + static_cast<std::uint64_t>(trial));
      const Mesh b = square(7, 50 + static_cast<std::uint64_t>(trial), 0.5);
      const Transform place =
          Transform::translation(u(rng), u(rng), 0) * Transform::rotation(90 * u(rng), {0, 0, 1}, {0.25, 0.25, 0});
      for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
        Collider collider(a, b, {mode, false});
        expect_same(collider.run(place), brute_force(a, b, {mode, false}, place), mode == Mode::Vertex, "square pair");
      }
    }
  }

  void a_copy_on_itself() {
    // Every vertex of A is a vertex of B: strictly inside no cell; overlap tags every cell.
    const Mesh a = box(4, 5);
    Collider v(a, a, {Mode::Vertex, false});
    QCOMPARE(v.run(Transform::identity()).tagged_count, std::size_t{0});
    Collider o(a, a, {Mode::Overlap, false});
    const StepResult r = o.run(Transform::identity());
    QCOMPARE(r.tagged_count, a.cell_count());
    QCOMPARE(r.vertex_rule_count, std::size_t{0});
    Collider c(a, a, {Mode::Vertex, true});
    QCOMPARE(c.run(Transform::identity()).tagged_count, a.cell_count());
  }

  void walking_along_a_path_matches_brute_force() {
    const Mesh a = box(6, 2);
    const Mesh b = box(4, 9, 0.5, 0.05);
    Path path;
    path.move = {1.2, 0.4, 0.3};
    path.degrees = 90;
    path.axis = {0.3, 0.2, 1};
    path.pivot = {0.25, 0.25, 0.25};
    path.steps = 12;
    const Transform start = Transform::translation(-0.4, 0.1, 0.2);
    for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
      Collider collider(a, b, {mode, false});
      std::size_t total = 0;
      for (int k = 0; k <= path.steps; ++k) {
        const Transform t = path.at_step(k, start);
        const StepResult fast = collider.run(t);
        expect_same(fast, brute_force(a, b, {mode, false}, t), mode == Mode::Vertex, "path step");
        total += fast.tagged_count;
      }
      QVERIFY(total > 0);
    }
    // Backwards along the same path (hints from far away) still agrees.
    Collider collider(a, b, {Mode::Vertex, false});
    for (int k = path.steps; k >= 0; k -= 3) {
      const Transform t = path.at_step(k, start);
      expect_same(collider.run(t), brute_force(a, b, {Mode::Vertex, false}, t), true, "backwards");
    }
  }

  void placements_of_a_and_b_are_relative() {
    const Mesh a = box(4, 3), b = box(3, 4, 0.5);
    const Transform ta = Transform::translation(3, 1, 0) * Transform::rotation(30, {0, 0, 1});
    const Transform tb = Transform::translation(0.3, 0.1, 0.2);
    Collider c(a, b, {Mode::Vertex, false});
    const StepResult moved_both = c.run(ta * tb, ta);
    const StepResult moved_b = c.run(tb);
    // b lies inside a here: the counts must be positive, or the comparison would prove nothing.
    QVERIFY(moved_b.tagged_count > 0);
    QCOMPARE(moved_both.tagged_count, moved_b.tagged_count);
    QVERIFY(moved_both.tagged == moved_b.tagged);
    // Moving both by the same placement keeps the answer; moving only a by it does not.
    const StepResult moved_a_only = c.run(tb, ta);
    QVERIFY(moved_a_only.tagged_count != moved_b.tagged_count);
  }

  void path_positions() {
    Path p;
    p.move = {2, 0, 0};
    p.degrees = 90;
    p.axis = {0, 0, 1};
    p.pivot = {1, 0, 0};
    p.steps = 4;
    const auto origin = p.at_step(0).apply({0, 0, 0});
    QCOMPARE(origin[0], 0.0);
    const auto end = p.at_step(4).apply({0, 0, 0});  // rotated about (1,0,0) by 90: (1,-1,0), then +2 x
    QVERIFY(std::fabs(end[0] - 3) < 1e-12 && std::fabs(end[1] + 1) < 1e-12);
    Path k;
    k.keyframes = {{{0, 0, 0}, 0}, {{1, 0, 0}, 0}, {{1, 1, 0}, 0}};
    k.steps = 4;
    const auto mid = k.at_step(2).apply({0, 0, 0});
    QVERIFY(std::fabs(mid[0] - 1) < 1e-12 && std::fabs(mid[1]) < 1e-12);
    const auto q = k.at_step(3).apply({0, 0, 0});
    QVERIFY(std::fabs(q[0] - 1) < 1e-12 && std::fabs(q[1] - 0.5) < 1e-12);
    const Transform t = Transform::translation(1, 2, 3) * Transform::rotation(37, {1, 2, 3}, {0.5, 0, 0});
    const auto back = t.inverse().apply(t.apply({0.3, -0.7, 0.9}));
    QVERIFY(std::fabs(back[0] - 0.3) < 1e-12 && std::fabs(back[1] + 0.7) < 1e-12 && std::fabs(back[2] - 0.9) < 1e-12);
  }

  void collision_free_and_merged_meshes() {
    const Mesh a = box(5, 1);  // two regions
    const Mesh b = box(3, 2, 0.5);
    const Transform tb = Transform::translation(0.4, 0.4, 0.4);
    Collider c(a, b, {Mode::Overlap, false});
    const StepResult r = c.run(tb);
    QVERIFY(r.tagged_count > 0 && r.tagged_count < a.cell_count());
    const Mesh free = collision_free(a, r);
    QCOMPARE(free.cell_count(), a.cell_count() - r.tagged_count);
    QVERIFY(free.has_regions());
    validate(free);
    // Nothing left of A overlaps B.
    Collider again(free, b, {Mode::Overlap, false});
    QCOMPARE(again.run(tb).tagged_count, std::size_t{0});
    const Mesh merged = merge_with(free, b, tb);
    validate(merged);
    QCOMPARE(merged.cell_count(), free.cell_count() + b.cell_count());
    const Attribute* part = merged.find_cell_attribute("part");
    QVERIFY(part);
    QCOMPARE(part->values.back(), 1.0);
    QCOMPARE(merged.regions.back(), 2 + 1 + b.regions.back());
    // The volumes add up: A's kept cells plus B's.
    QVERIFY(std::fabs(total_measure(merged) - total_measure(free) - total_measure(b)) < 1e-9);
  }

  void shared_pairs() {
    AMESH_REQUIRE_SHARED_DATA();
    const std::string dir = test::shared_file("meshes/collision/");
    // The cubes touch along an edge only: contact, not collision, in every mode.
    const Mesh cube = io::read_mesh(dir + "cube.off"), moved = io::read_mesh(dir + "translated-cube.off");
    {
      const Options o{Mode::Overlap, false};
      Collider c(cube, moved, o);
      QCOMPARE(c.run(Transform::identity()).tagged_count, std::size_t{0});
      Collider touch(cube, moved, {Mode::Overlap, true});
      const StepResult t = touch.run(Transform::identity());
      QVERIFY(t.tagged_count > 0);
      expect_same(t, brute_force(cube, moved, {Mode::Overlap, true}), false, "cubes, contact");
      const Mesh solid_a = tetrahedralise(cube, "cube.off"), solid_b = tetrahedralise(moved, "translated-cube.off");
      for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
        Collider s(solid_a, solid_b, {mode, false});
        QCOMPARE(s.run(Transform::identity()).tagged_count, std::size_t{0});
        Collider sc(solid_a, solid_b, {mode, true});
        const StepResult contact = sc.run(Transform::identity());
        QVERIFY(contact.tagged_count > 0);
        expect_same(contact, brute_force(solid_a, solid_b, {mode, true}), false,
                    "solid cubes, contact");  // holders on shared faces: any of the cells
      }
      // Vertex mode against a surface is refused with a clear message.
      try {
        Collider bad(cube, moved, {Mode::Vertex, false});
        QFAIL("vertex mode against a surface was accepted");
      } catch (const InvalidMeshError& e) {
        QVERIFY(std::string(e.what()).find("vertex mode needs a mesh B that fills its space") != std::string::npos);
      }
    }
    // The small sphere lies strictly inside the large one: the surfaces never meet; every cell of
    // the small one lies in the large solid.
    {
      const Mesh small = io::read_mesh(dir + "sphere_r0.5.off"), large = io::read_mesh(dir + "larger_sphere_r1.off");
      Collider surfaces(small, large, {Mode::Overlap, true});
      QCOMPARE(surfaces.run(Transform::identity()).tagged_count, std::size_t{0});
      const Mesh solid = tetrahedralise(large, "larger_sphere_r1.off");
      for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
        Collider c(small, solid, {mode, false});
        const StepResult r = c.run(Transform::identity());
        QCOMPARE(r.tagged_count, small.cell_count());
        expect_same(r, brute_force(small, solid, {mode, false}), mode == Mode::Vertex, "spheres");
      }
    }
    // A triangle crossing a tetrahedron: the vertex test misses it, the overlap test finds it.
    {
      const Mesh file = io::read_mesh(dir + "tetra_intersected_by_triangle.off");
      const Mesh tet_surface = component_of(file, 0), triangle = component_of(file, 4);
      QCOMPARE(tet_surface.cell_count(), std::size_t{4});
      QCOMPARE(triangle.cell_count(), std::size_t{1});
      const Mesh tet = tetrahedralise(tet_surface, "tetra_intersected_by_triangle.off");
      Collider v(triangle, tet, {Mode::Vertex, false});
      const StepResult rv = v.run(Transform::identity());
      Collider o(triangle, tet, {Mode::Overlap, false});
      const StepResult ro = o.run(Transform::identity());
      QCOMPARE(ro.tagged_count, std::size_t{1});
      QVERIFY(rv.tagged_count <= ro.tagged_count);
      Collider surfaces(triangle, tet_surface, {Mode::Overlap, false});
      QCOMPARE(surfaces.run(Transform::identity()).tagged_count, std::size_t{1});
    }
  }

  void cow_against_the_elephant() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh cow = io::read_mesh(test::shared_file("meshes/surface/cow.off"));
    const Mesh elephant = io::read_mesh(test::shared_file("meshes/surface/elephant.off"));
    const Mesh solid = tetrahedralise(elephant, "elephant.off");
    for (Mode mode : {Mode::Vertex, Mode::Overlap}) {
      // The brute force of the overlap mode tests every pair: a tenth of the cow keeps it short.
      const Mesh a = mode == Mode::Vertex ? cow : every_nth_cell(cow, 10);
      Collider c(a, solid, {mode, false});
      const StepResult fast = c.run(Transform::identity());
      QVERIFY(fast.tagged_count > 0);
      expect_same(fast, brute_force(a, solid, {mode, false}), mode == Mode::Vertex, "cow in elephant");
    }
  }

  void cancel_and_errors() {
    const Mesh a = box(12, 1), b = box(8, 2, 0.5);
    Collider c(a, b, {Mode::Overlap, false});
    CancelFlag flag{true};
    Progress progress([](const std::string&, double) {}, &flag);
    QVERIFY_THROWS_EXCEPTION(Cancelled, c.run(Transform::identity(), Transform::identity(), &progress));
    Mesh segments;
    segments.dimension = 2;
    segments.cell_dimension = 1;
    segments.points = {0, 0, 1, 0};
    segments.cells = {0, 1};
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, Collider(segments, b, {Mode::Overlap, false}));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_mode("sideways"));
  }
};

QTEST_APPLESS_MAIN(TestCollision)
#include "test_collision.moc"
