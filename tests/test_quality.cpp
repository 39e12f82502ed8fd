// Quality measures: invariants, summaries and agreement with VTK's Verdict "shape".
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkMeshQuality.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <numeric>

#include "core/classify.h"
#include "core/evaluation.h"
#include "core/io/mesh_io.h"
#include "core/io/vtk_grid.h"
#include "core/quality.h"
#include "core/sample_meshes.h"
#include "core/errors.h"
#include "test_support.h"

using namespace amesh;

namespace {

double only(const Mesh& m, QualityMeasure q) { return cell_quality(m, q).at(0); }

// Verdict's values of one measure (vtkMeshQuality's measure ids) for every cell.
std::vector<double> verdict_values(const Mesh& m, int triangle_measure, int tet_measure) {
  auto grid = io::mesh_to_grid(m);
  auto quality = vtkSmartPointer<vtkMeshQuality>::New();
  quality->SetInputData(grid);
  quality->SetTriangleQualityMeasure(triangle_measure);
  quality->SetTetQualityMeasure(tet_measure);
  quality->Update();
  vtkDataArray* q = vtkDataSet::SafeDownCast(quality->GetOutput())->GetCellData()->GetArray("Quality");
  std::vector<double> out(static_cast<std::size_t>(q->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < q->GetNumberOfTuples(); ++i) out[static_cast<std::size_t>(i)] = q->GetComponent(i, 0);
  return out;
}

std::vector<double> verdict_shape(const Mesh& m) { return verdict_values(m, VTK_QUALITY_SHAPE, VTK_QUALITY_SHAPE); }

}  // namespace

class TestQuality : public QObject {
  Q_OBJECT
 private slots:
  // Issue 27 item 3: the angle measures' histograms span what the cells can have (a triangle's
  // smallest angle is at most 60 degrees, a tetrahedron's smallest dihedral at most 70.53).
  void angle_histograms_span_what_the_cells_can_have() {
    SquareSampleParams sq;
    const Mesh tri = square_triangles(sq);
    BoxSampleParams bx;
    const Mesh tet = box_tetrahedra(bx);
    struct Case {
      const Mesh* mesh;
      QualityMeasure measure;
      double lower, upper;
    };
    for (const Case& c : {Case{&tri, QualityMeasure::MinAngle, 0, 60}, Case{&tri, QualityMeasure::MaxAngle, 60, 180},
                          Case{&tet, QualityMeasure::MinAngle, 0, 71}, Case{&tet, QualityMeasure::MaxAngle, 70, 180}}) {
      HistogramOptions o;
      o.bins = 12;
      o.cell_dimension = c.mesh->cell_dimension;
      const std::vector<double> values = cell_quality(*c.mesh, c.measure);
      const QualitySummary s = quality_summary(values, c.measure, o);
      QCOMPARE(s.histogram.lower, c.lower);
      QCOMPARE(s.histogram.upper, c.upper);
      QVERIFY(s.min >= c.lower && s.max <= c.upper);
      // Every cell is counted: nothing falls outside the range.
      QCOMPARE(std::accumulate(s.histogram.counts.begin(), s.histogram.counts.end(), std::int64_t{0}),
               static_cast<std::int64_t>(values.size()));
    }
  }

  void regular_cells_score_one() {
    for (double scale : {1e-6, 1.0, 1e6}) {
      const Mesh tet = test::regular_tetrahedron(scale);
      QVERIFY(std::abs(only(tet, QualityMeasure::Shape) - 1.0) < 1e-12);
      QVERIFY(std::abs(only(tet, QualityMeasure::RadiusRatio) - 1.0) < 1e-12);
      QVERIFY(std::abs(only(tet, QualityMeasure::MinAngle) - std::acos(1.0 / 3.0) * 180 / M_PI) < 1e-9);
      QVERIFY(std::abs(only(tet, QualityMeasure::MaxAngle) - std::acos(1.0 / 3.0) * 180 / M_PI) < 1e-9);
      QVERIFY(std::abs(only(tet, QualityMeasure::RadiusEdgeRatio) - std::sqrt(6.0) / 4.0) < 1e-12);
      const Mesh tri = test::equilateral_triangle(scale);
      QVERIFY(std::abs(only(tri, QualityMeasure::Shape) - 1.0) < 1e-12);
      QVERIFY(std::abs(only(tri, QualityMeasure::RadiusRatio) - 1.0) < 1e-12);
      QVERIFY(std::abs(only(tri, QualityMeasure::MinAngle) - 60.0) < 1e-9);
      QVERIFY(std::abs(only(tri, QualityMeasure::MaxAngle) - 60.0) < 1e-9);
      QVERIFY(std::abs(only(tri, QualityMeasure::RadiusEdgeRatio) - 1.0 / std::sqrt(3.0)) < 1e-12);
    }
  }

