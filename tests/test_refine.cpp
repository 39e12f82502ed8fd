// Quality refinement (core/refine): the invariants on every shared tetrahedral and triangle mesh
// and on generated bad meshes (the worst cell never gets worse, no inverted cell, the boundary,
// the volume of the whole and of every region and the regions kept), perturbed good meshes
// brought back, the thesis' method, orientation, unchanged input with its reason, cancel,
// class targets, attributes, the boundary's bounds and errors.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/engines/mesher.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/refine/improve.h"
#include "core/refine/refine_detail.h"
#include "refine_support.h"

using namespace amesh;
using namespace amesh::refine;
using namespace amesh::test;

class TestRefine : public QObject {
  Q_OBJECT

 private slots:
  void generated_meshes_keep_every_invariant() {
    for (const Mesh& m : {box(6, 0.1), box(5, 0.3, 7)}) {
      for (BoundaryPolicy policy : {BoundaryPolicy::Keep, BoundaryPolicy::Shape, BoundaryPolicy::Free}) {
        const RefineResult r = check_invariants(m, policy, "box");
        QVERIFY(r.changed);
        QVERIFY2(worst(r.mesh) > 0.25, qPrintable(QString::number(worst(r.mesh))));
      }
    }
    for (const Mesh& m : {square(12, 0.1), square(20, 0.3, 9)}) {
      for (BoundaryPolicy policy : {BoundaryPolicy::Keep, BoundaryPolicy::Shape, BoundaryPolicy::Free}) {
        const RefineResult r = check_invariants(m, policy, "square", 30, QualityMeasure::MinAngle);
        QVERIFY(r.changed);
        QVERIFY2(worst(r.mesh, QualityMeasure::MinAngle) > 25.0,
                 qPrintable(QString::number(worst(r.mesh, QualityMeasure::MinAngle))));
        check_invariants(m, policy, "square", 10, QualityMeasure::Shape);
      }
    }
  }

  void every_measure_is_an_objective() {
    const Mesh m = box(4, 0.2, 11);
    for (QualityMeasure measure : all_quality_measures()) {
      const RefineResult r = check_invariants(m, BoundaryPolicy::Keep, "box", 10, measure, Strategy::Improve);
      QVERIFY2(r.changed, qPrintable(QString::fromStdString(std::string(measure_name(measure)))));
    }
  }

  void shared_meshes_keep_every_invariant() {
    AMESH_REQUIRE_SHARED_DATA();
    for (const char* file : {"meshes/tet/elephant.1.node", "meshes/tet/sphere.1.node", "meshes/tet/sphere_cgal.mesh"}) {
      const Mesh m = io::read_mesh(test::shared_file(file));
      for (BoundaryPolicy policy : {BoundaryPolicy::Keep, BoundaryPolicy::Shape, BoundaryPolicy::Free}) {
        const RefineResult r = check_invariants(m, policy, file, 8, QualityMeasure::Shape, Strategy::Improve);
        QVERIFY2(worst(r.mesh) > worst(m), file);
      }
    }
    for (const char* file : {"meshes/pslg2d/A.poly", "meshes/pslg2d/face.poly", "meshes/pslg2d/fish_cgal.poly"}) {
      const Mesh m = mesh_poly(test::shared_file(file));
      for (BoundaryPolicy policy : {BoundaryPolicy::Keep, BoundaryPolicy::Shape, BoundaryPolicy::Free})
        check_invariants(m, policy, file, 8, QualityMeasure::MinAngle);
    }
  }

