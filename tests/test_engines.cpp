// Mesher engines through the common interface: guarantees on shared PSLGs/PLCs, regions, holes,
// determinism, failures as typed errors, cancellation. (The worker process itself: test_worker.cpp.)

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <thread>

#include "core/engines/compare.h"
#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/engines/worker_process.h"
#include "core/engines/self_intersections.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/quality.h"
#include "core/sample_meshes.h"
#include "core/topology.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::engines;

namespace {

// The shared elephant surface and a request to mesh its inside.
const Mesh& elephant() {
  static const Mesh surface = io::read_mesh(test::shared_file("meshes/surface/elephant.off"));
  return surface;
}
MeshRequest elephant_request() {
  MeshRequest r;
  r.input = plc_from_surface(elephant());
  return r;
}

MeshResult run(const std::string& engine, const MeshRequest& r, const CancelFlag* cancel = nullptr) {
  return make_engine(engine)->mesh(r, cancel);
}

// Runs `engine` on `r`, sets the cancel flag after 300 ms and returns the seconds until the
// engine gave up; the engine must throw Cancelled.
double seconds_until_cancelled(const std::string& engine, const MeshRequest& r) {
  CancelFlag cancel{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  bool cancelled = false;
  try {
    run(engine, r, &cancel);
  } catch (const Cancelled&) {
    cancelled = true;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stopper.join();
  if (!cancelled) qWarning("%s finished instead of being cancelled", engine.c_str());
  return cancelled ? seconds : 1e9;
}

bool is_mesh_edge(const std::set<std::pair<Index, Index>>& edges, Index a, Index b) {
  return edges.count({std::min(a, b), std::max(a, b)}) > 0;
}

}  // namespace

class TestEngines : public QObject {
  Q_OBJECT
 private slots:
  // Issue 12: one point, two points, collinear points crashed cgal2d (SIGSEGV in the flood of
  // the faces, which do not exist below dimension 2); now an input error with the reason.
  // Issue 12.8: a hole seed outside the domain was accepted silently.
  void hole_seeds_outside_the_domain_are_reported() {
    MeshRequest r;
    r.input.dimension = 2;
    r.input.points = {0, 0, 1, 0, 1, 1, 0, 1};
    r.input.segments = {0, 1, 1, 2, 2, 3, 3, 0};
    r.input.holes = {5, 5};
    r.min_angle = 20;
    const MeshResult two = run("cgal2d", r);
    QVERIFY(two.mesh.cell_count() > 0);
    QCOMPARE(two.report.warnings.size(), std::size_t{1});
    QVERIFY2(two.report.warnings[0].find("hole 1 at (5, 5) lies outside the domain") != std::string::npos,
             two.report.warnings[0].c_str());
    MeshRequest t;
    t.input = plc_from_surface(hull(box_tetrahedra({})));
    t.input.holes = {7, 7, 7};
    const MeshResult three = run("tetgen", t);
    QVERIFY(three.mesh.cell_count() > 0);
    bool warned = false;
    for (const auto& w : three.report.warnings)
      warned |= w.find("hole 1 at (7.0") != std::string::npos && w.find("outside") != std::string::npos;
    QVERIFY(warned);
  }

  // Issue 12.4: a point 1e-300 from a segment made refinement run 30 s before failing; now it is
  // refused at once, naming the point and the segment.
  void cgal2d_refuses_tiny_features_before_refining() {
    MeshRequest r;
    r.input.dimension = 2;
    r.input.points = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 1e-300};
    r.input.segments = {0, 1, 1, 2, 2, 3, 3, 0};
    r.min_angle = 20;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      run("cgal2d", r);
      QFAIL("refined a PSLG with a point 1e-300 from a segment");
    } catch (const InvalidMeshError& e) {
      QVERIFY2(std::string(e.what()).find(
                   "point 5 (0.5, 1e-300) and the segment from point 1 (0, 0) to point 2 (1, 0)") != std::string::npos,
               e.what());
    }
    QVERIFY(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 2.0);
    // Two points 1e-14 apart.
    r.input.points = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5, 0.5, 0.5 + 1e-14};
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run("cgal2d", r));
    // Without refinement the triangulation is made.
    r.min_angle = 0;
    QVERIFY(run("cgal2d", r).mesh.cell_count() > 0);
  }

  void cgal2d_refuses_input_that_spans_no_area() {
    const std::vector<std::vector<double>> inputs = {
        {0, 0}, {0, 0, 1, 1}, {0, 0, 1, 1, 2, 2}, {0, 0, 1, 1, 2, 2, 1, 1}};
    for (const auto& points : inputs) {
      for (double min_angle : {0.0, 20.0}) {
        MeshRequest r;
        r.input.dimension = 2;
        r.input.points = points;
        if (points.size() >= 4) r.input.segments = {0, 1};
        r.min_angle = min_angle;
        try {
          run("cgal2d", r);
          QFAIL("cgal2d accepted input without area");
        } catch (const InvalidMeshError& e) {
          QVERIFY2(std::string(e.what()).find("spans no area") != std::string::npos, e.what());
        }
      }
    }
  }

  void registry_lists_engines() {
    QCOMPARE(engine_names(),
             (std::vector<std::string>{"cgal2d", "tetgen", "cgal3d", "netgen", "gmsh", "netgen2d", "gmsh2d"}));
    QCOMPARE(make_engine("cgal3d")->capabilities().dimension, 3);
    QCOMPARE(make_engine("cgal2d")->capabilities().dimension, 2);
    QCOMPARE(make_engine("tetgen")->capabilities().dimension, 3);
    QCOMPARE(make_engine("netgen")->capabilities().dimension, 3);
    QCOMPARE(make_engine("gmsh")->capabilities().dimension, 3);
    QCOMPARE(make_engine("netgen2d")->capabilities().dimension, 2);
    QCOMPARE(make_engine("gmsh2d")->capabilities().dimension, 2);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, make_engine("mmg"));
  }

  void cgal2d_meets_the_angle_bound_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("A.poly") << "meshes/pslg2d/A.poly";
    QTest::newRow("face.poly") << "meshes/pslg2d/face.poly";
    QTest::newRow("fish_cgal.poly") << "meshes/pslg2d/fish_cgal.poly";
  }
  void cgal2d_meets_the_angle_bound() {
    AMESH_REQUIRE_SHARED_DATA();
    QFETCH(QString, file);
    MeshRequest r;
    r.input = io::read_poly(test::shared_file(file.toStdString()));
    r.min_angle = 20.7;
    const MeshResult result = run("cgal2d", r);
    const Mesh& m = result.mesh;
    QVERIFY(m.cell_count() > 0);
    // Every angle at least the bound, every triangle positively oriented.
    for (double a : cell_quality(m, QualityMeasure::MinAngle))
      QVERIFY2(a >= 20.7 - 1e-9, qPrintable(QString::number(a)));
    for (std::size_t c = 0; c < m.cell_count(); ++c) QCOMPARE(cell_orientation(m, c), 1);
    // The area is the PSLG's: that of its constrained triangulation without refinement (the
    // domain the segments and hole seeds define), and every boundary edge of the refined mesh
    // lies on an input segment.
    MeshRequest plain = r;
    plain.min_angle = 0;
    const double area = total_measure(run("cgal2d", plain).mesh);
    QVERIFY2(std::abs(total_measure(m) - area) < 1e-9 * area,
             qPrintable(QString("%1 vs %2").arg(total_measure(m)).arg(area)));
    const Mesh boundary = hull(m, HullOptions{true, false, false});
    for (std::size_t b = 0; b < boundary.cell_count(); ++b) {
      bool on_segment = false;
      for (std::size_t s = 0; s + 1 < r.input.segments.size() && !on_segment; s += 2) {
        const double* pa = &r.input.points[2 * static_cast<std::size_t>(r.input.segments[s])];
        const double* pb = &r.input.points[2 * static_cast<std::size_t>(r.input.segments[s + 1])];
        bool both = true;
        for (int k = 0; k < 2; ++k) {
          const double* q =
              &m.points[2 * static_cast<std::size_t>(boundary.cells[2 * b + static_cast<std::size_t>(k)])];
          const double pts[6] = {pa[0], pa[1], pb[0], pb[1], q[0], q[1]};
          const bool inside_box = q[0] >= std::min(pa[0], pb[0]) - 1e-12 && q[0] <= std::max(pa[0], pb[0]) + 1e-12 &&
                                  q[1] >= std::min(pa[1], pb[1]) - 1e-12 && q[1] <= std::max(pa[1], pb[1]) + 1e-12;
          const double cross = (pb[0] - pa[0]) * (q[1] - pa[1]) - (pb[1] - pa[1]) * (q[0] - pa[0]);
          both = both && inside_box &&
                 (orientation(pts, 2) == 0 ||
                  std::abs(cross) < 1e-9 * (std::abs(pb[0] - pa[0]) + std::abs(pb[1] - pa[1])));
        }
        on_segment = both;
      }
      QVERIFY2(on_segment, qPrintable(QString("boundary edge %1 is on no input segment").arg(b)));
    }
    for (std::size_t h = 0; h + 1 < r.input.holes.size(); h += 2) {
      const double p[2] = {r.input.holes[h], r.input.holes[h + 1]};
      for (std::size_t c = 0; c < m.cell_count(); ++c) QVERIFY(point_in_cell(m, c, p) == Containment::Outside);
    }
    // Every input segment is covered by mesh edges: the mesh vertices on it, in order, are
    // joined by edges. Input point i is mesh vertex i here (input points come first).
    std::set<std::pair<Index, Index>> edges;
    const SubCells e = unique_sub_cells(m, 1);
    for (std::size_t i = 0; i < e.count(); ++i) edges.insert({e.vertices[2 * i], e.vertices[2 * i + 1]});
    for (std::size_t s = 0; s + 1 < r.input.segments.size(); s += 2) {
      const Index a = r.input.segments[s], b = r.input.segments[s + 1];
      const double* pa = &m.points[2 * static_cast<std::size_t>(a)];
      const double* pb = &m.points[2 * static_cast<std::size_t>(b)];
      QCOMPARE(pa[0], r.input.points[2 * static_cast<std::size_t>(a)]);
      std::vector<std::pair<double, Index>> on;
      for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        const double* q = &m.points[2 * v];
        const double pts[6] = {pa[0], pa[1], pb[0], pb[1], q[0], q[1]};
        const double t = ((q[0] - pa[0]) * (pb[0] - pa[0]) + (q[1] - pa[1]) * (pb[1] - pa[1])) /
                         ((pb[0] - pa[0]) * (pb[0] - pa[0]) + (pb[1] - pa[1]) * (pb[1] - pa[1]));
        const bool collinear = std::abs((pb[0] - pa[0]) * (q[1] - pa[1]) - (pb[1] - pa[1]) * (q[0] - pa[0])) <=
                               1e-12 * ((pb[0] - pa[0]) * (pb[0] - pa[0]) + (pb[1] - pa[1]) * (pb[1] - pa[1]));
        (void)pts;
        if (collinear && t >= -1e-12 && t <= 1 + 1e-12) on.push_back({t, static_cast<Index>(v)});
      }
      std::sort(on.begin(), on.end());
      for (std::size_t i = 0; i + 1 < on.size(); ++i) QVERIFY(is_mesh_edge(edges, on[i].second, on[i + 1].second));
    }
  }

  void cgal2d_lloyd_keeps_the_domain_and_evens_the_mesh() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r;
    r.input = io::read_poly(test::shared_file("meshes/pslg2d/face.poly"));
    r.min_angle = 20;
    const MeshResult refined = run("cgal2d", r);
    MeshRequest smooth = r;
    smooth.engine_options["lloyd"] = 20;
    const MeshResult lloyd = run("cgal2d", smooth);
    QVERIFY(lloyd.report.options.find("lloyd_optimize_mesh_2") != std::string::npos);
    const Mesh& m = lloyd.mesh;
    for (std::size_t c = 0; c < m.cell_count(); ++c) QCOMPARE(cell_orientation(m, c), 1);
    // Lloyd can undo the angle bound; the engine refines again afterwards, so it holds.
    for (double a : cell_quality(m, QualityMeasure::MinAngle))
      QVERIFY2(a >= 20.0 - 1e-9, qPrintable(QString::number(a)));
    // Vertices on the segments stay: the same domain, the same area, the holes still empty.
    const double area = total_measure(refined.mesh);
    QVERIFY(std::abs(total_measure(m) - area) < 1e-9 * area);
    for (std::size_t h = 0; h + 1 < r.input.holes.size(); h += 2) {
      const double p[2] = {r.input.holes[h], r.input.holes[h + 1]};
      for (std::size_t c = 0; c < m.cell_count(); ++c) QVERIFY(point_in_cell(m, c, p) == Containment::Outside);
    }
    // What Lloyd is for: more even triangles (a higher mean shape quality).
    const auto mean = [](const std::vector<double>& v) {
      return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    };
    const double before = mean(cell_quality(refined.mesh, QualityMeasure::Shape)),
                 after = mean(cell_quality(m, QualityMeasure::Shape));
    QVERIFY2(after > before, qPrintable(QString("mean shape %1 before, %2 after").arg(before).arg(after)));
    // Bad values are refused.
    smooth.engine_options["lloyd"] = 2.5;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, make_engine("cgal2d")->mesh(smooth));
  }

  void tetgen_keeps_regions_holes_and_bounds() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r;
    r.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    const MeshResult result = run("tetgen", r);
    const Mesh& m = result.mesh;
    std::map<Index, double> bound;
    for (const PlcRegion& region : r.input.regions) bound[static_cast<Index>(region.attribute)] = region.max_size;
    QCOMPARE(bound.size(), std::size_t{2});
    std::set<Index> seen(m.regions.begin(), m.regions.end());
    QCOMPARE(seen.size(), std::size_t{2});
    const std::vector<double> volumes = cell_measures(m);
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      QVERIFY(volumes[c] > 0);
      QVERIFY(bound.count(m.regions[c]));
      const double b = bound[m.regions[c]];
      QVERIFY2(
          !(b > 0) || volumes[c] <= b * (1 + 1e-9),
          qPrintable(
              QString("cell %1 of region %2: volume %3 above %4").arg(c).arg(m.regions[c]).arg(volumes[c]).arg(b)));
    }
    for (std::size_t h = 0; h + 2 < r.input.holes.size() + 2; h += 3) {
      const double* p = &r.input.holes[h];
      for (std::size_t c = 0; c < m.cell_count(); ++c) QVERIFY(point_in_cell(m, c, p) == Containment::Outside);
    }
    QVERIFY(result.report.warnings.empty());
    QVERIFY(result.report.options.find("pzQAa") != std::string::npos);
  }

  void tetgen_remesh_without_boundary_split_keeps_the_volume() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh& surface = elephant();
    MeshRequest r = elephant_request();
    r.split_boundary = false;
    const MeshResult result = run("tetgen", r);
    const double inside = enclosed_volume(surface);
    QVERIFY(std::abs(total_measure(result.mesh) - inside) < 1e-12 * inside);
    QVERIFY(std::abs(enclosed_volume(hull(result.mesh)) - inside) < 1e-12 * inside);
    QCOMPARE(hull(result.mesh).cell_count(), surface.cell_count());
  }

  void tetgen_meets_its_radius_edge_bound() {
    // Every tetrahedron within the bound, also next to the elephant's thin features where TetGen's
    // first run leaves 5 % above it (up to 4.3): the engine's refinement passes (-r) split them.
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh& surface = elephant();
    MeshRequest r = elephant_request();
    r.radius_edge = 2.0;
    const MeshResult result = run("tetgen", r);
    // The boundary is the surface's, split but not moved: the same enclosed volume up to where
    // TetGen puts its Steiner points on the facets (2e-8 relative after its first run, 7e-8 after
    // the refinement passes).
    const double inside = enclosed_volume(surface), enclosed = enclosed_volume(hull(result.mesh));
    QVERIFY2(std::abs(enclosed - inside) < 1e-7 * inside,
             qPrintable(QString("relative difference %1").arg((enclosed - inside) / inside)));
    const std::vector<double> ratio = cell_quality(result.mesh, QualityMeasure::RadiusEdgeRatio);
    for (std::size_t c = 0; c < ratio.size(); ++c)
      QVERIFY2(ratio[c] <= 2.0 * (1 + 1e-9), qPrintable(QString("cell %1: %2").arg(c).arg(ratio[c], 0, 'g', 17)));
    QVERIFY(result.report.warnings.empty());
    QVERIFY(result.report.options.find("refinement pass") != std::string::npos);
    // A tighter bound on example.poly keeps its regions and volume bounds as well.
    MeshRequest e;
    e.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    e.radius_edge = 1.2;
    const MeshResult tight = run("tetgen", e);
    const std::vector<double> tr = cell_quality(tight.mesh, QualityMeasure::RadiusEdgeRatio);
    QVERIFY(*std::max_element(tr.begin(), tr.end()) <= 1.2 * (1 + 1e-9));
    QCOMPARE(std::set<Index>(tight.mesh.regions.begin(), tight.mesh.regions.end()).size(), std::size_t{2});
  }

  void cgal3d_encloses_the_surface_volume() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh& surface = elephant();
    MeshRequest r = elephant_request();
    r.radius_edge = 2.5;
    r.engine_options["facet_distance"] = 0.002;
    const MeshResult result = run("cgal3d", r);
    const Mesh& m = result.mesh;
    for (double v : cell_measures(m)) QVERIFY(v > 0);
    // The resampled surface lies within facet_distance of the input (Mesh_3's criterion), so the
    // volumes differ by at most facet_distance times the surface area.
    double area = 0;
    for (std::size_t c = 0; c < surface.cell_count(); ++c) area += cell_measure(surface, c);
    const double inside = enclosed_volume(surface);
    QVERIFY2(std::abs(total_measure(m) - inside) <= 0.002 * area,
             qPrintable(QString("%1 vs %2").arg(total_measure(m)).arg(inside)));
    QCOMPARE(hull(hull(m)).cell_count(), std::size_t{0});
    QVERIFY(result.report.options.find("facet_distance = 0.002") != std::string::npos);
    // The same input twice gives the identical mesh: Lloyd and ODT are bounded by iteration counts,
    // perturb and exude run to the end without a time limit (perturb off keeps this quick; it
    // takes seconds on this surface).
    MeshRequest coarse;
    coarse.input = r.input;
    coarse.engine_options["facet_distance"] = 0.01;
    coarse.engine_options["time_limit"] = 0;
    coarse.engine_options["perturb"] = 0;
    coarse.engine_options["odt"] = 1;
    const MeshResult first = run("cgal3d", coarse), second = run("cgal3d", coarse);
    QCOMPARE(second.mesh.points, first.mesh.points);
    QCOMPARE(second.mesh.cells, first.mesh.cells);
    // With a time limit that stops an optimiser, the report says so (a second run may differ).
    coarse.engine_options["perturb"] = 1;
    coarse.engine_options["odt"] = 0;
    coarse.engine_options["time_limit"] = 0.001;
    const MeshResult limited = run("cgal3d", coarse);
    bool warned = false;
    for (const std::string& w : limited.report.warnings)
      warned = warned || (w.find("perturb_mesh_3") != std::string::npos && w.find("time limit") != std::string::npos);
    QVERIFY(warned);
    // Unknown options and unsupported requests are refused.
    r.engine_options["teapot"] = 1;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("cgal3d", r));
    r.engine_options.erase("teapot");
    r.split_boundary = false;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("cgal3d", r));
  }

  // Issue 31: netgen and gmsh fill a closed surface and keep its triangles as they are (the hull
  // of the result is the input surface: same count, every vertex an input point, the enclosed
  // volume); every cell positive; the options reach the library (a finer size gives more cells).
  void netgen_and_gmsh_keep_the_surface_data() {
    QTest::addColumn<QString>("engine");
    QTest::addColumn<QString>("file");
    for (const char* engine : {"netgen", "gmsh"})
      for (const char* file : {"meshes/surface/elephant.off", "meshes/surface/part1_netgen.stl"})
        QTest::newRow((std::string(engine) + " " + file).c_str()) << engine << file;
  }
  void netgen_and_gmsh_keep_the_surface() {
    AMESH_REQUIRE_SHARED_DATA();
    QFETCH(QString, engine);
    QFETCH(QString, file);
    const Mesh surface = io::read_mesh(test::shared_file(file.toStdString()));
    MeshRequest r;
    r.input = plc_from_surface(surface);
    const MeshResult result = run(engine.toStdString(), r);
    const Mesh& m = result.mesh;
    QCOMPARE(result.report.engine, engine.toStdString());
    QVERIFY(m.cell_count() > surface.cell_count() / 2);
    for (const double v : cell_measures(m)) QVERIFY(v > 0);
    const Mesh faces = hull(m);
    QCOMPARE(faces.cell_count(), surface.cell_count());
    std::set<std::array<double, 3>> input_points;
    for (std::size_t p = 0; p < surface.vertex_count(); ++p)
      input_points.insert({surface.points[3 * p], surface.points[3 * p + 1], surface.points[3 * p + 2]});
    for (std::size_t p = 0; p < faces.vertex_count(); ++p)
      QVERIFY(input_points.count({faces.points[3 * p], faces.points[3 * p + 1], faces.points[3 * p + 2]}));
    const double inside = enclosed_volume(surface);
    QVERIFY2(std::abs(total_measure(m) - inside) < 1e-9 * inside,
             qPrintable(QString("%1 vs %2").arg(total_measure(m)).arg(inside)));
    // A size bound: more cells, still the same boundary. (Only on the elephant: on the coarse
    // part1 surface neither refines its inside, Gmsh's 3D refinement ends with the points it has
    // and Netgen stops with "Illegal position in Geomsearch" for a maxh far below its triangles.)
    if (!file.contains("elephant")) return;
    MeshRequest fine = r;
    fine.max_size = inside / (4.0 * static_cast<double>(m.cell_count()));
    const MeshResult finer = run(engine.toStdString(), fine);
    QVERIFY2(finer.mesh.cell_count() > m.cell_count(),
             qPrintable(QString("%1 <= %2").arg(finer.mesh.cell_count()).arg(m.cell_count())));
    QCOMPARE(hull(finer.mesh).cell_count(), surface.cell_count());
  }

  // What netgen and gmsh refuse, each as its kind: open surfaces, inconsistent
  // orientation (input errors), unknown or out-of-range options, Gmsh's algorithms Debian lacks,
  // bounds the engines do not take (argument errors). A surface turned inside out is turned back;
  // polygon facets are taken.
  void netgen_and_gmsh_refuse_what_they_cannot_do() {
    const Mesh cube = hull(box_tetrahedra());  // a closed, outward triangle surface
    for (const std::string engine : {"netgen", "gmsh"}) {
      MeshRequest r;
      r.input = plc_from_surface(cube);
      MeshRequest open = r;
      open.input.facets.pop_back();
      QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run(engine, open));
      MeshRequest flipped_one = r;
      std::swap(flipped_one.input.facets[0].polygons[0][1], flipped_one.input.facets[0].polygons[0][2]);
      QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run(engine, flipped_one));
      MeshRequest inside_out = r;
      for (PlcFacet& f : inside_out.input.facets) std::swap(f.polygons[0][1], f.polygons[0][2]);
      QCOMPARE(total_measure(run(engine, inside_out).mesh), total_measure(run(engine, r).mesh));
      // Far from the origin, inside out: still turned back (the volume's sign is taken relative to
      // a point of the surface); a point no triangle uses does not become a vertex of no cell.
      MeshRequest far = inside_out;
      for (std::size_t k = 0; k < far.input.points.size(); ++k) far.input.points[k] += 1e6;
      far.input.points.insert(far.input.points.end(), {0, 0, 0});
      const Mesh moved = run(engine, far).mesh;
      QVERIFY2(std::abs(total_measure(moved) - total_measure(run(engine, r).mesh)) < 1e-5,
               qPrintable(QString::number(total_measure(moved))));
      std::vector<char> used(moved.vertex_count(), 0);
      for (const Index v : moved.cells) used[static_cast<std::size_t>(v)] = 1;
      QVERIFY(std::all_of(used.begin(), used.end(), [](char u) { return u != 0; }));
      // Polygon facets are triangulated as TetGen does (without points added on them).
      MeshRequest squares;
      squares.input.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
      for (const std::vector<Index>& q : std::vector<std::vector<Index>>{
               {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}) {
        PlcFacet f;
        f.polygons = {q};
        squares.input.facets.push_back(f);
      }
      const Mesh cube_mesh = run(engine, squares).mesh;
      QVERIFY(std::abs(total_measure(cube_mesh) - 1) < 1e-12);
      QCOMPARE(hull(cube_mesh).cell_count(), std::size_t{12});
      MeshRequest options = r;
      options.engine_options["teapot"] = 1;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run(engine, options));
      MeshRequest bound = r;
      bound.radius_edge = 2;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run(engine, bound));
    }
    MeshRequest r;
    r.input = plc_from_surface(cube);
    const MeshRequest inside = r;
    r.engine_options["fineness"] = 2;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("netgen", r));
    r.engine_options = {{"algorithm", 4}};
    try {
      run("gmsh", r);
      QFAIL("Gmsh's Frontal was accepted");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("not available") != std::string::npos, e.what());
    }
