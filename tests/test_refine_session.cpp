// The Refinement panel's session model without widgets (app/refine_session.h): the input's row,
// the rows of a job as the core streams them, the best by the core's rule, a job from the best,
// auto's replaced history, the CSV the CLI writes.
#include <QtTest>

#include <cmath>

#include "app/refine_session.h"
#include "core/quality.h"
#include "core/refine/refine_report.h"
#include "core/sample_meshes.h"

using namespace amesh;
using namespace amesh::app;

namespace {

std::shared_ptr<const Mesh> bad_box() {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = 4;
  p.bad_fraction = 0.3;
  p.seed = 3;
  return std::make_shared<const Mesh>(box_tetrahedra(p));
}

refine::RefineParams shape_target(double threshold) {
  refine::RefineParams p;
  p.target.measure = QualityMeasure::Shape;
  p.target.threshold = threshold;
  p.strategy = refine::Strategy::Improve;
  p.max_iterations = 4;
  return p;
}

// Runs the core on `from` and feeds the session as the panel does (iteration 0, then each row).
refine::RefineResult run_job(RefineSession& session, const Mesh& from, const refine::RefineParams& p) {
  refine::RefineParams streamed = p;
  streamed.on_iteration = [&](const refine::Iteration& row, std::shared_ptr<const Mesh> mesh) {
    if (row.iteration == 0)
      session.job_input(row);
    else
      session.add(row, std::move(mesh));
  };
  refine::RefineResult result = refine::refine(from, streamed);
  session.finish(result, from);
  return result;
}

}  // namespace

class TestRefineSession : public QObject {
  Q_OBJECT
 private slots:
  void the_input_row_is_the_cores() {
    const auto box = bad_box();
    RefineSession s;
    s.start(box, nullptr, shape_target(0.3));
    QCOMPARE(s.rows().size(), std::size_t{1});
    const refine::Iteration core = refine::evaluate_target(*box, shape_target(0.3).target);
    QCOMPARE(s.row(0).worst, core.worst);
    QCOMPARE(s.row(0).below, core.below);
    QVERIFY(s.row(0).below > 0);
    QCOMPARE(s.row(0).note, std::string("input"));
    QCOMPARE(s.best(), 0);
    QCOMPARE(s.mesh(0), box);
  }

  void a_job_streams_its_rows_and_the_best_is_the_cores() {
    const auto box = bad_box();
    RefineSession s;
    const auto p = shape_target(0.35);
    s.start(box, nullptr, p);
    std::shared_ptr<const Mesh> from;
    QVERIFY(s.begin_job(p, &from));
    QVERIFY(!from);  // (the input)
    const refine::RefineResult r = run_job(s, *box, p);
    QVERIFY(r.changed);
    QCOMPARE(s.rows().size(), r.history.size());
    QCOMPARE(static_cast<std::size_t>(s.best()), r.best_iteration);
    QVERIFY(s.mesh(s.best()));
    QCOMPARE(s.mesh(s.best())->cells, r.mesh.cells);
    QCOMPARE(s.mesh(s.best())->points, r.mesh.points);
    QVERIFY(!s.replaced());
    // The panel's CSV is the CLI's.
    QCOMPARE(s.history_csv(), refine::history_csv(r.history, 3));
    QVERIFY(s.worst_cell(s.best()) >= 0);
  }

  void a_second_job_goes_on_from_the_best() {
    const auto box = bad_box();
    RefineSession s;
    auto p = shape_target(0.35);
    p.max_iterations = 1;
    s.start(box, nullptr, p);
    std::shared_ptr<const Mesh> from;
    QVERIFY(s.begin_job(p, &from));
    run_job(s, *box, p);
    const int best = s.best();
    QVERIFY(best > 0);
    QVERIFY(s.begin_job(p, &from));
    QCOMPARE(from, s.mesh(best));
    QCOMPARE(s.base(), best);
    QCOMPARE(s.rows().size(), static_cast<std::size_t>(best) + 1);
    run_job(s, *from, p);
    // The second job's rows are numbered after the first's.
    QCOMPARE(s.rows().back().iteration, static_cast<int>(s.rows().size()) - 1);
  }

  void autos_other_run_replaces_the_streamed_rows() {
    const auto box = bad_box();
    RefineSession s;
    auto p = shape_target(0.35);
    p.strategy = refine::Strategy::Auto;
    s.start(box, nullptr, p);
    std::shared_ptr<const Mesh> from;
    QVERIFY(s.begin_job(p, &from));
    refine::RefineResult other;
    other.strategy_used = refine::Strategy::Combined;  // auto streams improve for tetrahedra
    other.changed = true;
    other.best_iteration = 2;
    other.mesh = *box;
    for (int k = 0; k < 3; ++k) {
      refine::Iteration row;
      row.iteration = k;
      row.worst = 0.1 * k;
      other.history.push_back(row);
    }
    s.finish(other, *box);
    QVERIFY(s.replaced());
    QCOMPARE(s.rows().size(), std::size_t{3});
    QCOMPARE(s.best(), 2);
    QVERIFY(s.mesh(2));
    QVERIFY(!s.mesh(1));  // (not streamed: not kept)
  }

  void targets_judge_alike() {
    auto a = shape_target(0.3), b = shape_target(0.3);
    b.max_iterations = 9;  // limits do not change what the rows mean
    QVERIFY(RefineSession::same_target(a, b));
    b.target.threshold = 0.4;
    QVERIFY(!RefineSession::same_target(a, b));
    b = a;
    b.boundary = refine::BoundaryPolicy::Shape;
    QVERIFY(!RefineSession::same_target(a, b));
  }
};

QTEST_APPLESS_MAIN(TestRefineSession)
#include "test_refine_session.moc"
