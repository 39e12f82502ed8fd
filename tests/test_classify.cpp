// Classification (DOMAIN.md section 4) on cells built to be of each class.
#include <cmath>

#include "core/classify.h"
#include "core/sample_meshes.h"
#include "core/errors.h"
#include "test_support.h"

using namespace amesh;

namespace {

ClassAndDegree classify_one(const Mesh& m) {
  const Classification c = classify_cells(m);
  return {c.classes.at(0), c.degrees.at(0)};
}

}  // namespace

class TestClassify : public QObject {
  Q_OBJECT
 private slots:
  void triangles_data() {
    QTest::addColumn<QVector<double>>("points");
    QTest::addColumn<QString>("expected");
    QTest::addColumn<double>("min_degree");
    QTest::newRow("equilateral") << QVector<double>{0, 0, 1, 0, 0.5, std::sqrt(3.0) / 2} << "round" << 99.999;
    // One edge much shorter than the other two: a dagger (needle-like triangle).
    QTest::newRow("dagger") << QVector<double>{0, 0, 0.05, 0, 0.025, 1} << "dagger" << 90.0;
    // Two small angles and one near 180 degrees: a blade.
    QTest::newRow("blade") << QVector<double>{0, 0, 1, 0, 0.5, 0.02} << "blade" << 90.0;
    QTest::newRow("collinear") << QVector<double>{0, 0, 1, 0, 2, 0} << "blade" << 99.999;
  }
  void triangles() {
    QFETCH(QVector<double>, points);
    QFETCH(QString, expected);
    QFETCH(double, min_degree);
    const ClassAndDegree r = classify_one(test::single_cell(2, std::vector<double>(points.begin(), points.end())));
    QCOMPARE(QString::fromStdString(std::string(class_name(r.cell_class))), expected);
    QVERIFY2(r.degree >= min_degree, qPrintable(QString("degree %1").arg(r.degree)));
  }

  void triangle_degree_formulas() {
    // Right isosceles triangle: rho = 2(sqrt 2 - 1) = 0.828 -> round with degree 82.8.
    const ClassAndDegree r = classify_triangle(1, 1, std::sqrt(2.0));
    QCOMPARE(r.cell_class, CellClass::Round);
    QVERIFY(std::abs(r.degree - 100 * 2 * (std::sqrt(2.0) - 1)) < 1e-4);
    // Sides 1, 10, 10: dagger degree 1 - 1/10 = 90 %.
    const ClassAndDegree d = classify_triangle(10, 1, 10);
    QCOMPARE(d.cell_class, CellClass::Dagger);
    QVERIFY(std::abs(d.degree - 90.0f) < 1e-4);
  }

  void tetrahedra_data() {
    QTest::addColumn<QVector<double>>("points");
    QTest::addColumn<QString>("expected");
    const double h = std::sqrt(2.0 / 3.0);
    QTest::newRow("regular") << QVector<double>{1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1} << "round";
    // Four vertices near the corners of a square, alternately lifted: a sliver.
    QTest::newRow("sliver") << QVector<double>{0, 0, 0, 1, 0, 0.02, 1, 1, 0, 0, 1, 0.02} << "sliver";
    // One vertex just above the centre of the opposite face: a cap.
    QTest::newRow("cap") << QVector<double>{0, 0, 0, 1, 0, 0, 0.5, 0.9, 0, 0.5, 0.3, 0.02} << "cap";
    // One edge much shorter than the rest (two vertices close together): a wedge.
    QTest::newRow("wedge") << QVector<double>{0, 0, 0, 1, 0, 0, 0.5, h * 1.2, 0, 0.5, h * 1.2, 0.02} << "wedge";
    // Three vertices close together, far from the fourth: a needle.
    QTest::newRow("needle") << QVector<double>{0, 0, 0, 0.02, 0, 0, 0.01, 0.017, 0, 0.01, 0.006, 1} << "needle";
  }
  void tetrahedra() {
    QFETCH(QVector<double>, points);
    QFETCH(QString, expected);
    const ClassAndDegree r = classify_one(test::single_cell(3, std::vector<double>(points.begin(), points.end())));
    QCOMPARE(QString::fromStdString(std::string(class_name(r.cell_class))), expected);
    QVERIFY(r.degree >= 0 && r.degree <= 100);
    if (expected == "round") QVERIFY(std::abs(r.degree - 100.0f) < 1e-3);
  }

  void degenerate_cells_are_flagged() {
    const Classification c = classify_cells(test::single_cell(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}));
    QCOMPARE(int{c.degenerate[0]}, 1);
    QCOMPARE(degenerate_count(c), std::size_t{1});
    QCOMPARE(c.degrees[0], 100.0f);  // ratios with zero angles are 0, so the degree is 100 %
  }

  void counts_and_filters_are_consistent() {
    const Mesh m = box_tetrahedra({});
    const Classification c = classify_cells(m);
    std::size_t total = 0;
    double percent = 0;
    for (const ClassCount& k : class_counts(c)) {
      total += k.count;
      percent += k.percent;
      const auto ids = filter_cells(c, {k.cell_class}, 0.0);
      QCOMPARE(ids.size(), k.count);
    }
    QCOMPARE(total, m.cell_count());
    QVERIFY(std::abs(percent - 100.0) < 1e-9);
    const auto slivers = filter_cells(c, {CellClass::Sliver}, 90.0);
    for (Index i : slivers) {
      QCOMPARE(c.classes[static_cast<std::size_t>(i)], CellClass::Sliver);
      QVERIFY(c.degrees[static_cast<std::size_t>(i)] >= 90.0f);
    }
    QCOMPARE(class_counts(c).size(), std::size_t{8});
    QVERIFY(class_counts(c)[0].count > 0);  // jittered Kuhn cells are mostly round
  }

  void names_round_trip() {
    for (CellClass k : classes_for_dimension(3)) QCOMPARE(parse_cell_class(class_name(k)), k);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_cell_class("teapot"));
  }
};

QTEST_APPLESS_MAIN(TestClassify)
#include "test_classify.moc"
