// Engines on requests that would run without end (issue 28): bounds past what TetGen's refinement
// ends on and Mesh_3 sizes far below the surface's get a time limit that says why, or are refused
// against the cell budget before any work; the facet check does not take a facet with a hole for
// a duplicated face.
#include <chrono>
#include <cmath>

#include "cli_support.h"
#include "core/engines/mesher.h"
#include "core/engines/self_intersections.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/plc.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::engines;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A request to mesh TetGen's example.poly (shared data).
MeshRequest example_request() {
  MeshRequest r;
  r.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
  return r;
}

}  // namespace

class TestEngineGuards : public QObject {
  Q_OBJECT
 private slots:
  // TetGen's example.poly: a dihedral bound of 20 ends at once, 20.5 and 30 spin without growing
  // (without the guard they ran past 60 s at 5 MB). The guard stops them and names the bound.
  void tetgen_bounds_that_need_not_end_are_stopped_with_the_reason() {
    AMESH_REQUIRE_SHARED_DATA();
    const auto tetgen = make_engine("tetgen");
    MeshRequest r = example_request();
    r.min_dihedral = 20.0;
    const MeshResult fine = tetgen->mesh(r);
    QVERIFY(fine.mesh.cell_count() > 1000);
    for (const auto& w : fine.report.warnings) QVERIFY2(!QString::fromStdString(w).contains("time limit"), w.c_str());
    r.min_dihedral = 30.0;
    r.guard_time_limit = 1.5;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      tetgen->mesh(r);
      QFAIL("TetGen ended on a dihedral bound of 30 degrees");
    } catch (const TimeLimitError& e) {
      const QString what = e.what();
      QVERIFY2(what.contains("did not end within 1.5 s") && what.contains("minimum dihedral angle above 20 degrees") &&
                   what.contains("asked: 30") && what.contains("refinement"),
               e.what());
      QVERIFY2(!what.contains("intersects itself") && !what.contains("duplicated"), e.what());
    }
    QVERIFY2(seconds_since(t0) < 4.0, "the guard did not stop TetGen");
    // A time limit of the caller's own replaces the guard; its end is a plain stop.
    r.time_limit = 1.0;
    QVERIFY_THROWS_EXCEPTION(TimeLimitError, tetgen->mesh(r));
    r.time_limit = std::nan("");
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, tetgen->mesh(r));
  }

  // The adversarial pass: Python took radius-edge 1e17, written "q1e+17", which TetGen reads as
  // -q1 -e (a bound that never ends); bounds are checked against the front ends' ranges in core,
  // and -q's numbers are written without an exponent.
  void bounds_out_of_range_are_refused_and_written_plainly() {
    AMESH_REQUIRE_SHARED_DATA();
    const auto tetgen = make_engine("tetgen");
    MeshRequest r = example_request();
    r.radius_edge = 1e17;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, check_options(*tetgen, r));
    r.radius_edge = 0;
    r.min_dihedral = 1e308;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, check_options(*tetgen, r));
    r.min_dihedral = 0;
    r.radius_edge = 1e9;
    const MeshResult m = tetgen->mesh(r);
    QVERIFY2(QString::fromStdString(m.report.options).contains("q1000000000\""), m.report.options.c_str());
  }

  // A facet with a hole (example.poly's facet 2 and the facet that fills its hole) is not a
  // duplicated face or an intersection; real duplicates still are.
  void facets_with_holes_are_not_reported_as_intersections() {
    AMESH_REQUIRE_SHARED_DATA();
    const Plc example = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    const FacetIntersections found = intersecting_facets(example);
    QVERIFY2(!found.any(), describe(found).c_str());
    Plc twice = example;
    twice.facets.push_back(twice.facets[0]);  // one quadrilateral twice: it overlaps itself
    QVERIFY(intersecting_facets(twice).duplicates > 0);
    // A concave polygon is left out rather than fanned over what it leaves out.
    Plc l;
    l.dimension = 3;
    l.points = {0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0, 1.2, 1.3, -1, 1.2, 1.3, 1, 1.3, 1.2, 0};
    PlcFacet floor;
    floor.polygons = {{1, 2, 3, 4, 5, 0}};  // an L: its fan from corner (2, 0) covers part of the notch
    PlcFacet post;
    post.polygons = {{6, 7, 8}};  // a triangle through the notch only
    l.facets = {floor, post};
    QVERIFY2(!intersecting_facets(l).any(), describe(intersecting_facets(l)).c_str());
  }

  // Mesh_3: a facet size far below the surface is refused against the cell budget at once; a
  // facet distance far below it runs under the guard.
  void cgal3d_sizes_far_below_the_surface_are_refused_or_guarded() {
    AMESH_REQUIRE_SHARED_DATA();
    const auto cgal3d = make_engine("cgal3d");
    MeshRequest cube;
    cube.input = plc_from_surface(io::read_mesh(test::shared_file("meshes/collision/cube.off")));
    cube.engine_options["facet_size"] = 1e-4;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      cgal3d->mesh(cube);
      QFAIL("a facet size far below the cube was meshed");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(QString(e.what()).contains("more than the cell budget of 50000000"), e.what());
      QCOMPARE(e.remedy(), Remedy::RaiseCellBudget);
    }
    QVERIFY(seconds_since(t0) < 1.0);
    // Lengths whose squares underflow (Mesh_3 compares squares; its assertion failed on them).
    for (const char* length : {"facet_size", "facet_distance"}) {
      MeshRequest tiny = cube;
      tiny.engine_options.clear();
      tiny.engine_options[length] = 1e-300;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, cgal3d->mesh(tiny));
    }
    MeshRequest elephant;
    elephant.input = plc_from_surface(io::read_mesh(test::shared_file("meshes/surface/elephant.off")));
    elephant.engine_options["facet_distance"] = 1e-100;
    elephant.guard_time_limit = 1.5;
    try {
      cgal3d->mesh(elephant);
      QFAIL("Mesh_3 ended with a facet distance of 1e-100");
    } catch (const TimeLimitError& e) {
      QVERIFY2(QString(e.what()).contains("facet distance below 1e-06 of the bounding box's diagonal"), e.what());
    }
  }

  // The CLI's --time-limit reaches the engine.
  void mesh_takes_a_time_limit() {
    AMESH_REQUIRE_SHARED_DATA();
    test::TempDir dir;
    const test::Run r = test::amesh_cli({"mesh", test::shared_file("meshes/tet/example.poly").c_str(), "-o",
                                         dir.file("x.vtu").c_str(), "--min-dihedral", "40", "--time-limit", "1"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("stopped at the time limit (1 s)"), qPrintable(r.err));
    QVERIFY(!std::filesystem::exists(dir.file("x.vtu")));
    QCOMPARE(test::amesh_cli({"mesh", test::shared_file("meshes/tet/example.poly").c_str(), "-o",
                              dir.file("x.vtu").c_str(), "--time-limit", "-1"})
                 .code,
             1);
  }
};

QTEST_APPLESS_MAIN(TestEngineGuards)
#include "test_engine_guards.moc"