#if !defined(__SANITIZE_ADDRESS__)
    // HXT on both cores. Gmsh carries its own TetGen for HXT's boundary recovery; the worker's
    // TetGen 1.5 replaced it (a crash in tetgenmesh::makepoint2submap on this cube) until the
    // plugin was opened with its own symbols first, which AddressSanitizer does not allow.
    r.engine_options = {{"algorithm", 10}, {"threads", 2}};
    const MeshResult hxt = run("gmsh", r);
    QVERIFY(hxt.report.options.find("HXT") != std::string::npos);
    QCOMPARE(total_measure(hxt.mesh), total_measure(run("gmsh", inside).mesh));
#endif
  }

  // Issue 31: regions, holes, interfaces and polygon facets for netgen and gmsh. Each piece of
  // space the facets bound is filled on its own and the pieces are joined at their common
  // triangles: the same volume per region as the input's (the remeshed two-region box) or as
  // tetgen's (example.poly: polygon facets, two regions, a hole), a conforming mesh (its hull is
  // the input's, interfaces counted once), every cell positive; a cavity stays empty with a hole
  // seed and is a piece of its own without one; a triangle inside one piece is reported.
  static std::map<Index, double> region_volumes(const Mesh& m) { return region_areas(m); }
  static void same_volumes(const std::map<Index, double>& got, const std::map<Index, double>& want,
                           const std::string& what) {
    QVERIFY2(got.size() == want.size(), what.c_str());
    for (const auto& [region, volume] : want)
      QVERIFY2(got.count(region) && std::abs(got.at(region) - volume) < 1e-9 * volume,
               qPrintable(QString("%1: region %2: %3 against %4")
                              .arg(what.c_str())
                              .arg(region)
                              .arg(got.count(region) ? got.at(region) : 0.0)
                              .arg(volume)));
  }
  void netgen_and_gmsh_fill_regions_and_holes() {
    BoxSampleParams bp;
    bp.nx = bp.ny = bp.nz = 4;
    const Mesh box = box_tetrahedra(bp);
    HullOptions both;
    both.interfaces = true;
    // A cube inside a cube: the outer cube's faces and the inner's (scaled about the centre).
    bp.two_regions = false;
    bp.nx = bp.ny = bp.nz = 2;
    const Mesh cube = hull(box_tetrahedra(bp));
    Plc nested = plc_from_surface(cube);
    const auto outer_points = static_cast<Index>(nested.point_count());
    for (std::size_t k = 0; k < cube.points.size(); ++k) nested.points.push_back(0.5 + 0.4 * (cube.points[k] - 0.5));
    for (std::size_t f = 0, n = nested.facets.size(); f < n; ++f) {
      PlcFacet inner = nested.facets[f];
      for (Index& v : inner.polygons[0]) v += outer_points;
      nested.facets.push_back(inner);
    }
    const double inner_volume = 0.4 * 0.4 * 0.4;
    for (const std::string engine : {"netgen", "gmsh"}) {
      const MeshResult remeshed = remesh(box, {}, engine, "box.vtu");
      const Mesh& m = remeshed.mesh;
      QVERIFY(remeshed.report.options.find("2 pieces") != std::string::npos);
      for (const double v : cell_measures(m)) QVERIFY(v > 0);
      same_volumes(region_volumes(m), region_volumes(box), engine + " box");
      QCOMPARE(hull(m).cell_count(), hull(box).cell_count());
      QCOMPARE(hull(m, both).cell_count(), hull(box, both).cell_count());  // the interface as it was
      MeshRequest r;
      r.input = nested;
      const Mesh filled = run(engine, r).mesh;  // both pieces, no regions
      QVERIFY(!filled.has_regions());
      QVERIFY(std::abs(total_measure(filled) - 1) < 1e-12);
      QCOMPARE(hull(filled).cell_count(), cube.cell_count());
      r.input.holes = {0.5, 0.5, 0.5};
      const Mesh hollow = run(engine, r).mesh;
      QVERIFY2(std::abs(total_measure(hollow) - (1 - inner_volume)) < 1e-12,
               qPrintable(QString("%1: %2").arg(engine.c_str()).arg(total_measure(hollow))));
      QCOMPARE(hull(hollow).cell_count(), 2 * cube.cell_count());
      // A triangle inside the shell's region: not a face of the mesh, and said so.
      r.input.points.insert(r.input.points.end(), {0.05, 0.05, 0.5, 0.2, 0.05, 0.5, 0.05, 0.2, 0.5});
      PlcFacet loose;
      loose.polygons = {{outer_points * 2, outer_points * 2 + 1, outer_points * 2 + 2}};
      r.input.facets.push_back(loose);
      PlcRegion shell;
      shell.point = {0.9, 0.9, 0.9};
      shell.attribute = 7;
      r.input.regions = {shell};
      const MeshResult seeded = run(engine, r);
      same_volumes(region_volumes(seeded.mesh), {{7, 1 - inner_volume}}, engine + " seeded");
      bool told = false;
      for (const std::string& w : seeded.report.warnings)
        told = told || w.find("same piece of space") != std::string::npos;
      QVERIFY(told);
      // An open surface with a seed encloses nothing.
      MeshRequest open;
      open.input = plc_from_surface(cube);
      open.input.facets.pop_back();
      open.input.regions = {shell};
      QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run(engine, open));
    }
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest e;
    e.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    const std::map<Index, double> expected = region_volumes(run("tetgen", e).mesh);
    for (const std::string engine : {"netgen", "gmsh"}) {
      const Mesh m = run(engine, e).mesh;
      for (const double v : cell_measures(m)) QVERIFY(v > 0);
      same_volumes(region_volumes(m), expected, engine + " example.poly");
      for (std::size_t h = 0; h + 2 < e.input.holes.size(); h += 3)
        for (std::size_t c = 0; c < m.cell_count(); ++c)
          QVERIFY(point_in_cell(m, c, &e.input.holes[h]) == Containment::Outside);
    }
