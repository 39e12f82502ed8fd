// The panels' flows driven as a user drives them: the Hull panel against the CLI, the Collision
// panel's animated preview and collision-free mesh, and the Refinement panel (steps streamed into
// the history chart, Stop, the result added to the document, Delaunay refinement of triangles,
// further bounds, what it refuses to refine).
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>

#include <numeric>

#include "core/classify.h"
#include "core/collision/collision.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"
#include "views/history_chart.h"
#include "studio_support.h"

using namespace amesh;
using namespace amesh::test;
using amesh::app::ItemId;
using amesh::app::MainWindow;
using amesh::app::Panel;

class TestPanels : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void hull_panel_reports_what_the_cli_reports() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    w->show_panel(Panel::Hull);
    app::HullPanel* hull = w->hull_panel();
    QCOMPARE(hull->item(), box);
    QTRY_VERIFY(hull->report().has_value());
    QProcess cli;
    cli.start(AMESH_BINARY, {"hull", kBox, "-o", QString::fromStdString(dir.file("h.vtu")), "--json"});
    QVERIFY(cli.waitForFinished(30000));
    QCOMPARE(cli.exitCode(), 0);
    const QJsonObject j = QJsonDocument::fromJson(cli.readAllStandardOutput()).object();
    const HullReport r = *hull->report();
    QCOMPARE(static_cast<qint64>(r.faces), j["faces"].toInteger());
    QCOMPARE(static_cast<qint64>(r.vertices), j["vertices"].toInteger());
    QCOMPARE(r.closed, j["closed"].toBool());
    QCOMPARE(r.euler_characteristic, j["euler_characteristic"].toInteger());
    QVERIFY(r.genus && *r.genus == 0 && j["genus"].toInteger() == 0);
    QVERIFY(std::abs(r.enclosed_measure - r.mesh_measure) < 1e-12);
    // Create hull: one undoable item under the box.
    QTest::mouseClick(hull->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{2});
    QCOMPARE(w->document()->items()[1].parent, box);
    QCOMPARE(w->document()->items()[1].mesh->cell_count(), r.faces);
    QCOMPARE(hull->item(), box);  // the panel stays on the box, with the report of what was made
    QCOMPARE(hull->report()->faces, r.faces);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
  }

  // Issue 27 item 4: a selection without faces (no interfaces in a one-region mesh) is neither
  // "not closed" nor "not manifold".
  void hull_panel_of_no_faces_claims_nothing() {
    test::TempDir dir;
    BoxSampleParams p;
    p.nx = p.ny = p.nz = 3;
    p.two_regions = false;
    const std::string path = dir.file("one-region.vtu");
    io::write_mesh(box_tetrahedra(p), path);
    auto w = make_window();
    const ItemId box = open_and_wait(*w, QString::fromStdString(path));
    w->select_item(box);
    w->show_panel(Panel::Hull);
    app::HullPanel* hull = w->hull_panel();
    hull->set_selection(app::HullSelection::Interfaces);
    QTRY_VERIFY(hull->report().has_value() && hull->report()->faces == 0);
    QTableWidget* table = hull->report_table();
    for (int row = 0; row < table->rowCount(); ++row) {
      const QString name = table->item(row, 0)->text();
      if (name == "Closed" || name == "Manifold" || name == "Genus" || name == "Euler characteristic")
        QVERIFY2(table->item(row, 1)->text().contains("no faces"),
                 qPrintable(name + ": " + table->item(row, 1)->text()));
    }
  }

  void closing_with_a_collision_preview_shown() {
    for (int round = 0; round < 3; ++round) {
      auto w = make_window();
      const ItemId a = open_and_wait(*w, kBox);
      const ItemId b = open_and_wait(*w, kBox);
      select_items(*w, {a, b});
      w->action("collide")->trigger();
      QTRY_VERIFY_WITH_TIMEOUT(w->collision_panel()->ready(), 30000);
      w->collision_panel()->set_path({0.5, 0.3, 0.2}, 30, 2, 4);
      QTRY_VERIFY_WITH_TIMEOUT(w->collision_panel()->ready() && w->collision_panel()->counts().size() == 5, 30000);
      w->collision_panel()->show_step(2);
      QVERIFY(w->collision_panel()->isVisible());
      QVERIFY(w->scene()->collision_view());
      w.reset();  // destroyed while shown
    }
  }

  void collision_preview_animates_and_creates_the_collision_free_mesh() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId a = open_and_wait(*w, kBox);
    const ItemId b = open_and_wait(*w, kBox);
    QVERIFY(a && b);
    select_items(*w, {a, b});
    QVERIFY(w->action("collide")->isEnabled());
    w->action("collide")->trigger();
    QCOMPARE(w->current_panel(), Panel::Collision);
    app::CollisionPanel* panel = w->collision_panel();
    QCOMPARE(panel->a(), a);
    QCOMPARE(panel->b(), b);
    QTRY_VERIFY_WITH_TIMEOUT(panel->ready(), 30000);
    // Step 0: B lies on A (a copy): the vertex test tags nothing; overlap tags every cell.
    QVERIFY(panel->result());
    QCOMPARE(panel->result()->tagged_count, std::size_t{0});
    const int undo_base = w->document()->undo_stack()->count();
    panel->set_path({0.5, 0.3, 0.2}, 30, 2, 10);
    QTRY_VERIFY_WITH_TIMEOUT(panel->ready() && panel->counts().size() == 11, 30000);
    QCOMPARE(panel->counts()[0], std::size_t{0});
    QVERIFY(panel->counts()[5] > 0);
    // Drag the timeline to step 5 with the mouse: the view shows B moved and the tagged cells.
    drag_slider(panel->timeline(), 5);
    QCOMPARE(panel->step(), 5);
    QCOMPARE(panel->result()->tagged_count, panel->counts()[5]);
    QVERIFY(w->scene()->collision_view());
    QCOMPARE(w->scene()->collision_view()->tagged.size(), panel->counts()[5]);
    QVERIFY(!w->scene()->mesh_layer(a)->highlight().empty());
    QVERIFY(w->scene()->mesh_layer(b)->transform() == panel->path().at_step(5, Transform{}));
    // The same counts as the core on the same placement.
    {
      const Mesh box = io::read_mesh(kBox.toStdString());
      collision::Collider c(box, box, {collision::Mode::Vertex, false});
      QCOMPARE(c.run(panel->path().at_step(5)).tagged_count, panel->counts()[5]);
    }
    // Play a while, then pause: steps advance, the document is not edited.
    QTest::mouseClick(panel->play_button(), Qt::LeftButton);
    QVERIFY(panel->playing());
    QTRY_VERIFY_WITH_TIMEOUT(panel->step() != 5, 5000);
    QTest::mouseClick(panel->play_button(), Qt::LeftButton);
    QVERIFY(!panel->playing());
    QCOMPARE(w->document()->undo_stack()->count(), undo_base);
    QVERIFY(w->document()->find(b)->transform.is_identity());
    // A click on a chart bar shows that step.
    click_chart(panel->chart(), 7);
    QCOMPARE(panel->step(), 7);
    // Hidden removed cells: A is drawn as the collision-free mesh.
    panel->set_hide_removed(true);
    QVERIFY(w->scene()->collision_free_layer());
    QCOMPARE(w->scene()->collision_free_layer()->mesh().cell_count(),
             w->document()->find(a)->mesh->cell_count() - panel->counts()[7]);
    panel->set_hide_removed(false);
    // Create the collision-free mesh: one undo step, a child of A, without the tagged cells.
    QTest::mouseClick(panel->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->undo_stack()->count(), undo_base + 1);
    const app::Item& made = w->document()->items().back();
    QCOMPARE(made.parent, a);
    QCOMPARE(made.mesh->cell_count(), w->document()->find(a)->mesh->cell_count() - panel->counts()[7]);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{2});
    // Frames and CSV.
    panel->export_frames(QString::fromStdString(dir.file("frames")));
    QVERIFY(QFileInfo::exists(QString::fromStdString(dir.file("frames/frame_010.png"))));
    QVERIFY(QFileInfo(QString::fromStdString(dir.file("frames/animation.gif"))).size() > 1000);
    QVERIFY(panel->csv().startsWith("step,t,tagged\n0,0,0\n"));
    // B leaves the document: the preview ends.
    w->operations()->remove(b);
    QVERIFY(!w->scene()->collision_view());
    QCOMPARE(panel->b(), ItemId{0});
  }

  void refinement_panel_runs_steps_stops_and_adds_the_result() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    QVERIFY(box);
    w->select_item(box);
    QVERIFY(w->action("refine")->isEnabled());
    w->action("refine")->trigger();
    QCOMPARE(w->current_panel(), Panel::Refine);
    app::RefinePanel* panel = w->refine_panel();
    QCOMPARE(panel->item(), box);
    const Mesh input = *w->document()->find(box)->mesh;
    const double input_worst = quality_summary(cell_quality(input), QualityMeasure::Shape).worst;
    // A target one iteration does not reach.
    refine::RefineParams target = panel->params();
    target.target.threshold = 0.5;
    panel->set_params(target);
    // Step: one iteration, the session's history grows, the document does not change.
    const int undo_base = w->document()->undo_stack()->count();
    QTest::mouseClick(panel->step_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(panel->history().size(), std::size_t{2});
    QCOMPARE(panel->history()[0].worst, input_worst);
    QVERIFY(panel->history()[1].worst > input_worst);
    QCOMPARE(w->document()->undo_stack()->count(), undo_base);
    QCOMPARE(panel->history_chart()->iterations(), 2);
    // The step's mesh is drawn in the input's place with its worst cell marked (issue 27: a faded
    // mesh with nothing to look at).
    QVERIFY(w->scene()->stand_in_layer() && w->scene()->stand_in_layer()->visible());
    QVERIFY(w->scene()->marker_shown());
    // The chart shows the target's line and stays within shape's range 0..1.
    QCOMPARE(panel->history_chart()->threshold(), 0.5);
    QVERIFY(panel->history_chart()->worst_range().first >= 0.0 && panel->history_chart()->worst_range().second <= 1.0);
    QVERIFY(panel->history_chart()->worst_range().second >= 0.5);
    // Run from there: the best mesh is added under the input in one undo step.
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QVERIFY(panel->history().size() > 2);
    QCOMPARE(w->document()->undo_stack()->count(), undo_base + 1);
    const app::Item& made = w->document()->items().back();
    QCOMPARE(made.parent, box);
    QCOMPARE(panel->item(), box);  // selecting the result keeps the session
    const double made_worst = quality_summary(cell_quality(*made.mesh), QualityMeasure::Shape).worst;
    QCOMPARE(made_worst, panel->history()[static_cast<std::size_t>(panel->best_iteration())].worst);
    QVERIFY(made_worst > input_worst);
    // The CLI gives the same mesh from the same start: a run of the core from the step's result.
    {
      refine::RefineParams params = panel->params();
      params.max_iterations = 1;
      const refine::RefineResult first = refine::refine(input, params);
      params = panel->params();
      const refine::RefineResult second = refine::refine(first.mesh, params);
      QCOMPARE(second.mesh.points, made.mesh->points);
      QCOMPARE(second.mesh.cells, made.mesh->cells);
    }
    // Before/after charts: two series, as many counts before as input cells.
    for (int kind = 0; kind < 3; ++kind) {
      panel->compare_kind()->setCurrentIndex(kind);
      QCOMPARE(panel->compare_chart()->series_data().size(), std::size_t{2});
    }
    panel->compare_kind()->setCurrentIndex(2);
    double total = 0;
    for (double v : panel->compare_chart()->series_data()[0].values) total += v;
    QCOMPARE(total, static_cast<double>(input.cell_count()));
    // A click on iteration 1 of the history shows that mesh in place of the result, drawn.
    const QRectF plot = panel->history_chart()->chart()->plotArea();
    const int k = 1;
    const double x = plot.left() + plot.width() * k / (panel->history().size() - 1);
    QTest::mouseClick(panel->history_chart()->viewport(), Qt::LeftButton, {},
                      panel->history_chart()->mapFromScene(QPointF(x, plot.center().y())));
    QCOMPARE(panel->shown_iteration(), 1);
    // The status says what that iteration did (its history note).
    QVERIFY(!panel->history()[1].note.empty());
    QVERIFY2(panel->status()->text().contains(QString::fromStdString(panel->history()[1].note)),
             qPrintable(panel->status()->text()));
    QVERIFY(w->scene()->stand_in_layer());
    QCOMPARE(&w->scene()->stand_in_layer()->mesh(), panel->iteration_mesh(1).get());
    QVERIFY(w->scene()->stand_in_layer()->visible());
    QVERIFY(!w->scene()->mesh_layer(made.id)->visible());
    QVERIFY(!w->scene()->mesh_layer(box)->visible());
    // The result hid its input when it was added (they coincide); iteration 0 shows the input
    // itself in the result's place.
    QVERIFY(!w->document()->find(box)->visible);
    QVERIFY(w->scene()->drawn(made.id));
    panel->show_iteration(0);
    QVERIFY(w->scene()->stand_in_layer() && w->scene()->stand_in_layer()->visible());
    QCOMPARE(&w->scene()->stand_in_layer()->mesh(), w->document()->find(box)->mesh.get());
    // Undo: the result goes and the input is shown again, in one step; the session's history
    // stays (it was wiped) and its best can be added again; Redo brings the result back as the
    // session's best.
    const std::size_t rows = panel->history().size();
    QVERIFY(rows > 1);
    QVERIFY(!panel->add_button()->isEnabled());
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    QVERIFY(w->document()->find(box)->visible);
    QVERIFY(w->scene()->drawn(box));
    w->select_item(box);
    QCOMPARE(panel->history().size(), rows);
    QVERIFY(panel->add_button()->isEnabled());
    w->action("redo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{2});
    QVERIFY(!panel->add_button()->isEnabled());
    QCOMPARE(panel->history().size(), rows);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    // Stop: a long run cancelled within a second leaves the document as it was.
    const std::size_t before_stop = w->document()->size();
    refine::RefineParams long_run = panel->params();
    long_run.target.threshold = 0.99;
    long_run.max_iterations = 100000;
    panel->set_params(long_run);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(panel->history().size() > 1, 90000);  // one iteration streamed (slow under ASan)
    QElapsedTimer timer;
    timer.start();
    QTest::mouseClick(panel->stop_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
#if defined(__SANITIZE_ADDRESS__)
    QVERIFY2(timer.elapsed() < 4000,
             qPrintable(QString::number(timer.elapsed())));  // the sanitizers are several times slower
#else
    QVERIFY2(timer.elapsed() < 1500, qPrintable(QString::number(timer.elapsed())));
#endif
    QCOMPARE(w->document()->size(), before_stop);
    QVERIFY(panel->history().size() > 1);
    QVERIFY(panel->add_button()->isEnabled());
    QVERIFY(panel->history_csv().startsWith("iteration,worst,below"));
    // The before/after chart has the best beside the input; the bar says it stopped.
    QCOMPARE(panel->compare_chart()->series_data().size(), std::size_t{2});
    QVERIFY(panel->progress()->format().startsWith("stopped after"));
    // Adding the best says so.
    QTest::mouseClick(panel->add_button(), Qt::LeftButton);
    QCOMPARE(w->document()->size(), before_stop + 1);
    QVERIFY2(panel->status()->text().contains("is added to the document"), qPrintable(panel->status()->text()));
  }

  void refinement_panel_refines_triangles_by_delaunay_refinement() {
    // A 2D mesh under shape: auto runs CGAL's Delaunay refinement of the triangulation first,
    // which meets a 30-degree target; the result is the CLI's, and the mesh shown with its worst
    // cell marked is not faded (2D highlights are drawn above the mesh).
    auto w = make_window();
    const ItemId square = open_and_wait(*w, kSquare);
    QVERIFY(square);
    w->select_item(square);
    w->action("refine")->trigger();
    app::RefinePanel* panel = w->refine_panel();
    QCOMPARE(panel->item(), square);
    refine::RefineParams params = panel->params();
    params.target.measure = QualityMeasure::MinAngle;
    params.target.threshold = 30;
    params.boundary = refine::BoundaryPolicy::Shape;
    panel->set_params(params);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    const app::Item& made = w->document()->items().back();
    QCOMPARE(made.parent, square);
    QVERIFY(quality_summary(cell_quality(*made.mesh, QualityMeasure::MinAngle), QualityMeasure::MinAngle).worst >=
            30.0);
    const refine::RefineResult cli = refine::refine(*w->document()->find(square)->mesh, panel->params());
    QVERIFY(cli.strategy_used == refine::Strategy::Combined);
    QCOMPARE(cli.mesh.points, made.mesh->points);
    QCOMPARE(cli.mesh.cells, made.mesh->cells);
    QVERIFY(w->scene()->stand_in_layer());
    QVERIFY(w->scene()->stand_in_layer()->visible());
    QVERIFY(!w->scene()->stand_in_layer()->translucent());
    // Under keep the engine strategy is refused with the reason, the document unchanged.
    const std::size_t items = w->document()->size();
    params.boundary = refine::BoundaryPolicy::Keep;
    params.strategy = refine::Strategy::Engine;
    panel->set_params(params);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), items);
    // Another boundary policy starts again from the input (not from the shape result, which
    // already meets the target): keep with auto refines the input, as the CLI does.
    params.strategy = refine::Strategy::Auto;
    params.max_iterations = 3;
    panel->set_params(params);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    const Mesh& input = *w->document()->find(square)->mesh;
    QCOMPARE(panel->history()[0].worst,
             quality_summary(cell_quality(input, QualityMeasure::MinAngle), QualityMeasure::MinAngle).worst);
    QVERIFY(panel->history().size() > 1);
    const refine::RefineResult keep = refine::refine(input, panel->params());
    QCOMPARE(panel->history().back().worst, keep.history.back().worst);
    // A new threshold typed in starts a new session at once: only the input's row, judged by it,
    // and no message of the old run.
    panel->threshold_spin()->setFocus();
    panel->threshold_spin()->selectAll();
    QTest::keyClicks(panel->threshold_spin(), "5");
    QTest::keyClick(panel->threshold_spin(), Qt::Key_Enter);
    QTRY_COMPARE(panel->history().size(), std::size_t{1});
    QVERIFY(panel->status()->text().isEmpty());
    const std::vector<double> angles = cell_quality(input, QualityMeasure::MinAngle);
    QCOMPARE(panel->history()[0].below,
             static_cast<std::size_t>(std::count_if(angles.begin(), angles.end(), [](double a) { return a < 5.0; })));
  }

  void refinement_panel_takes_further_bounds() {
    // Two "Also" rows: a bound every cell must meet as well. Checking one starts a new session
    // judged by all bounds (the input's lowest relative value); a run gives the core's mesh.
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    QVERIFY(box);
    w->select_item(box);
    w->action("refine")->trigger();
    app::RefinePanel* panel = w->refine_panel();
    QCOMPARE(panel->item(), box);
    QVERIFY(panel->params().target.also.empty());
    QVERIFY(std::isnan(panel->history()[0].relative));
    // (A dihedral target: the second row's shape would repeat a shape target, which is refused.)
    refine::RefineParams dihedral = panel->params();
    dihedral.target.measure = QualityMeasure::MinAngle;
    dihedral.target.threshold = 20;
    panel->set_params(dihedral);
    QVERIFY(!panel->also_measure(0)->isEnabled());
    panel->show();
    QVERIFY(panel->also_check(0)->isVisible());
    QTest::mouseClick(panel->also_check(0), Qt::LeftButton, {}, QPoint(8, panel->also_check(0)->height() / 2));
    QVERIFY(panel->also_check(0)->isChecked());
    QTest::mouseClick(panel->also_check(1), Qt::LeftButton, {}, QPoint(8, panel->also_check(1)->height() / 2));
    const refine::Target t = panel->params().target;
    QCOMPARE(t.also.size(), std::size_t{2});
    QVERIFY(t.also[0].measure == QualityMeasure::MaxAngle && t.also[0].threshold == 140.0);
    QVERIFY(t.also[1].measure == QualityMeasure::Shape && t.also[1].threshold == 0.3);
    const Mesh input = *w->document()->find(box)->mesh;
    QCOMPARE(panel->history().size(), std::size_t{1});
    const refine::Iteration first = refine::evaluate_target(input, t);
    QCOMPARE(panel->history()[0].relative, first.relative);
    QCOMPARE(panel->history()[0].below, first.below);
    QVERIFY(panel->summary()->text().contains("worst relative"));
    QVERIFY2(panel->summary()->text().contains("worst max-angle (bound 140)"), qPrintable(panel->summary()->text()));
    QCOMPARE(panel->history()[0].also_worst.size(), std::size_t{2});
    // An unticked row's controls are off; the value's range is the measure's.
    QVERIFY(panel->also_measure(0)->isEnabled());
    QCOMPARE(panel->also_threshold(0)->maximum(), 179.9);
    QCOMPARE(panel->also_threshold(1)->maximum(), 1.0);
    // A measure chosen in a row brings its default bound.
    panel->also_measure(1)->setCurrentIndex(
        panel->also_measure(1)->findData(static_cast<int>(QualityMeasure::RadiusEdgeRatio)));
    QCOMPARE(panel->also_threshold(1)->value(), 2.0);
    panel->also_measure(1)->setCurrentIndex(panel->also_measure(1)->findData(static_cast<int>(QualityMeasure::Shape)));
    refine::RefineParams params = panel->params();
    params.strategy = refine::Strategy::Improve;
    params.max_iterations = 3;
    panel->set_params(params);
    QCOMPARE(panel->params().target.also, t.also);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QVERIFY(panel->history().size() > 1);
    const refine::Iteration& best = panel->history()[static_cast<std::size_t>(panel->best_iteration())];
    QVERIFY(best.relative > first.relative);
    const refine::RefineResult core = refine::refine(input, panel->params());
    const app::Item& made = w->document()->items().back();
    QCOMPARE(made.parent, box);
    QCOMPARE(core.mesh.cells, made.mesh->cells);
    QVERIFY(panel->history_csv().startsWith("iteration,worst,relative,below"));
    // Worst cell after: the result is in the document, so the marker goes to its worst cell there.
    QTest::mouseClick(panel->worst_after_button(), Qt::LeftButton);
    QVERIFY2(panel->status()->text().contains("in the document"), qPrintable(panel->status()->text()));
    QCOMPARE(panel->shown_iteration(), panel->best_iteration());
    QVERIFY(w->scene()->marker_shown());
    // Unchecking both starts again under the plain target.
    panel->also_check(0)->setChecked(false);
    panel->also_check(1)->setChecked(false);
    QCOMPARE(panel->history().size(), std::size_t{1});
    QVERIFY(std::isnan(panel->history()[0].relative));
    QVERIFY(!panel->also_threshold(1)->isEnabled());
    // A class target's input row has its figures at once (worst shape, cells of the classes).
    refine::RefineParams slivers = panel->params();
    slivers.target.classes = {CellClass::Sliver};
    slivers.target.min_degree = 50;
    panel->set_params(slivers);
    const refine::Iteration cls = refine::evaluate_target(input, panel->params().target);
    QVERIFY(!std::isnan(panel->history()[0].worst));
    QCOMPARE(panel->history()[0].below, cls.below);
    QVERIFY(!panel->also_check(0)->isVisible());
  }

  void refinement_refuses_what_it_cannot_refine() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    w->action("hull")->trigger();
    QVERIFY(wait_idle(*w));
    const ItemId hull = w->document()->items().back().id;
    w->select_item(hull);
    QCOMPARE(w->refine_panel()->item(), ItemId{0});
    QVERIFY(!w->action("refine")->isEnabled());
    QVERIFY(!w->refine_panel()->run_button()->isEnabled());
  }
};

int main(int argc, char** argv) {
  views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudioTests");
  TestPanels test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_panels.moc"