  void engine_and_combined_strategies_keep_every_invariant() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh elephant = io::read_mesh(test::shared_file("meshes/tet/elephant.1.node"));
    const Mesh sphere = io::read_mesh(test::shared_file("meshes/tet/sphere_cgal.mesh"));
    for (const Mesh* m : {&elephant, &sphere}) {
      for (Strategy strategy : {Strategy::Engine, Strategy::Combined}) {
        for (BoundaryPolicy policy : {BoundaryPolicy::Keep, BoundaryPolicy::Shape}) {
          const RefineResult r = check_invariants(*m, policy, "shared mesh", 30, QualityMeasure::Shape, strategy);
          QVERIFY(r.changed);
        }
      }
    }
    // TetGen -rYq1.4/15O9/7o/135 alone reaches 0.182 on the elephant; after it, local improvement
    // lifts the worst cell above the goal of 0.3.
    RefineParams params;
    params.strategy = Strategy::Engine;
    const double tetgen = worst(refine::refine(elephant, params).mesh);
    QVERIFY2(std::abs(tetgen - 0.182) < 0.002, qPrintable(QString::number(tetgen)));
    params.strategy = Strategy::Combined;
    const double combined = worst(refine::refine(elephant, params).mesh);
    QVERIFY2(combined >= 0.3, qPrintable(QString::number(combined)));
    // A flat-faceted box under keep: TetGen flips faces within facets, so its pass is refused
    // (and said so); the combined strategy goes on with local improvement alone.
    const Mesh b = box(5, 0.3, 7);
    params.boundary = BoundaryPolicy::Keep;
    const RefineResult r = refine::refine(b, params);
    QVERIFY(!r.warnings.empty());
    QVERIFY2(r.warnings.front().find("keep forbids") != std::string::npos, r.warnings.front().c_str());
    QVERIFY(worst(r.mesh) > worst(b));
    // Auto does not run local improvement a second time when the engine's pass is refused (its
    // second run ends there): improve's result, with the reason.
    params.strategy = Strategy::Auto;
    params.target.threshold = 0.9;                   // (beyond reach: the second run is tried)
    params.max_iterations = kSlowdown > 1 ? 3 : 10;  // (lighter under the sanitizers)
    const RefineResult a = refine::refine(b, params);
    QVERIFY(!a.target_met);
    QVERIFY(a.strategy_used == Strategy::Improve);
    QVERIFY(!a.warnings.empty());
    QVERIFY2(a.warnings.back().find("ended at once") != std::string::npos &&
                 a.warnings.back().find("keep forbids") != std::string::npos,
             a.warnings.back().c_str());
    params.strategy = Strategy::Improve;
    const RefineResult i = refine::refine(b, params);
    QCOMPARE(a.mesh.points, i.mesh.points);
    QCOMPARE(a.mesh.cells, i.mesh.cells);
  }

  void triangles_refined_by_delaunay_refinement() {
    // The 2D engine pass: CGAL's Delaunay refinement of the triangulation itself, under shape
    // (boundary edges split at midpoints) and free; keep refuses it.
    Mesh m = square(20, 0.3, 9);
    m.regions.resize(m.cell_count());
    for (std::size_t c = 0; c < m.cell_count(); ++c) m.regions[c] = cell_barycentre(m, c)[0] < 0.5 ? 1 : 2;
    // A linear vertex attribute is reproduced exactly at the new vertices, a cell attribute per
    // region stays the region's.
    Attribute linear{"f", 1, {}}, tag{"tag", 1, {}};
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      linear.values.push_back(2 * m.points[2 * v] + 3 * m.points[2 * v + 1]);
    for (Index r : m.regions) tag.values.push_back(10.0 * r);
    m.set_vertex_attribute(linear);
    m.set_cell_attribute(tag);
    for (Strategy strategy : {Strategy::Engine, Strategy::Combined}) {
      for (BoundaryPolicy policy : {BoundaryPolicy::Shape, BoundaryPolicy::Free}) {
        const RefineResult r =
            check_invariants(m, policy, "square with regions", 30, QualityMeasure::MinAngle, strategy);
        QVERIFY(r.changed);
        QVERIFY2(worst(r.mesh, QualityMeasure::MinAngle) >= 30.0,
                 qPrintable(QString::number(worst(r.mesh, QualityMeasure::MinAngle))));
        // Every input vertex stays where it was, with its number.
        QVERIFY(r.mesh.vertex_count() > m.vertex_count());
        QVERIFY(std::equal(m.points.begin(), m.points.end(), r.mesh.points.begin()));
        const Attribute* f = r.mesh.find_vertex_attribute("f");
        const Attribute* t = r.mesh.find_cell_attribute("tag");
        QVERIFY(f && t);
        for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v)
          QVERIFY(std::abs(f->values[v] - (2 * r.mesh.points[2 * v] + 3 * r.mesh.points[2 * v + 1])) < 1e-9);
        for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) QCOMPARE(t->values[c], 10.0 * r.mesh.regions[c]);
        // Every new triangle lies in an input triangle of its region (the areas are checked above).
        for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) {
          const auto b = cell_barycentre(r.mesh, c);
          Index region = -1;
          for (std::size_t k = 0; k < m.cell_count() && region < 0; ++k)
            if (point_in_cell(m, k, b.data()) == Containment::Inside) region = m.regions[k];
          QCOMPARE(r.mesh.regions[c], region);
        }
      }
    }
    // The target's angle up to 33 degrees.
    RefineParams params;
    params.strategy = Strategy::Engine;
    params.boundary = BoundaryPolicy::Shape;
    params.target.measure = QualityMeasure::MinAngle;
    params.target.threshold = 33;
    params.max_growth = 10;
    QVERIFY(worst(refine::refine(m, params).mesh, QualityMeasure::MinAngle) >= 33.0);
    // Auto tries it too and returns the better.
    params.strategy = Strategy::Auto;
    const RefineResult a = refine::refine(m, params);
    QVERIFY(a.strategy_used == Strategy::Combined);
    QVERIFY(!a.warnings.empty());
    QVERIFY2(a.warnings.back().find("met the target") != std::string::npos, a.warnings.back().c_str());
    QVERIFY(worst(a.mesh, QualityMeasure::MinAngle) >= 33.0);
    params.boundary = BoundaryPolicy::Keep;
    params.strategy = Strategy::Engine;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(m, params));
    params.strategy = Strategy::Auto;
    QVERIFY(refine::refine(m, params).strategy_used == Strategy::Improve);
  }

  void delaunay_refinement_keeps_holes() {
    AMESH_REQUIRE_SHARED_DATA();
    // A.poly has a hole (the letter's counter), face.poly several.
    for (const char* file : {"meshes/pslg2d/A.poly", "meshes/pslg2d/face.poly"}) {
      const Mesh m = mesh_poly(test::shared_file(file));
      // (A.poly's 29 triangles need 108 at 30 degrees: more than 3 x.)
      const RefineResult r =
          check_invariants(m, BoundaryPolicy::Shape, file, 30, QualityMeasure::MinAngle, Strategy::Engine, 10.0);
      QVERIFY2(worst(r.mesh, QualityMeasure::MinAngle) >= 30.0, file);
      QVERIFY(r.mesh.cell_count() <= 10 * m.cell_count());
      // The area is checked above; the topology too: V - E + F = pieces - holes stays.
      auto euler = [](const Mesh& x) {
        const auto f = static_cast<long>(x.cell_count()), b = static_cast<long>(hull(x).cell_count());
        return static_cast<long>(x.vertex_count()) - (3 * f + b) / 2 + f;
      };
      QCOMPARE(euler(r.mesh), euler(m));
      QVERIFY(euler(m) < 1);  // (it has holes)
    }
  }

  void elephant_beats_tetgen_on_the_worst_cell() {
    AMESH_REQUIRE_SHARED_DATA();
    // TetGen -rYq1.4/15O9/7o/135 reaches min shape 0.182 on this mesh (issue 10's table); the
    // default (auto: improve, which meets it with composite insertion, so TetGen is not tried)
    // reaches the goal of 0.3.
    const Mesh m = io::read_mesh(test::shared_file("meshes/tet/elephant.1.node"));
    RefineParams params;
    const RefineResult r = refine::refine(m, params);
    QVERIFY2(worst(r.mesh) >= 0.3, qPrintable(QString::number(worst(r.mesh))));
    QVERIFY(r.strategy_used == Strategy::Improve);
    QVERIFY(!std::isnan(r.boundary_bound));
    QVERIFY(r.boundary_bound >= worst(r.mesh));
    QCOMPARE(r.bound_face.size(), std::size_t{3});
    // A dihedral target: the shape objective first, then the angle (the angle alone as the
    // objective reached 16.3 degrees here, 25.45 without insertion into edge rings and the
    // composite insertion); the boundary's bound is in the target's degrees.
    const RefineResult d =
        check_invariants(m, BoundaryPolicy::Keep, "elephant", 30, QualityMeasure::MinAngle, Strategy::Improve);
    QVERIFY(d.target_met);
    QVERIFY2(worst(d.mesh, QualityMeasure::MinAngle) >= 30.0,
             qPrintable(QString::number(worst(d.mesh, QualityMeasure::MinAngle))));
    QVERIFY2(d.boundary_bound >= worst(d.mesh, QualityMeasure::MinAngle) && d.boundary_bound <= 180.0,
             qPrintable(QString::number(d.boundary_bound)));
    // The growth limit holds for the engine's pass too (TetGen made 111,329 cells of these 8,284
    // under free with a max-angle target, at a limit of 3 x).
    RefineParams grow;
    grow.boundary = BoundaryPolicy::Free;
    grow.strategy = Strategy::Combined;
    grow.target.measure = QualityMeasure::MaxAngle;
    grow.target.threshold = 140;
    grow.max_iterations = 3;
    const RefineResult g = refine::refine(m, grow);
    QVERIFY2(g.mesh.cell_count() <= 3 * m.cell_count(), qPrintable(QString::number(g.mesh.cell_count())));
  }

  void same_result_on_a_worker_thread() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = io::read_mesh(test::shared_file("meshes/tet/elephant.1.node"));
    RefineParams params;
    params.strategy = Strategy::Improve;
    params.max_iterations = 8;  // enough for insertions, whose new vertices once read beyond an array
    const RefineResult a = refine::refine(m, params);
    const RefineResult a2 = refine::refine(m, params);
    RefineResult b;
    std::thread t([&] { b = refine::refine(m, params); });
    t.join();
    qInfo("main %.6f main again %.6f thread %.6f", worst(a.mesh), worst(a2.mesh), worst(b.mesh));
    QCOMPARE(a.mesh.points, b.mesh.points);
    QCOMPARE(a.mesh.cells, b.mesh.cells);
  }

  void perturbed_good_meshes_come_back() {
    // One region: under keep an interface is boundary too, and perturbing it would bound the result.
    BoxSampleParams bp;
    bp.nx = bp.ny = bp.nz = 6;
    bp.jitter = 0.0;
    bp.bad_fraction = 0.0;
    bp.two_regions = false;
    Mesh good = box_tetrahedra(bp);
    const double reference = worst(good);
    // Push interior vertices at random, keeping every cell positive.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.45 / 6, 0.45 / 6);
    Mesh bad = good;
    const std::size_t nv = bad.vertex_count();
    for (std::size_t v = 0; v < nv; ++v) {
      bool interior = true;
      for (int k = 0; k < 3; ++k) {
        const double x = bad.points[v * 3 + static_cast<std::size_t>(k)];
        interior = interior && x > 1e-9 && x < 1 - 1e-9;
      }
      if (!interior) continue;
      const std::vector<double> saved = bad.points;
      for (int k = 0; k < 3; ++k) bad.points[v * 3 + static_cast<std::size_t>(k)] += u(rng);
      if (count_orientations(bad).negative > 0) bad.points = saved;
    }
    QVERIFY(worst(bad) < 0.1);
    const RefineResult r = check_invariants(bad, BoundaryPolicy::Keep, "perturbed box", 40);
    qInfo("perturbed box: worst %.4f -> %.4f (unperturbed %.4f), %s", worst(bad), worst(r.mesh), reference,
          r.reason.c_str());
    QVERIFY(r.target_met);
    QVERIFY2(worst(r.mesh) >= 0.3,
             qPrintable(QString::number(worst(r.mesh)) + " vs the unperturbed " + QString::number(reference)));
  }

  void thesis_method_is_reproduced_and_never_returned_worse() {
    const Mesh m = box(4, 0.3, 5);
    RefineParams params;
    params.strategy = Strategy::Thesis;
    params.max_iterations = 2;
    const RefineResult r = refine::refine(m, params);
    QCOMPARE(r.history.size(), std::size_t{3});
    // Each row is the evaluation of the remeshed mesh: more cells, the barycentres inserted.
    QVERIFY(r.history[1].cells != r.history[0].cells);
    QVERIFY(r.history[1].vertices >= r.history[0].vertices + r.history[0].below);
    QVERIFY(worst(r.mesh) >= worst(m));
    if (!r.changed) QCOMPARE(r.mesh.points, m.points);
    // 2D through cgal2d: the square's domain and its area stay.
    const Mesh s = square(10, 0.2, 4);
    const RefineResult r2 = refine::refine(s, params);
    QCOMPARE(r2.history.size(), std::size_t{3});
    QVERIFY(std::abs(total_measure(s) - total_measure(r2.mesh)) < 1e-12);
    QVERIFY(worst(r2.mesh) >= worst(s));
    // On the elephant TetGen crashes on the inserted barycentres (some lie close to its facets):
    // contained, the input comes back with the reason.
    if (test::have_shared_data()) {
      const Mesh e = io::read_mesh(test::shared_file("meshes/tet/elephant.1.node"));
      params.max_iterations = 1;
      const RefineResult r3 = refine::refine(e, params);
      QVERIFY(worst(r3.mesh) >= worst(e));
      if (!r3.changed) QVERIFY2(r3.reason.find("engine failed in iteration 1") != std::string::npos, r3.reason.c_str());
    }
  }

  void flipped_meshes_are_refined_as_their_mirror() {
    const Mesh m = box(4, 0.2, 8);
    Mesh flipped = m;
    flip_cells(flipped);
    QVERIFY(count_orientations(flipped).consistently_flipped());
    QCOMPARE(worst(flipped), worst(m));  // scored as the mirror, not as all inverted
    RefineParams params;
    const RefineResult a = refine::refine(m, params);
    const RefineResult b = refine::refine(flipped, params);
    QVERIFY(b.flipped_input);
    QVERIFY(count_orientations(b.mesh).consistently_flipped());
    QCOMPARE(worst(b.mesh), worst(a.mesh));
    // The hull of a flipped mesh still faces outward.
    const Mesh h = hull(flipped);
    QVERIFY(enclosed_volume(h) > 0);
    // Mixed orientation: refused with the cell named.
    Mesh mixed = m;
    std::swap(mixed.cells[2], mixed.cells[3]);
    try {
      refine::refine(mixed, params, nullptr, "mixed.vtu");
      QFAIL("a mesh with an inverted cell was accepted");
    } catch (const InvalidMeshError& e) {
      QVERIFY2(std::string(e.what()).find("mixed.vtu: 1 of") == 0, e.what());
      QVERIFY(std::string(e.what()).find("inverted (cell 0") != std::string::npos);
    }
  }

  void input_comes_back_unchanged_with_the_reason() {
    // Already good.
    const Mesh good = test::regular_tetrahedron();
    RefineParams params;
    RefineResult r = refine::refine(good, params);
    QVERIFY(!r.changed);
    QVERIFY(r.target_met);
    QCOMPARE(r.reason, std::string("the input already meets the target"));
    // A single flat tetrahedron: every vertex and face on the boundary, nothing may change.
    const Mesh flat = test::single_cell(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 0.01});
    r = refine::refine(flat, params);
    QVERIFY(!r.changed);
    QVERIFY(!r.target_met);
    QCOMPARE(r.mesh.points, flat.points);
    QCOMPARE(r.mesh.cells, flat.cells);
    QVERIFY2(r.reason.find("the input is returned unchanged") != std::string::npos, r.reason.c_str());
    // The boundary decides: the face's best apex is far below the target.
    QVERIFY(r.boundary_bound > worst(flat));
  }

  void shape_policy_splits_straight_boundaries() {
    // One flat triangle (a blade): under keep nothing may change; under shape its long edge is
    // split (the new vertex stays on it) and the domain stays exactly. (Its smallest angle is the
    // domain's own: shape and the largest angle improve.)
    const Mesh thin = test::single_cell(2, {0, 0, 10, 0, 5, 0.5});
    RefineParams params;
    params.target.measure = QualityMeasure::MaxAngle;
    QVERIFY(!refine::refine(thin, params).changed);
    const RefineResult r = check_invariants(thin, BoundaryPolicy::Shape, "thin triangle", 30, QualityMeasure::MaxAngle);
    QVERIFY(r.changed);
    QVERIFY(r.mesh.vertex_count() > 3);
    QVERIFY2(worst(r.mesh, QualityMeasure::MaxAngle) <= 90.0 + 1e-9,
             qPrintable(QString::number(worst(r.mesh, QualityMeasure::MaxAngle))));
    QVERIFY(worst(check_invariants(thin, BoundaryPolicy::Shape, "thin triangle", 30).mesh) > worst(thin));
    for (std::size_t v = 3; v < r.mesh.vertex_count(); ++v)
      QVERIFY2(r.mesh.points[v * 2 + 1] >= 0, "a new vertex left the domain");
    // 3D: a flat tetrahedron's faces may be split too; its volume stays.
    const Mesh flat = test::single_cell(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 0.05});
    check_invariants(flat, BoundaryPolicy::Shape, "flat tetrahedron", 30);
  }

  void flat_facets_at_oblique_angles() {
    // Issue 30's case class: flat facets that are not axis planes meeting at oblique angles (a
    // house: walls, a gabled roof, a ridge and eaves; a prism with slanted sides), TetGen's mesh
    // without quality bounds. Under shape boundary edges are split too, their new vertices sliding
    // within their facet or along the crease, and the domain stays exactly (a split vertex once
    // left its facet by 6.6e-8 and the house's volume changed by 1e-9: caught here). The house
    // reaches 38 degrees; so does the prism (36.00 before edge contraction, where five cells
    // shared a flat facet's 180 degrees at a boundary edge; 34.81 without edge splits; 37.98
    // before restarts).
    const Plc house = house_plc();
    const Plc prism = slanted_prism_plc();
    // (Under the sanitizers coarser meshes and fewer iterations: the same paths, a small part of
    // the time; the figures are checked in the other builds.)
    const bool light = kSlowdown > 1;
    for (const auto& [name, domain, size] :
         {std::tuple{"house", house, light ? 0.02 : 0.005}, std::tuple{"prism", prism, light ? 0.02 : 0.003}}) {
      engines::MeshRequest request;
      request.input = domain;
      request.max_size = size;
      const Mesh m = engines::make_engine("tetgen")->mesh(request).mesh;
      QVERIFY2(worst(m, QualityMeasure::MinAngle) < 20, name);
      RefineParams params;
      params.boundary = BoundaryPolicy::Shape;
      params.target.measure = QualityMeasure::MinAngle;
      params.target.threshold = 38;
      params.max_iterations = light ? 6 : 100;
      const RefineResult r = check_invariants(m, params, name);
      const double reached = worst(r.mesh, QualityMeasure::MinAngle);
      const QString figure = QString("%1: %2").arg(name).arg(reached);
      if (r.target_met) {
        QVERIFY2(reached >= 38, qPrintable(figure));
        QVERIFY(std::isnan(r.fan_limit));  // (only for a missed target)
      } else {
        QVERIFY2(!std::isnan(r.fan_limit) && reached <= r.fan_limit + 1e-9, qPrintable(figure));
      }
      // Both meet it: the prism stalled at 37.98 with two cells sharing a slanted edge's 75.96
      // degrees at two edges, until a stalled run went on from its best mesh with a vertex of its
      // worst cells contracted though worse at once (the restart's note is in the history).
      if (!light) {
        QVERIFY2(r.target_met, qPrintable(figure));
        if (std::string(name) == "prism")
          QVERIFY(std::any_of(r.history.begin(), r.history.end(), [](const Iteration& row) {
            return row.note.find("restart from iteration") != std::string::npos;
          }));
      }
      // Under keep 38 is missed: the report names the boundary edge whose domain angle its cells
      // share, which the result cannot beat.
      params.boundary = BoundaryPolicy::Keep;
      params.max_iterations = light ? 3 : std::string(name) == "house" ? 100 : 30;
      const RefineResult k = check_invariants(m, params, name);
      QVERIFY(!k.target_met);
      QVERIFY2(!std::isnan(k.fan_limit) && k.fan_limit_cells >= 1 && k.fan_limit_at.size() == 2, name);
      QVERIFY2(
          worst(k.mesh, QualityMeasure::MinAngle) <= k.fan_limit + 1e-9,
          qPrintable(QString("%1: %2 > %3").arg(name).arg(worst(k.mesh, QualityMeasure::MinAngle)).arg(k.fan_limit)));
      QVERIFY(std::abs(k.fan_limit * k.fan_limit_cells - k.fan_limit_angle) < 1e-9 * k.fan_limit_angle);
      QVERIFY(k.fan_limit_angle >= k.angle_bound - 1e-9);  // (the smallest domain angle is no larger)
      // The boundary faces are the same after one iteration as after all: so is their bound (the
      // best apex of a cell on a face, from the apex it has and from fixed starts; from the apex
      // alone the house's bound was 37.25 after one iteration and 41.73 after a hundred; 60.85 with
      // the fixed starts).
      RefineParams one = params;
      one.max_iterations = 1;
      const RefineResult first = refine::refine(m, one);
      QVERIFY2(std::abs(first.boundary_bound - k.boundary_bound) <= 1e-3 * k.boundary_bound,
               qPrintable(QString("%1: %2 after one iteration, %3 after all")
                              .arg(name)
                              .arg(first.boundary_bound)
                              .arg(k.boundary_bound)));
      QVERIFY(k.boundary_bound >= worst(k.mesh, QualityMeasure::MinAngle));
      // Edge contraction takes a cell away where three shared a gable edge's 90 degrees: the
      // house gets past that old stop at 30.00 (37.22 in bench_refine's 100 iterations, 36.20
      // before restarts). Vertices it removes are not in the result
      // (check_invariants; a vertex enclosed by an insertion's cavity was left in none here).
      if (!light && std::string(name) == "house")
        QVERIFY2(worst(k.mesh, QualityMeasure::MinAngle) > 37.0,
                 qPrintable(QString::number(worst(k.mesh, QualityMeasure::MinAngle))));
      // The prism's shape phase (the first phase of an angle target) ends by the creep rule at
      // 13.82 degrees; the run goes on with the angle itself (22.49), where that stall used to end
      // it.
      if (!light && std::string(name) == "prism")
        QVERIFY2(worst(k.mesh, QualityMeasure::MinAngle) > 20,
                 qPrintable(QString::number(worst(k.mesh, QualityMeasure::MinAngle))));
    }
  }

  void forced_operations_keep_the_domain() {
    // A restart's forced operation (Improver::force_operation), each of the options in turn from
    // the same mesh, as the restarts take them: every cell stays positive, the boundary and the
    // volume stay, a contraction takes one vertex away and a flip adds one cell. (Here directly,
    // so that it runs under the sanitizers too, on a coarse mesh.)
    engines::MeshRequest request;
    request.input = house_plc();
    request.max_size = 0.02;
    const Mesh m = engines::make_engine("tetgen")->mesh(request).mesh;
    const double volume = region_volumes(m).at(0);
    std::size_t done = 0, contractions = 0;
    for (std::size_t skip = 0; skip < 8; ++skip) {
      const auto improver =
          detail::Improver::make(m, QualityMeasure::MinAngle, BoundaryPolicy::Keep, true, 3 * m.cell_count(), {});
      std::string what;
      if (!improver->force_operation(skip, &what)) break;
      ++done;
      const Mesh out = improver->mesh();
      const std::string label = "option " + std::to_string(skip) + ": " + what;
      QVERIFY2(!what.empty(), label.c_str());
      const OrientationCount o = count_orientations(out);
      QVERIFY2(o.negative == 0 && o.degenerate == 0, label.c_str());
      validate(out, label);
      QVERIFY2(boundary_key(out) == boundary_key(m), label.c_str());
      QVERIFY2(std::abs(region_volumes(out).at(0) - volume) <= 1e-11 * volume, label.c_str());
      if (what.find("contracted") != std::string::npos) {
        ++contractions;
        QVERIFY2(out.vertex_count() + 1 == m.vertex_count() && out.cell_count() < m.cell_count(), label.c_str());
      } else {
        QVERIFY2(what.find("flipped") != std::string::npos, label.c_str());
        QVERIFY2(out.vertex_count() == m.vertex_count() && out.cell_count() == m.cell_count() + 1, label.c_str());
      }
    }
    QVERIFY2(done >= 2 && contractions >= 1, qPrintable(QString::number(done)));
    // Triangles: none (restarts are for tetrahedra).
    const Mesh s = square(6, 0.2);
    QVERIFY(!detail::Improver::make(s, QualityMeasure::MinAngle, BoundaryPolicy::Keep, true, 3 * s.cell_count(), {})
                 ->force_operation(0, nullptr));
  }

  void creeping_runs_end_as_stalled() {
    // Ten iterations that take the worst cell less than 2 % of the way to the target, and the
    // count missing it down by less than 2 %, are a stall (runs crept by thousandths of a degree
    // an iteration until the iteration limit).
    Target angle;
    angle.measure = QualityMeasure::MinAngle;
    angle.threshold = 40;
    auto row = [](double worst, std::size_t below) {
      Iteration r;
      r.worst = worst;
      r.below = below;
      return r;
    };
    QVERIFY(!detail::progressed(row(38.03, 100), row(38.0, 100), angle));
    QVERIFY(detail::progressed(row(38.05, 100), row(38.0, 100), angle));
    QVERIFY(!detail::progressed(row(38.0, 99), row(38.0, 100), angle));
    QVERIFY(detail::progressed(row(38.0, 98), row(38.0, 100), angle));
    QVERIFY(detail::progressed(row(38.0, 2), row(38.0, 3), angle));  // (one fewer of few)
    QVERIFY(!detail::progressed(row(37.0, 100), row(38.0, 100), angle));
    // Lower-is-better measures the same way; a class target by any gain.
    Target large;
    large.measure = QualityMeasure::MaxAngle;
    large.threshold = 140;
    QVERIFY(!detail::progressed(row(149.85, 10), row(150.0, 10), large));
    QVERIFY(detail::progressed(row(149.75, 10), row(150.0, 10), large));
    Target slivers;
    slivers.classes = {CellClass::Sliver};
    QVERIFY(detail::progressed(row(0.101, 10), row(0.1, 10), slivers));
    QVERIFY(!detail::progressed(row(0.1, 10), row(0.1, 10), slivers));
    // With further bounds, the lowest relative value (1: all met).
    Iteration a = row(38.0, 10), b = row(38.0, 10);
    b.relative = 0.9;
    a.relative = 0.9015;
    QVERIFY(!detail::progressed(a, b, angle));
    a.relative = 0.9025;
    QVERIFY(detail::progressed(a, b, angle));
  }

  void class_targets_and_history() {
    const Mesh m = box(6, 0.2, 12);
    RefineParams params;
    params.strategy = Strategy::Improve;
    params.target.classes = {CellClass::Sliver, CellClass::Cap};
    params.target.min_degree = 60;
    std::vector<std::string> labels;
    Progress progress([](const std::string&, double) {}, nullptr,
                      [&](const std::string& label, std::shared_ptr<const Mesh> mesh) {
                        QVERIFY(mesh && mesh->cell_count() > 0);
                        labels.push_back(label);
                      });
    const RefineResult r = refine::refine(m, params, &progress);
    QVERIFY(r.history.front().below > 0);
    QVERIFY(r.history.back().below < r.history.front().below / 4);
    QCOMPARE(labels.size(), r.history.size() - 1);
    QCOMPARE(labels.front(), std::string("iteration 1"));
    QCOMPARE(cells_missing(r.mesh, params.target).size(), r.mesh.cell_count());
    const auto missing = cells_missing(r.mesh, params.target);
    QCOMPARE(static_cast<std::size_t>(std::count(missing.begin(), missing.end(), 1)),
             r.history[r.best_iteration].below);
  }

  void attributes_follow_and_runs_repeat() {
    Mesh m = box(4, 0.3, 2);
    Attribute cell_ids{"id", 1, {}};
    for (std::size_t c = 0; c < m.cell_count(); ++c) cell_ids.values.push_back(static_cast<double>(c));
    m.set_cell_attribute(cell_ids);
    Attribute temperature{"temperature", 1, {}};
    for (std::size_t v = 0; v < m.vertex_count(); ++v) temperature.values.push_back(m.points[v * 3]);
    m.set_vertex_attribute(temperature);
    RefineParams params;
    params.strategy = Strategy::Improve;
    const RefineResult a = refine::refine(m, params);
    const RefineResult b = refine::refine(m, params);
    QCOMPARE(a.mesh.points, b.mesh.points);
    QCOMPARE(a.mesh.cells, b.mesh.cells);
    const Attribute* ids = a.mesh.find_cell_attribute("id");
    QVERIFY(ids && ids->values.size() == a.mesh.cell_count());
    for (double id : ids->values) QVERIFY(id >= 0 && id < static_cast<double>(m.cell_count()));
    const Attribute* t = a.mesh.find_vertex_attribute("temperature");
    QVERIFY(t && t->values.size() == a.mesh.vertex_count());
    // Input vertices keep their values; new ones get those of the cell they were put in.
    for (std::size_t v = 0; v < m.vertex_count(); ++v) QCOMPARE(t->values[v], temperature.values[v]);
    for (std::size_t v = m.vertex_count(); v < a.mesh.vertex_count(); ++v)
      QVERIFY(t->values[v] >= 0 && t->values[v] <= 1);
  }

  void cancel_stops_within_a_second() {
    const Mesh m = box(26, 0.1, 4);
    CancelFlag cancel{false};
    Progress progress([](const std::string&, double) {}, &cancel);
    RefineParams params;
    params.max_iterations = 1000;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      cancel = true;
    });
    const auto t0 = std::chrono::steady_clock::now();
    bool cancelled = false;
    try {
      refine::refine(m, params, &progress);
    } catch (const Cancelled&) {
      cancelled = true;
    }
    stopper.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    QVERIFY(cancelled);
    QVERIFY2(seconds < 0.3 + 1.0 * kSlowdown, qPrintable(QString::number(seconds)));
  }

  void limits_stop_the_loop() {
    const Mesh m = box(8, 0.2, 6);
    RefineParams params;
    params.max_iterations = 1;
    params.target.threshold = 0.7;
    RefineResult r = refine::refine(m, params);
    QCOMPARE(r.history.size(), std::size_t{2});
    QVERIFY(!r.target_met);
    QCOMPARE(r.reason, std::string("the iteration limit was reached"));
    params.target.threshold = -1;
    params.max_iterations = 1000;
    params.max_growth = 1.0;
    r = refine::refine(m, params);
    QVERIFY(r.mesh.cell_count() <= m.cell_count());
    params.max_growth = 3.0;
    params.insertion = false;
    r = refine::refine(m, params);
    QCOMPARE(r.mesh.vertex_count(), m.vertex_count());
  }

  void boundary_bounds() {
    // The domain's smallest angle at a boundary edge of a box is 90 degrees.
    const Mesh m = box(3, 0.0, 1, 0.0);
    RefineParams params;
    params.target.threshold = 0.99;
    params.max_iterations = 1;
    const RefineResult r = refine::refine(m, params);
    QVERIFY2(std::abs(r.angle_bound - 90.0) < 1e-9, qPrintable(QString::number(r.angle_bound)));
    QCOMPARE(r.angle_bound_at.size(), std::size_t{2});
    // In 2D: the square's corners.
    const RefineResult r2 = refine::refine(square(4, 0.0), params);
    QVERIFY2(std::abs(r2.angle_bound - 90.0) < 1e-6, qPrintable(QString::number(r2.angle_bound)));
    QVERIFY2(r2.angle_bound_reason == "the domain's angle at vertex", r2.angle_bound_reason.c_str());
    // A boundary edge of 0.01 at a corner of the unit square: the fan of triangles over its 90
    // degrees grows by at most 1 / sin(alpha) per triangle from 0.01 to the side of 1, so with
    // four triangles alpha = asin(100^(-1/4)) = 18.43 degrees at most.
    Mesh graded;
    graded.dimension = graded.cell_dimension = 2;
    graded.points = {0, 0, 0.01, 0, 1, 0, 1, 1, 0, 1};
    graded.cells = {0, 1, 4, 1, 2, 3, 1, 3, 4};
    params.target.measure = QualityMeasure::MinAngle;
    params.target.threshold = 30;
    const RefineResult r3 = refine::refine(graded, params);
    const double expected = std::asin(std::pow(100.0, -0.25)) * 180.0 / M_PI;
    QVERIFY2(std::abs(r3.angle_bound - expected) < 1e-9, qPrintable(QString::number(r3.angle_bound)));
    QCOMPARE(r3.angle_bound_at, std::vector<Index>{0});
    QVERIFY2(
        r3.angle_bound_reason.find("boundary edges of lengths 0.01 and 1 in a sector of 90 deg") != std::string::npos,
        r3.angle_bound_reason.c_str());
    // Under shape the side may be split: Delaunay refinement reaches 30 degrees.
    params.boundary = BoundaryPolicy::Shape;
    params.max_iterations = 30;
    QVERIFY(worst(refine::refine(graded, params).mesh, QualityMeasure::MinAngle) >= 30.0);
  }

  void elephant_meets_three_bounds_at_once() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = io::read_mesh(test::shared_file("meshes/tet/elephant.1.node"));
    // Issue 10's goal under keep, all at once: min dihedral 30 with max dihedral 140 and shape 0.3
    // as further bounds (the defaults otherwise; about 5 s here).
    RefineParams all;
    all.target.measure = QualityMeasure::MinAngle;
    all.target.threshold = 30.0;
    all.target.also = {{QualityMeasure::MaxAngle, 140.0}, {QualityMeasure::Shape, 0.3}};
    const RefineResult three = check_invariants(m, all, "elephant, three bounds");
    QVERIFY(three.target_met);
    QVERIFY2(worst(three.mesh, QualityMeasure::MinAngle) >= 30.0,
             qPrintable(QString::number(worst(three.mesh, QualityMeasure::MinAngle))));
    QVERIFY2(worst(three.mesh, QualityMeasure::MaxAngle) <= 140.0,
             qPrintable(QString::number(worst(three.mesh, QualityMeasure::MaxAngle))));
    QVERIFY2(worst(three.mesh) >= 0.3, qPrintable(QString::number(worst(three.mesh))));
    QVERIFY(worst_relative(three.mesh, all.target) >= 1.0);
    QVERIFY(!std::isnan(three.history.back().relative));
    // Issue 30's goal: 35 degrees with the same bounds (about 15 s here; not under the
    // sanitizers). Local improvement stalls at 33.16, then 34.94, each time at a boundary edge
    // whose fan of cells one interior vertex splits badly; restarts with that vertex contracted
    // (worse at once) get past both.
    if (kSlowdown > 1) return;
    all.target.threshold = 35.0;
    all.max_iterations = 100;
    const RefineResult higher = check_invariants(m, all, "elephant, 35 degrees and two bounds");
    QVERIFY2(higher.target_met, qPrintable(QString::number(worst(higher.mesh, QualityMeasure::MinAngle))));
    QVERIFY(std::any_of(higher.history.begin(), higher.history.end(), [](const Iteration& row) {
      return row.note.find("restart from iteration") != std::string::npos;
    }));
    QVERIFY(worst(higher.mesh, QualityMeasure::MinAngle) >= 35.0);
    QVERIFY(worst(higher.mesh, QualityMeasure::MaxAngle) <= 140.0);
    QVERIFY(worst(higher.mesh) >= 0.3);
  }

  void errors() {
    RefineParams params;
    const Mesh surface = hull(box(2, 0.0));
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, refine::refine(surface, params));
    Mesh empty;
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, refine::refine(empty, params));
    params.max_growth = 0.5;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params = {};
    params.max_iterations = -1;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params = {};
    params.strategy = Strategy::Engine;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(square(2, 0.0), params));
    // Further bounds: with a measure target only, and each with a threshold a value can be taken
    // relative to.
    params = {};
    params.target.also = {{QualityMeasure::MaxAngle, 180.0}};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params.target.also = {{QualityMeasure::Shape, 0.0}};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params.target.also = {{QualityMeasure::Shape, 0.3}};  // (the target's own measure again)
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params.target.also = {{QualityMeasure::MaxAngle, 150.0}, {QualityMeasure::MaxAngle, 140.0}};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    params.target.also = {{QualityMeasure::MaxAngle, 150.0}};
    params.target.classes = {CellClass::Sliver};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, refine::refine(box(2, 0.0), params));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_boundary_policy("loose"));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_strategy("magic"));
  }
};

QTEST_APPLESS_MAIN(TestRefine)
#include "test_refine.moc"