#if !defined(__SANITIZE_ADDRESS__)  // (HXT: see netgen_and_gmsh_refuse_what_they_cannot_do)
    e.engine_options = {{"algorithm", 10}, {"threads", 2}};
    same_volumes(region_volumes(run("gmsh", e).mesh), expected, "HXT example.poly");
#endif
  }

  // Issue 31: Netgen's STL surface remeshing (remesh_surface=1): a new surface of better
  // triangles (the CAD part's smallest dihedral angle from under 1 degree to over 10), the
  // enclosed volume within 1 %, every cell positive; refused with the boundary kept and with region
  // seeds; the worker is not kept after it (nglib cannot free an STL geometry).
  void netgen_remeshes_an_stl_surface() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh part = io::read_mesh(test::shared_file("meshes/surface/part1_netgen.stl"));
    MeshRequest r;
    r.input = plc_from_surface(part);
    const MeshResult kept = run("netgen", r);  // (a kept worker for the next job)
    QCOMPARE(kept_workers("netgen").size(), std::size_t{1});
    r.engine_options["remesh_surface"] = 1;
    const MeshResult anew = run("netgen", r);
    QVERIFY(kept_workers("netgen").empty());
    QVERIFY(anew.report.options.find("Ng_STL_GenerateSurfaceMesh") != std::string::npos);
    for (const double v : cell_measures(anew.mesh)) QVERIFY(v > 0);
    const double inside = enclosed_volume(part);
    QVERIFY2(std::abs(total_measure(anew.mesh) - inside) < 0.01 * inside,
             qPrintable(QString("%1 vs %2").arg(total_measure(anew.mesh)).arg(inside)));
    QVERIFY(hull(anew.mesh).cell_count() != part.cell_count());
    QVERIFY(anew.report.steiner_points > 0);
    auto smallest_dihedral = [](const Mesh& m) {
      const std::vector<double> d = cell_quality(m, QualityMeasure::MinAngle);
      return *std::min_element(d.begin(), d.end());
    };
    QVERIFY2(smallest_dihedral(kept.mesh) < 1 && smallest_dihedral(anew.mesh) > 10,
             qPrintable(QString("%1, %2").arg(smallest_dihedral(kept.mesh)).arg(smallest_dihedral(anew.mesh))));
    MeshRequest whole = r;
    whole.split_boundary = false;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, check_request(*make_engine("netgen"), whole));
    MeshRequest seeded = r;
    PlcRegion inside_seed;
    inside_seed.point = {part.points[0], part.points[1], part.points[2]};
    seeded.input.regions = {inside_seed};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("netgen", seeded));
  }

  void netgen_and_gmsh_are_cancelled_within_a_second() {
    AMESH_REQUIRE_SHARED_DATA();
    for (const char* engine : {"netgen", "gmsh"}) {
      MeshRequest r = elephant_request();
      r.max_size = 1e-10;  // tens of millions of cells
      r.max_cells = 0;
      const double seconds = seconds_until_cancelled(engine, r);
      QVERIFY2(seconds < 1.3, qPrintable(QString("%1 took %2 s").arg(engine).arg(seconds)));
    }
  }

  // Issue 31, 2D: netgen2d and gmsh2d mesh the domain cgal2d meshes. A square with a square hole,
  // split by a segment into two regions, with a crack (a segment inside region 20 ending in it)
  // and a free point: the same area per region as cgal2d's, every cell positive, every input point
  // on a segment a vertex, the crack's and the split's midpoints on mesh edges; gmsh2d keeps the
  // free point and, asked to, the segments whole; a size bound gives more cells.
  static Plc two_regions_with_a_hole() {
    Plc plc;
    plc.dimension = 2;
    plc.points = {0,   0,  4,   0, 4,   4,   0, 4,    // outer square 0..3
                  1,   1,  1.6, 1, 1.6, 1.6, 1, 1.6,  // hole 4..7
                  2.5, 0,  2.5, 4,                    // the split 8, 9
                  3,   1,  3.5, 2,                    // the crack 10, 11 (inside region 20)
                  0.5, 3.2};                          // a free point 12
    plc.segments = {0, 8, 8, 1, 1, 2, 2, 9, 9, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4, 8, 9, 10, 11};
    plc.holes = {1.3, 1.3};
    PlcRegion left, right;
    left.point = {0.5, 0.5, 0};
    left.attribute = 10;
    right.point = {3.8, 3.8, 0};
    right.attribute = 20;
    plc.regions = {left, right};
    return plc;
  }

  static std::map<Index, double> region_areas(const Mesh& m) {
    std::map<Index, double> out;
    for (std::size_t c = 0; c < m.cell_count(); ++c) out[m.has_regions() ? m.regions[c] : 0] += cell_measure(m, c);
    return out;
  }

  // Whether the point (x, y) lies on an edge of the mesh (within 1e-9).
  static bool on_an_edge(const Mesh& m, double x, double y) {
    for (std::size_t c = 0; c < m.cell_count(); ++c)
      for (std::size_t k = 0; k < 3; ++k) {
        const double* a = &m.points[2 * static_cast<std::size_t>(m.cells[3 * c + k])];
        const double* b = &m.points[2 * static_cast<std::size_t>(m.cells[3 * c + (k + 1) % 3])];
        const double cross = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
        const double t = ((x - a[0]) * (b[0] - a[0]) + (y - a[1]) * (b[1] - a[1])) /
                         ((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]));
        if (std::abs(cross) < 1e-9 && t >= -1e-12 && t <= 1 + 1e-12) return true;
      }
    return false;
  }

  static bool has_vertex(const Mesh& m, double x, double y) {
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      if (std::abs(m.points[2 * v] - x) < 1e-12 && std::abs(m.points[2 * v + 1] - y) < 1e-12) return true;
    return false;
  }

  void netgen2d_and_gmsh2d_mesh_the_domain() {
    MeshRequest r;
    r.input = two_regions_with_a_hole();
    const std::map<Index, double> expected = region_areas(run("cgal2d", r).mesh);
    QCOMPARE(expected.size(), std::size_t{2});
    for (const std::string engine : {"netgen2d", "gmsh2d"}) {
      const MeshResult result = run(engine, r);
      const Mesh& m = result.mesh;
      QCOMPARE(m.dimension, 2);
      QCOMPARE(m.cell_dimension, 2);
      QCOMPARE(result.report.engine, engine);
      for (const double a : cell_measures(m)) QVERIFY2(a > 0, engine.c_str());
      const std::map<Index, double> areas = region_areas(m);
      QCOMPARE(areas.size(), expected.size());
      for (const auto& [region, area] : expected)
        QVERIFY2(areas.count(region) && std::abs(areas.at(region) - area) < 1e-9 * area,
                 qPrintable(QString("%1: region %2").arg(engine.c_str()).arg(region)));
      for (std::size_t p = 0; p < 12; ++p)
        QVERIFY2(has_vertex(m, r.input.points[2 * p], r.input.points[2 * p + 1]),
                 qPrintable(QString("%1: point %2").arg(engine.c_str()).arg(p)));
      QVERIFY2(on_an_edge(m, 2.5, 2.0) && on_an_edge(m, 3.25, 1.5) && on_an_edge(m, 1.3, 1.0), engine.c_str());
      bool free_point_warned = false;
      for (const std::string& w : result.report.warnings)
        free_point_warned |= w.find("no segment") != std::string::npos;
      QCOMPARE(has_vertex(m, 0.5, 3.2), engine == "gmsh2d");
      QCOMPARE(free_point_warned, engine == "netgen2d");
      // The Steiner points are the vertices at no input point (netgen2d left one out: the count of
      // vertices beyond the input's was one short).
      std::size_t at_input = 0;
      for (std::size_t p = 0; p < r.input.point_count(); ++p)
        at_input += has_vertex(m, r.input.points[2 * p], r.input.points[2 * p + 1]);
      QCOMPARE(result.report.steiner_points, m.vertex_count() - at_input);
      MeshRequest fine = r;
      fine.max_size = 0.01;
      const MeshResult finer = run(engine, fine);
      QVERIFY2(
          finer.mesh.cell_count() > 2 * m.cell_count(),
          qPrintable(
              QString("%1: %2 cells, %3 before").arg(engine.c_str()).arg(finer.mesh.cell_count()).arg(m.cell_count())));
      double largest = 0;
      for (const double a : cell_measures(finer.mesh)) largest = std::max(largest, a);
      QVERIFY2(largest < 0.02, qPrintable(QString("%1: %2").arg(engine.c_str()).arg(largest)));
    }
    // gmsh2d with the segments kept whole: the boundary and the interface are the input's 11
    // segments there, no point added on them (the crack, inside one region, is not a hull edge).
    MeshRequest keep = r;
    keep.split_boundary = false;
    keep.max_size = 0.01;
    const Mesh kept = run("gmsh2d", keep).mesh;
    HullOptions h;
    h.interfaces = true;
    QCOMPARE(hull(kept, h).cell_count(), std::size_t{11});  // 12 segments, the crack inside one region
    // The crack whole too: one mesh edge from (3, 1) to (3.5, 2).
    bool crack_edge = false;
    for (std::size_t c = 0; c < kept.cell_count(); ++c)
      for (std::size_t k = 0; k < 3; ++k) {
        const double* a = &kept.points[2 * static_cast<std::size_t>(kept.cells[3 * c + k])];
        const double* b = &kept.points[2 * static_cast<std::size_t>(kept.cells[3 * c + (k + 1) % 3])];
        crack_edge |= a[0] == 3 && a[1] == 1 && b[0] == 3.5 && b[1] == 2;
      }
    QVERIFY(crack_edge);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("netgen2d", keep));
    // The shared A: the same area as cgal2d's.
    if (test::have_shared_data()) {
      MeshRequest a;
      a.input = io::read_poly(test::shared_file("meshes/pslg2d/A.poly"));
      const double area = total_measure(run("cgal2d", a).mesh);
      for (const std::string engine : {"netgen2d", "gmsh2d"})
        QVERIFY2(std::abs(total_measure(run(engine, a).mesh) - area) < 1e-9 * area, engine.c_str());
    }
  }

  // A triangle mesh in the plane remeshed by each 2D engine (amesh remesh, the studio's Remesh,
  // compare-engines on a mesh): its domain with the hole and both regions' ids and areas; the
  // inner vertices are not kept as points (remeshing is not refinement).
  void plane_meshes_are_remeshed_by_every_2d_engine() {
    MeshRequest r;
    r.input = two_regions_with_a_hole();
    const Mesh input = run("cgal2d", r).mesh;
    const std::map<Index, double> expected = region_areas(input);
    MeshRequest bounds;
    bounds.max_size = 0.05;
    for (const std::string engine : {"cgal2d", "netgen2d", "gmsh2d"}) {
      const MeshResult result = remesh(input, bounds, engine, "two.vtu");
      const std::map<Index, double> areas = region_areas(result.mesh);
      QCOMPARE(areas.size(), expected.size());
      for (const auto& [region, area] : expected)
        QVERIFY2(areas.count(region) && std::abs(areas.at(region) - area) < 1e-9 * area,
                 qPrintable(QString("%1: region %2").arg(engine.c_str()).arg(region)));
      QVERIFY2(result.mesh.cell_count() > 2 * input.cell_count(), engine.c_str());
      for (const std::string& w : result.report.warnings)
        QVERIFY2(w.find("no segment") == std::string::npos, w.c_str());
    }
    // Without regions, none come back; the same rows from compare_engines.
    Mesh plain = input;
    plain.regions.clear();
    QVERIFY(!remesh(plain, bounds, "gmsh2d", "plain.vtu").mesh.has_regions());
    CompareRequest request;
    request.bounds = bounds;
    const std::vector<EngineRow> rows = compare_engines(&input, nullptr, request, "two.vtu");
    QCOMPARE(rows.size(), std::size_t{3});
    for (const EngineRow& row : rows) {
      QVERIFY2(row.outcome == EngineRow::Outcome::Meshed, row.why.c_str());
      QCOMPARE(region_areas(*row.mesh).size(), expected.size());
      QVERIFY(region_areas(*row.mesh).count(20));
    }
    // A 3D engine on a plane mesh: refused with the 2D engines named.
    try {
      (void)remesh(input, {}, "tetgen", "two.vtu");
      QFAIL("tetgen took a plane mesh");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("2D engines: cgal2d, netgen2d, gmsh2d") != std::string::npos, e.what());
    }
  }

  // Domains that are harder to walk: a hole touching the outer boundary at a vertex (the piece's
  // walk passes it twice), crossing segments (CGAL adds their crossing), an island region inside
  // another region's hole. Every engine gives the exact areas per region.
  void planar_domains_that_touch_cross_and_nest() {
    struct Case {
      const char* name;
      Plc plc;
      std::map<Index, double> areas;
    };
    std::vector<Case> cases;
    {
      Plc p;
      p.dimension = 2;
      p.points = {0, 0, 2, 0, 2, 2, 0, 2, 1, 0.5, 0.5, 1};
      p.segments = {0, 1, 1, 2, 2, 3, 3, 0, 0, 4, 4, 5, 5, 0};
      p.holes = {0.5, 0.5};
      cases.push_back({"touching hole", p, {{0, 4.0 - 0.375}}});
    }
    {
      Plc p;
      p.dimension = 2;
      p.points = {0, 0, 2, 0, 2, 2, 0, 2};
      p.segments = {0, 1, 1, 2, 2, 3, 3, 0, 0, 2, 1, 3};
      cases.push_back({"crossing diagonals", p, {{0, 4.0}}});
    }
    {
      Plc p;
      p.dimension = 2;
      p.points = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3, 1.5, 1.5, 2.5, 1.5, 2.5, 2.5, 1.5, 2.5};
      p.segments = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4, 8, 9, 9, 10, 10, 11, 11, 8};
      p.holes = {1.2, 1.2};
      PlcRegion ring, island;
      ring.point = {0.5, 0.5, 0};
      ring.attribute = 5;
      island.point = {2, 2, 0};
      island.attribute = 7;
      p.regions = {ring, island};
      cases.push_back({"island in a hole", p, {{5, 12.0}, {7, 1.0}}});
    }
    for (const Case& c : cases)
      for (const std::string engine : {"cgal2d", "netgen2d", "gmsh2d"}) {
        MeshRequest r;
        r.input = c.plc;
        r.max_size = 0.05;
        const MeshResult result = run(engine, r);
        const std::map<Index, double> areas = region_areas(result.mesh);
        QVERIFY2(areas.size() == c.areas.size(), qPrintable(QString("%1, %2").arg(c.name, engine.c_str())));
        for (const auto& [region, area] : c.areas)
          QVERIFY2(areas.count(region) && std::abs(areas.at(region) - area) < 1e-9 * area,
                   qPrintable(QString("%1, %2: region %3: %4")
                                  .arg(c.name, engine.c_str())
                                  .arg(region)
                                  .arg(areas.count(region) ? areas.at(region) : -1.0)));
        for (const double a : cell_measures(result.mesh)) QVERIFY2(a > 0, qPrintable(QString(c.name) + engine.c_str()));
        if (std::string(c.name) == "crossing diagonals") QVERIFY(has_vertex(result.mesh, 1, 1));
      }
    // Points far closer than the input's size: refused as input, naming them.
    MeshRequest tiny;
    tiny.input = cases[0].plc;
    tiny.input.points[8] = 1e-14;  // the hole's second corner 1e-14 from its first, (0, 0)
    tiny.input.points[9] = 0;
    for (const std::string engine : {"netgen2d", "gmsh2d"}) {
      try {
        run(engine, tiny);
        QFAIL("a tiny feature was accepted");
      } catch (const InvalidMeshError& e) {
        QVERIFY2(std::string(e.what()).find("apart") != std::string::npos, e.what());
      }
    }
  }

  // What they refuse, each as its kind.
  void netgen2d_and_gmsh2d_refuse_what_they_cannot_do() {
    for (const std::string engine : {"netgen2d", "gmsh2d"}) {
      MeshRequest line;
      line.input.dimension = 2;
      line.input.points = {0, 0, 1, 1, 2, 2};
      QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run(engine, line));
      MeshRequest r;
      r.input = two_regions_with_a_hole();
      MeshRequest angle = r;
      angle.min_angle = 20;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run(engine, angle));
      MeshRequest conforming = r;
      conforming.triangulation = Triangulation::Conforming;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run(engine, conforming));
      MeshRequest options = r;
      options.engine_options["teapot"] = 1;
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run(engine, options));
      // Everything a hole: no domain.
      MeshRequest empty = r;
      empty.input.holes = {0.5, 0.5, 3.8, 3.8, 1.3, 1.3};
      empty.input.regions.clear();
      QVERIFY_THROWS_EXCEPTION(InvalidMeshError, run(engine, empty));
    }
    MeshRequest r;
    r.input = two_regions_with_a_hole();
    for (const double quadrangles : {8.0, 9.0, 11.0}) {
      r.engine_options["algorithm"] = quadrangles;
      try {
        run("gmsh2d", r);
        QFAIL("a quadrangle algorithm was accepted");
      } catch (const InvalidArgumentError& e) {
        QVERIFY2(std::string(e.what()).find("not available") != std::string::npos, e.what());
      }
    }
  }

  // Issue 31's comparison: every 3D engine on one surface, one row each with its measures; a bound
  // an engine does not take refuses that engine only (its row says why); the CLI prints the same.
  void compare_engines_rows() {
    AMESH_REQUIRE_SHARED_DATA();
    const Mesh& surface = elephant();
    CompareRequest request;
    request.engines = {"tetgen", "netgen", "gmsh"};
    std::vector<EngineRow> rows = compare_engines(&surface, nullptr, request, "elephant.off");
    QCOMPARE(rows.size(), std::size_t{3});
    for (const EngineRow& row : rows) {
      QVERIFY2(row.outcome == EngineRow::Outcome::Meshed, row.why.c_str());
      QVERIFY(row.mesh && row.cells == row.mesh->cell_count() && row.cells > 0);
      QVERIFY(row.min_angle > 0 && row.min_angle < row.max_angle && row.max_angle < 180);
      QVERIFY(row.min_shape > 0 && row.min_shape <= 1);
      QVERIFY(row.seconds > 0);
      QVERIFY2(row.peak_bytes > 1'000'000, qPrintable(QString::number(row.peak_bytes)));  // the worker's
      QVERIFY(std::abs(total_measure(*row.mesh) - enclosed_volume(surface)) < 1e-9);
    }
    request.bounds.radius_edge = 2;
    request.engine_options["gmsh"]["algorithm"] = 10;
    rows = compare_engines(&surface, nullptr, request, "elephant.off");
    QVERIFY(rows[0].outcome == EngineRow::Outcome::Meshed);
    for (std::size_t k : {1, 2}) {
      QVERIFY(rows[k].outcome == EngineRow::Outcome::Refused);
      QVERIFY2(rows[k].why.find("radius-edge") != std::string::npos, rows[k].why.c_str());
    }
    // All engines of the dimension by default: the 2D face gets the three 2D engines, each with
    // the same area; netgen2d says that it drops the face's two free points.
    const Plc face = io::read_poly(test::shared_file("meshes/pslg2d/face.poly"));
    rows = compare_engines(nullptr, &face, {}, "face.poly");
    QCOMPARE(rows.size(), std::size_t{3});
    QCOMPARE(rows[0].engine, std::string("cgal2d"));
    QCOMPARE(rows[0].peak_bytes, std::size_t{0});  // in process
    QCOMPARE(rows[1].engine, std::string("netgen2d"));
    QCOMPARE(rows[2].engine, std::string("gmsh2d"));
    for (const EngineRow& row : rows) {
      QVERIFY2(row.outcome == EngineRow::Outcome::Meshed, row.engine.c_str());
      QVERIFY2(std::abs(total_measure(*row.mesh) - total_measure(*rows[0].mesh)) < 1e-9 * total_measure(*rows[0].mesh),
               row.engine.c_str());
    }
    QVERIFY(rows[1].peak_bytes > 0);  // in the worker
    bool dropped = false;
    for (const std::string& w : rows[1].report.warnings)
      dropped |= w.find("2 input points on no segment") != std::string::npos;
    QVERIFY(dropped);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, compare_engines(&surface, nullptr, {{}, {}, {"mmg"}}, "x"));
  }

  void cgal2d_is_cancelled_within_a_second() {
    // Refinement polls the flag; with Lloyd (whose iterations cannot be interrupted) the engine
    // runs in a child process that Cancel kills.
    MeshRequest r;
    r.input.dimension = 2;
    r.input.points = {0, 0, 1, 0, 1, 1, 0, 1};
    r.input.segments = {0, 1, 1, 2, 2, 3, 3, 0};
    r.min_angle = 20;
    r.max_size = 1e-8;  // tens of millions of triangles: far more than 300 ms of work
    r.max_cells = 0;    // beyond the default cell budget, which would refuse it at once
    const double refining = seconds_until_cancelled("cgal2d", r);
    QVERIFY2(refining < 1.3, qPrintable(QString("refinement cancelled after %1 s").arg(refining)));
    r.max_size = 2e-5;  // about 100,000 triangles, then many Lloyd iterations
    r.engine_options["lloyd"] = 1000;
    const double smoothing = seconds_until_cancelled("cgal2d", r);
    QVERIFY2(smoothing < 1.3, qPrintable(QString("Lloyd cancelled after %1 s").arg(smoothing)));
  }

  void cgal3d_is_cancelled_within_a_second() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r = elephant_request();
    r.max_size = 1e-8;  // millions of cells
    const double seconds = seconds_until_cancelled("cgal3d", r);
    QVERIFY2(seconds < 1.3, qPrintable(QString("took %1 s").arg(seconds)));
  }

  void same_input_gives_the_same_mesh() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest a;
    a.input = io::read_poly(test::shared_file("meshes/pslg2d/face.poly"));
    a.min_angle = 20;
    a.max_size = 50;
    const Mesh m1 = run("cgal2d", a).mesh, m2 = run("cgal2d", a).mesh;
    QCOMPARE(m1.points, m2.points);
    QCOMPARE(m1.cells, m2.cells);
    MeshRequest b;
    b.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    b.radius_edge = 1.5;
    const Mesh t1 = run("tetgen", b).mesh, t2 = run("tetgen", b).mesh;
    QCOMPARE(t1.points, t2.points);
    QCOMPARE(t1.cells, t2.cells);
    QCOMPARE(t1.regions, t2.regions);
  }

  void failures_are_typed_errors() {
    MeshRequest empty;
    empty.input.dimension = 3;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("tetgen", empty));
    MeshRequest square;
    square.input.dimension = 2;
    square.input.points = {0, 0, 1, 0, 1, 1, 0, 1};
    square.input.segments = {0, 1, 1, 2, 2, 3, 3, 0};
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("tetgen", square));  // 2D input to a 3D engine
    square.split_boundary = false;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("cgal2d", square));  // cgal2d cannot keep segments whole
    square.split_boundary = true;
    square.triangulation = Triangulation::Delaunay;
    square.min_angle = 20;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("cgal2d", square));  // contradictory options
    square.triangulation = Triangulation::Constrained;
    square.min_angle = 45;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("cgal2d", square));  // beyond reach
    square.min_angle = 20;
    QCOMPARE(total_measure(run("cgal2d", square).mesh), 1.0);  // and the process goes on
  }

  void self_intersecting_surface_is_an_engine_error() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r;
    r.input = plc_from_surface(io::read_mesh(test::shared_file("meshes/surface/cow.off")));
    try {
      run("tetgen", r);
      QFAIL("cow.off (205 intersecting face pairs) was meshed");
    } catch (const EngineError& e) {
      QVERIFY2(QString(e.what()).contains("tetgen"), e.what());
      // The message names the intersecting facets. The shared data's manifest says 205 pairs;
      // CGAL 5.5's Polygon_mesh_processing::self_intersections finds 101 on this file (95 disjoint
      // pairs, 6 sharing a vertex), and so do we.
      QVERIFY2(QString(e.what()).contains("101 pairs of facets intersect"), e.what());
    }
    try {
      run("cgal3d", r);
      QFAIL("cgal3d meshed cow.off");
    } catch (const EngineError& e) {
      QVERIFY2(QString(e.what()).contains("101 pairs of facets intersect"), e.what());
    }
    QCOMPARE(intersecting_facets(elephant_request().input).pairs, std::size_t{0});
    QVERIFY(intersecting_facets(plc_from_surface(io::read_mesh(
                                    test::shared_file("meshes/collision/tetra_intersected_by_triangle.off"))))
                .pairs > 0);
    MeshRequest cube;
    cube.input = plc_from_surface(io::read_mesh(test::shared_file("meshes/collision/cube.off")));
    QCOMPARE(total_measure(run("tetgen", cube).mesh), 8.0);  // still running
    // Issue 28.14: a duplicated face (TetGen crashes on it) is named as such, not as a crash on
    // self-intersection.
    MeshRequest twice = cube;
    twice.input.facets.push_back(twice.input.facets[0]);
    try {
      run("tetgen", twice);
      QFAIL("a surface with a duplicated face was meshed");
    } catch (const EngineError& e) {
      QVERIFY2(QString(e.what()).contains("facets 0 and 12 are the same triangle (a duplicated face"), e.what());
    }
  }

  void tetgen_is_cancelled_within_a_second() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r;
    r.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    r.max_size = 1e-5;  // millions of tetrahedra: many seconds of work
    const double seconds = seconds_until_cancelled("tetgen", r);
    QVERIFY2(seconds < 1.3, qPrintable(QString("took %1 s").arg(seconds)));
  }
};

QTEST_APPLESS_MAIN(TestEngines)
#include "test_engines.moc"