  void degenerate_cells_score_zero() {
    const Mesh flat_tet = test::single_cell(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    QCOMPARE(only(flat_tet, QualityMeasure::Shape), 0.0);
    QCOMPARE(only(flat_tet, QualityMeasure::RadiusRatio), 0.0);
    QVERIFY(std::isinf(only(flat_tet, QualityMeasure::RadiusEdgeRatio)));
    const Mesh line_tri = test::single_cell(2, {0, 0, 1, 0, 2, 0});
    QCOMPARE(only(line_tri, QualityMeasure::Shape), 0.0);
    QVERIFY(std::abs(only(line_tri, QualityMeasure::MinAngle)) < 1e-9);
    QVERIFY(std::abs(only(line_tri, QualityMeasure::MaxAngle) - 180.0) < 1e-9);
    const Mesh point_tri = test::single_cell(2, {1, 1, 1, 1, 1, 1});
    QCOMPARE(only(point_tri, QualityMeasure::Shape), 0.0);
  }

  void inverted_cells_score_negative() {
    // An inverted cell among positive ones scores negative; a mesh of negative cells only is
    // consistently flipped and scores as its mirror.
    for (int d : {3, 2}) {
      Mesh m = d == 3 ? test::regular_tetrahedron() : test::equilateral_triangle();
      const auto k = static_cast<std::size_t>(d + 1);
      std::vector<Index> flipped(m.cells.begin(), m.cells.end());
      std::swap(flipped[0], flipped[1]);
      Mesh mixed = m;
      mixed.cells.insert(mixed.cells.end(), flipped.begin(), flipped.end());
      for (QualityMeasure measure : {QualityMeasure::Shape, QualityMeasure::RadiusRatio}) {
        const auto q = cell_quality(mixed, measure);
        QCOMPARE(q.size(), std::size_t{2});
        QVERIFY(q[0] > 0);
        QVERIFY(std::abs(q[1] + q[0]) < 1e-12);
      }
      QVERIFY(std::abs(cell_quality(mixed)[1] + 1.0) < 1e-12);
      Mesh mirror = m;
      mirror.cells.assign(flipped.begin(), flipped.begin() + static_cast<std::ptrdiff_t>(k));
      QVERIFY(std::abs(only(mirror, QualityMeasure::Shape) - 1.0) < 1e-12);
      QVERIFY(only(mirror, QualityMeasure::RadiusRatio) > 0);
      QVERIFY(std::abs(evaluate_cells(mirror).shape[0] - 1.0) < 1e-12);
      QVERIFY(evaluate_cells(mixed).shape[1] < 0);
    }
  }

  void right_triangle_has_known_values() {
    const Mesh tri = test::single_cell(2, {0, 0, 1, 0, 0, 1});
    // A = 1/2, l^2 = 1 + 1 + 2, l_rms^2 = 4/3: q = 4/sqrt(3) * 0.5 / (4/3) = sqrt(3)/2.
    QVERIFY(std::abs(only(tri, QualityMeasure::Shape) - std::sqrt(3.0) / 2.0) < 1e-14);
    QVERIFY(std::abs(only(tri, QualityMeasure::MinAngle) - 45.0) < 1e-12);
    QVERIFY(std::abs(only(tri, QualityMeasure::MaxAngle) - 90.0) < 1e-12);
    // r_in = (a+b-c)/2 = (2 - sqrt 2)/2, R = sqrt(2)/2: rho = 2 r / R = 2 (sqrt 2 - 1).
    QVERIFY(std::abs(only(tri, QualityMeasure::RadiusRatio) - 2 * (std::sqrt(2.0) - 1)) < 1e-14);
    QVERIFY(std::abs(only(tri, QualityMeasure::RadiusEdgeRatio) - std::sqrt(2.0) / 2.0) < 1e-14);
  }

  void summary_reports_worst_cell_and_counts() {
    const Mesh m = box_tetrahedra({});
    const auto q = cell_quality(m);
    HistogramOptions seven;
    seven.bins = 7;
    const QualitySummary s = quality_summary(q, QualityMeasure::Shape, seven);
    QCOMPARE(s.count, m.cell_count());
    QCOMPARE(s.min, *std::min_element(q.begin(), q.end()));
    QCOMPARE(q[s.worst_cell], s.min);
    QCOMPARE(q[s.max_cell], s.max);
    QCOMPARE(s.histogram.counts.size(), std::size_t{7});
    const auto total = std::accumulate(s.histogram.counts.begin(), s.histogram.counts.end(), std::int64_t{0});
    QCOMPARE(total + s.histogram.below + s.histogram.above, static_cast<std::int64_t>(m.cell_count()));
    // Each value lies in its bin's range.
    for (double v : q) {
      const auto b = s.histogram.bin_of(v);
      QVERIFY(b >= 0 && b < 7);
      QVERIFY(v >= s.histogram.lower + static_cast<double>(b) * s.histogram.bin_width() - 1e-12);
    }
    const QualitySummary r =
        quality_summary(cell_quality(m, QualityMeasure::RadiusEdgeRatio), QualityMeasure::RadiusEdgeRatio);
    QCOMPARE(r.worst_cell, r.max_cell);
  }

  void angle_histogram_counts_every_angle() {
    const Mesh m = box_tetrahedra({});
    const Histogram h = angle_histogram(m, 5.0);
    QCOMPARE(h.counts.size(), std::size_t{36});
    QCOMPARE(std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0}),
             static_cast<std::int64_t>(6 * m.cell_count()));
    const Mesh t = square_triangles({});
    const Histogram a = angle_histogram(t, 10.0);
    QCOMPARE(std::accumulate(a.counts.begin(), a.counts.end(), std::int64_t{0}),
             static_cast<std::int64_t>(3 * t.cell_count()));
    // Triangle angles sum to 180: the mean angle is exactly 60.
    double weighted = 0;
    for (std::size_t i = 0; i < a.counts.size(); ++i)
      weighted += static_cast<double>(a.counts[i]) * (10.0 * static_cast<double>(i) + 5.0);
    QVERIFY(std::abs(weighted / (3.0 * static_cast<double>(t.cell_count())) - 60.0) < 5.0);
  }

  void evaluation_agrees_with_single_measures() {
    BoxSampleParams p;
    p.bad_fraction = 0.3;  // many non-round cells: the batch kernel's fallback path is used too
    const Mesh m = box_tetrahedra(p);
    const Classification reference = classify_cells(m);
    const CellEvaluation e = evaluate_cells(m);
    const auto shape = cell_quality(m, QualityMeasure::Shape);
    const auto lo = cell_quality(m, QualityMeasure::MinAngle);
    const auto hi = cell_quality(m, QualityMeasure::MaxAngle);
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      QVERIFY(std::abs(e.shape[c] - shape[c]) < 1e-12);
      // The evaluation takes its arc cosines from the vector math library (< 4 ulp).
      // Angles come from arc cosines, which amplify round-off near 0 and 180 degrees: compare
      // the cosines.
      const double to_rad = M_PI / 180.0;
      QVERIFY2(std::abs(std::cos(e.min_angle[c] * to_rad) - std::cos(lo[c] * to_rad)) < 1e-12,
               qPrintable(QString("cell %1: %2 vs %3").arg(c).arg(e.min_angle[c], 0, 'g', 17).arg(lo[c], 0, 'g', 17)));
      QVERIFY(std::abs(std::cos(e.max_angle[c] * to_rad) - std::cos(hi[c] * to_rad)) < 1e-12);
      QCOMPARE(e.classification.classes[c], reference.classes[c]);
      QVERIFY(std::abs(e.classification.degrees[c] - reference.degrees[c]) < 1e-3f);
    }
  }

  void shape_agrees_with_verdict_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<bool>("shared");
    QTest::newRow("generated box") << "" << false;
    QTest::newRow("elephant.1.ele") << "meshes/tet/elephant.1.ele" << true;
    QTest::newRow("sphere.1.ele") << "meshes/tet/sphere.1.ele" << true;
    QTest::newRow("sphere_cgal.mesh") << "meshes/tet/sphere_cgal.mesh" << true;
    QTest::newRow("elephant.off") << "meshes/surface/elephant.off" << true;
    QTest::newRow("cow.off") << "meshes/surface/cow.off" << true;
    QTest::newRow("part1_netgen.stl") << "meshes/surface/part1_netgen.stl" << true;
  }
  void shape_agrees_with_verdict() {
    QFETCH(QString, file);
    QFETCH(bool, shared);
    if (shared) AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = shared ? io::read_mesh(test::shared_file(file.toStdString())) : box_tetrahedra({});
    const auto ours = cell_quality(m, QualityMeasure::Shape);
    const auto verdict = verdict_shape(m);
    QCOMPARE(verdict.size(), ours.size());
    const double exponent = m.cell_dimension == 3 ? 2.0 / 3.0 : 1.0;
    std::size_t compared = 0;
    for (std::size_t c = 0; c < ours.size(); ++c) {
      if (ours[c] <= 0) continue;  // Verdict reports 0 for inverted cells
      const double expected = std::pow(ours[c], exponent);
      if (std::abs(expected - verdict[c]) > 1e-9) {
        QFAIL(qPrintable(QString("cell %1: ours^(%2) = %3, Verdict %4")
                             .arg(c)
                             .arg(exponent)
                             .arg(expected, 0, 'g', 17)
                             .arg(verdict[c], 0, 'g', 17)));
      }
      ++compared;
    }
    QCOMPARE(compared, ours.size());  // every shared mesh is positively oriented
  }

  // The other measures against Verdict: the min and max angle of triangles in degrees, and the
  // radius ratio of triangles and tetrahedra, which Verdict reports inverted (R / (p r) >= 1 where
  // ours is p r / R <= 1). (Verdict's tetrahedron "min angle" is not the minimum dihedral angle:
  // it is larger on every shared tetrahedral mesh; the dihedral angles are checked against the
  // cosines of the face normals in evaluation_matches_the_measures instead.)
  void other_measures_agree_with_verdict_data() { shape_agrees_with_verdict_data(); }
  void other_measures_agree_with_verdict() {
    QFETCH(QString, file);
    QFETCH(bool, shared);
    if (shared) AMESH_REQUIRE_SHARED_DATA();
    const Mesh m = shared ? io::read_mesh(test::shared_file(file.toStdString())) : box_tetrahedra({});
    const bool tets = m.cell_dimension == 3;
    struct Case {
      QualityMeasure ours;
      int triangle, tet;
      bool inverted, triangles_only;
      double tolerance;
    };
    const Case cases[] = {
        {QualityMeasure::MinAngle, VTK_QUALITY_MIN_ANGLE, VTK_QUALITY_MIN_ANGLE, false, true, 1e-5},
        {QualityMeasure::MaxAngle, VTK_QUALITY_MAX_ANGLE, VTK_QUALITY_MAX_ANGLE, false, true, 1e-5},
        {QualityMeasure::RadiusRatio, VTK_QUALITY_RADIUS_RATIO, VTK_QUALITY_RADIUS_RATIO, true, false, 1e-7},
    };
    for (const Case& k : cases) {
      if (k.triangles_only && tets) continue;
      const auto ours = cell_quality(m, k.ours);
      const auto verdict = verdict_values(m, k.triangle, k.tet);
      QCOMPARE(verdict.size(), ours.size());
      QVERIFY(!ours.empty());
      for (std::size_t c = 0; c < ours.size(); ++c) {
        const double expected = k.inverted ? 1.0 / ours[c] : ours[c];
        if (!(std::abs(expected - verdict[c]) <= k.tolerance * std::max(1.0, std::abs(expected))))
          QFAIL(qPrintable(QString("%1, cell %2: ours %3, Verdict %4")
                               .arg(QString::fromUtf8(measure_name(k.ours).data()))
                               .arg(c)
                               .arg(expected, 0, 'g', 17)
                               .arg(verdict[c], 0, 'g', 17)));
      }
    }
    if (tets) {
      // Dihedral angles from the faces' outward normals, written independently of core/simplex.h:
      // the angle at edge (i, j) is 180 degrees minus the angle between the normals of the two
      // faces that contain it (the faces opposite the other two vertices k, l).
      const auto lo = cell_quality(m, QualityMeasure::MinAngle);
      const auto hi = cell_quality(m, QualityMeasure::MaxAngle);
      auto at = [&](std::size_t c, int i) {
        const Index v = m.cells[c * 4 + static_cast<std::size_t>(i)];
        return std::array<double, 3>{m.points[3 * v], m.points[3 * v + 1], m.points[3 * v + 2]};
      };
      for (std::size_t c = 0; c < m.cell_count(); ++c) {
        std::array<std::array<double, 3>, 4> n{};  // n[k]: normal of the face opposite vertex k, pointing away from k
        for (int k = 0; k < 4; ++k) {
          const auto a = at(c, (k + 1) % 4), b = at(c, (k + 2) % 4), d = at(c, (k + 3) % 4), o = at(c, k);
          const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]},
              w{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
          std::array<double, 3> x{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
          const double side = x[0] * (o[0] - a[0]) + x[1] * (o[1] - a[1]) + x[2] * (o[2] - a[2]);
          const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) * (side > 0 ? -1.0 : 1.0);
          for (double& e : x) e /= len;
          n[static_cast<std::size_t>(k)] = x;
        }
        double smallest = 180.0, largest = 0.0;
        for (int k = 0; k < 4; ++k)
          for (int l = k + 1; l < 4; ++l) {
            const auto& p = n[static_cast<std::size_t>(k)];
            const auto& q = n[static_cast<std::size_t>(l)];
            const double cosine = std::clamp(p[0] * q[0] + p[1] * q[1] + p[2] * q[2], -1.0, 1.0);
            const double angle = 180.0 - std::acos(cosine) * 180.0 / M_PI;
            smallest = std::min(smallest, angle);
            largest = std::max(largest, angle);
          }
        if (!(std::abs(smallest - lo[c]) < 1e-6 && std::abs(largest - hi[c]) < 1e-6))
          QFAIL(qPrintable(QString("cell %1: dihedral %2..%3, ours %4..%5")
                               .arg(c)
                               .arg(smallest, 0, 'g', 17)
                               .arg(largest, 0, 'g', 17)
                               .arg(lo[c], 0, 'g', 17)
                               .arg(hi[c], 0, 'g', 17)));
      }
    }
  }

  // The measure table: every name and alias parses back, the directions and ranges are the ones
  // refinement and the panels rely on.
  void measure_table_is_consistent() {
    for (QualityMeasure m : all_quality_measures()) {
      const MeasureInfo& info = measure_info(m);
      QCOMPARE(info.measure, m);
      QCOMPARE(parse_measure(info.name), m);
      for (std::string_view alias : info.aliases)
        if (!alias.empty()) QCOMPARE(parse_measure(alias), m);
      QVERIFY(valid_bound(m, info.default_threshold));
      QVERIFY(!valid_bound(m, 0.0));
      QVERIFY(!valid_bound(m, std::nan("")));
      QCOMPARE(relative_to_bound(m, info.default_threshold, info.default_threshold), 1.0);
    }
    QVERIFY(valid_bound(QualityMeasure::Shape, 1.0) && !valid_bound(QualityMeasure::Shape, 1.01));
    QVERIFY(!valid_bound(QualityMeasure::MaxAngle, 180.0) && valid_bound(QualityMeasure::MaxAngle, 179.9));
    QVERIFY(valid_bound(QualityMeasure::RadiusEdgeRatio, 1e6));
    QVERIFY(!lower_is_worse(QualityMeasure::MaxAngle) && !lower_is_worse(QualityMeasure::RadiusEdgeRatio));
    QVERIFY(lower_is_worse(QualityMeasure::Shape) && lower_is_worse(QualityMeasure::MinAngle));
    QCOMPARE(valid_bound_text(QualityMeasure::MaxAngle), std::string("above 0 and below 180 degrees"));
  }

  void bad_arguments_are_errors() {
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_measure("beauty"));
    QCOMPARE(parse_measure("min-dihedral"), QualityMeasure::MinAngle);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, make_histogram({1.0}, 0, 1, 0));
    Mesh segments;
    segments.dimension = 2;
    segments.cell_dimension = 1;
    segments.points = {0, 0, 1, 0};
    segments.cells = {0, 1};
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, cell_quality(segments));
  }
};

QTEST_APPLESS_MAIN(TestQuality)
#include "test_quality.moc"
