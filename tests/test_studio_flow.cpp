// The studio's one way from action to document to view: actions as operations and QActions
// (no widget found by its text), one undo step per separate edit, the view derived from the
// document (compare and undo, hidden parents and overlays, clipping of highlights, framing, the
// worst-cell marker, one legend, the panel in front), progress of long jobs, per-layer transforms,
// the Hull panel, exports that follow the typed extension, and the smaller defects of the
// studio-flow issue. Each test failed on the studio before that work.
#include <QAction>
#include <QCheckBox>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QWheelEvent>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMenu>
#include <QMenuBar>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QThread>
#include <QTreeView>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRendererCollection.h>
#include <vtkScalarBarActor.h>
#include <vtkRenderer.h>

#include <fstream>
#include <map>
#include <numeric>

#include "core/classify.h"
#include "core/collision/collision.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "core/refine/refine.h"
#include "views/history_chart.h"
#include "studio_support.h"

using namespace amesh;
using namespace amesh::test;
using amesh::app::ItemId;
using amesh::app::MainWindow;
using amesh::app::Panel;

namespace {

const QString kBox = QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh";
const QString kSquare = QString(AMESH_SOURCE_DIR) + "/resources/samples/square-bad-cells.msh";

// Selects exactly these items in the document tree, as a Ctrl+click on each would.
void select_items(MainWindow& w, std::initializer_list<ItemId> ids) {
  auto* selection = w.tree()->selectionModel();
  selection->clearSelection();
  for (ItemId id : ids)
    selection->select(w.document()->index_of(id), QItemSelectionModel::Select | QItemSelectionModel::Rows);
}

ItemId open_and_wait(MainWindow& w, const QString& path) {
  const std::size_t before = w.document()->size();
  w.operations()->open_file(path);
  if (!wait_idle(w) || w.document()->size() != before + 1) return 0;
  return w.document()->items().back().id;
}

// Whether all eight corners of `b` project inside the viewport.
bool inside_view(MainWindow& w, const std::array<double, 6>& b) {
  vtkRenderer* r = w.viewport()->renderer();
  const int* size = r->GetSize();
  for (int corner = 0; corner < 8; ++corner) {
    r->SetWorldPoint(b[(corner & 1) ? 1 : 0], b[(corner & 2) ? 3 : 2], b[(corner & 4) ? 5 : 4], 1.0);
    r->WorldToDisplay();
    double d[3];
    r->GetDisplayPoint(d);
    if (d[0] < -0.5 || d[1] < -0.5 || d[0] > size[0] + 0.5 || d[1] > size[1] + 0.5) return false;
  }
  return true;
}

double camera_distance(MainWindow& w) { return w.viewport()->renderer()->GetActiveCamera()->GetDistance(); }

}  // namespace

class TestStudioFlow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void separate_edits_are_separate_undo_steps() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    QVERIFY(image);
    app::ImagePanel* panel = w->image_panel();
    const int base = w->document()->undo_stack()->count();
    // Three separate drags: 4 -> 11 -> 3.5 -> 21.5 %.
    drag_slider(panel->threshold_slider(), 22);
    drag_slider(panel->threshold_slider(), 7);
    drag_slider(panel->threshold_slider(), 43);
    QCOMPARE(w->document()->find(image)->params.threshold_percent, 21.5);
    QCOMPARE(w->document()->undo_stack()->count(), base + 3);
    // Three separate thinning clicks.
    for (int i = 0; i < 3; ++i) QTest::keyClick(panel->thinning_spin(), Qt::Key_Up);
    QCOMPARE(w->document()->undo_stack()->count(), base + 6);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->find(image)->params.thinning_iterations, panel->thinning_spin()->value());
    for (int i = 0; i < 3; ++i) w->action("undo")->trigger();
    QCOMPARE(w->document()->find(image)->params.threshold_percent, 3.5);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->find(image)->params.threshold_percent, 11.0);
    QCOMPARE(panel->threshold_spin()->value(), 11.0);
  }

  void compare_ends_when_its_item_is_undone() {
    auto w = make_window();
    const ItemId a = open_and_wait(*w, kBox);
    const ItemId b = open_and_wait(*w, kBox);
    QVERIFY(a && b);
    select_items(*w, {a, b});
    QVERIFY(w->action("compare")->isEnabled());
    w->action("compare")->trigger();
    QVERIFY(w->scene()->comparing());
    QVERIFY(w->scene()->drawn(a) && w->scene()->drawn(b));
    // Undo the second open: the comparison ends, nothing of b is drawn anywhere.
    w->action("undo")->trigger();
    QVERIFY(!w->scene()->comparing());
    QVERIFY(!w->scene()->drawn(b));
    QVERIFY(w->scene()->drawn(a));
    QCOMPARE(w->viewport()->render_window()->GetRenderers()->GetNumberOfItems(), 1);
    // Redo: b comes back in the one viewport, both drawn there.
    w->action("redo")->trigger();
    QVERIFY(!w->scene()->comparing());
    QVERIFY(w->scene()->drawn(a) && w->scene()->drawn(b));
    QCOMPARE(w->viewport()->renderer()->GetViewport()[2], 1.0);
  }

  void hidden_parents_hide_children_and_overlays() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    QTRY_VERIFY(w->scene()->overlay_drawn());
    w->operations()->create_image_mesh(image);
    QVERIFY(wait_idle(*w));
    const ItemId mesh = w->document()->items().back().id;
    QCOMPARE(w->document()->find(mesh)->parent, image);
    QVERIFY(w->scene()->drawn(mesh));
    // Unchecking the image in the tree hides its overlay and its mesh.
    w->document()->setData(w->document()->index_of(image), Qt::Unchecked, Qt::CheckStateRole);
    QVERIFY(!w->scene()->overlay_drawn());
    QVERIFY(!w->scene()->drawn(mesh));
    QVERIFY(!w->scene()->mesh_layer(mesh)->pick(w->viewport()->renderer(), w->viewport()->width() / 2,
                                                w->viewport()->height() / 2));
    w->action("undo")->trigger();
    QVERIFY(w->scene()->overlay_drawn());
    QVERIFY(w->scene()->drawn(mesh));
  }

  void highlight_follows_the_clipping_plane() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    app::QualityPanel* q = w->quality_panel();
    q->threshold_spin()->setValue(1.0);
    q->threshold_check()->setChecked(true);  // every cell
    views::MeshLayer* layer = w->scene()->mesh_layer(box);
    const std::size_t all = layer->highlight().size();
    QCOMPARE(all, w->document()->find(box)->mesh->cell_count());
    QCOMPARE(layer->drawn_highlight_count(), all);
    w->action("clip")->setChecked(true);
    const std::size_t clipped = layer->drawn_highlight_count();
    QVERIFY2(clipped > 0 && clipped < all, qPrintable(QString("%1 of %2").arg(clipped).arg(all)));
    // Exactly the cells with a vertex on the kept side of the plane.
    const Mesh& m = *w->document()->find(box)->mesh;
    const auto b = layer->bounds();
    const double plane = b[0] + 0.5 * (b[1] - b[0]);
    std::size_t expected = 0;
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      bool kept = false;
      for (int i = 0; i < 4; ++i)
        kept = kept || m.points[3 * static_cast<std::size_t>(m.cells[4 * c + static_cast<std::size_t>(i)])] <= plane;
      expected += kept;
    }
    QCOMPARE(clipped, expected);
    w->action("clip")->setChecked(false);
    QCOMPARE(layer->drawn_highlight_count(), all);
  }

  void charts_and_panels_follow_the_selection() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    w->select_item(box);
    QCOMPARE(w->current_panel(), Panel::Quality);
    QVERIFY(!w->histogram_chart()->categories().isEmpty());
    // An image: no mesh histogram stays behind, and an empty chart has no axes to label.
    w->select_item(image);
    QCOMPARE(w->current_panel(), Panel::Image);
    QVERIFY(w->histogram_chart()->categories().isEmpty());
    QVERIFY(w->histogram_chart()->chart()->axes().isEmpty());
    QVERIFY(!w->action("export_mesh")->isEnabled());
    QVERIFY(!w->action("remesh")->isEnabled());
    // No ignored layer: no tolerance field.
    QVERIFY(!w->image_panel()->layer_tolerance_spin()->isVisibleTo(w->image_panel()));
    // A tetrahedral mesh selected brings the Quality panel to the front.
    w->select_item(box);
    QCOMPARE(w->current_panel(), Panel::Quality);
    QVERIFY(w->action("export_mesh")->isEnabled());
    // Clicking a class bar checks that class's box alone.
    const auto order = classes_for_dimension(3);
    const int sliver = static_cast<int>(std::find(order.begin(), order.end(), CellClass::Sliver) - order.begin());
    click_chart(w->class_chart(), sliver);
    for (QCheckBox* check : w->quality_panel()->class_checks()) QCOMPARE(check->isChecked(), check->text() == "sliver");
  }

  void one_legend_at_a_time() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    const ItemId square = open_and_wait(*w, kSquare);
    w->action("colour_class")->trigger();
    w->select_item(box);
    QCOMPARE(w->scene()->legend_item(), box);
    int shown = 0;
    for (ItemId id : {box, square}) shown += w->scene()->mesh_layer(id)->legend()->GetVisibility();
    QCOMPARE(shown, 1);
    w->select_item(square);
    QCOMPARE(w->scene()->legend_item(), square);
    QVERIFY(!w->scene()->mesh_layer(box)->legend()->GetVisibility());
  }

  void opened_items_are_framed_and_home_looks_at_2d_from_above() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    const ItemId box = open_and_wait(*w, kBox);
    // The box (a unit cube next to a 320 x 240 image) is framed when it opens, all of it.
    QTest::qWait(50);
    QVERIFY(inside_view(*w, w->scene()->mesh_layer(box)->world_bounds()));
    const auto b = w->scene()->mesh_layer(box)->world_bounds();
    QVERIFY(camera_distance(*w) < 20 * (b[1] - b[0]));
    // Hide the box: Home looks at the image from above.
    w->document()->setData(w->document()->index_of(box), Qt::Unchecked, Qt::CheckStateRole);
    w->action("reset_camera")->trigger();
    double d[3];
    w->viewport()->renderer()->GetActiveCamera()->GetDirectionOfProjection(d);
    QVERIFY2(std::abs(d[2] + 1) < 1e-9, qPrintable(QString("%1 %2 %3").arg(d[0]).arg(d[1]).arg(d[2])));
    QVERIFY(w->scene()->parallel());
    QVERIFY(inside_view(*w, {0, 320, 0, 240, 0, 0}));
    Q_UNUSED(image);
  }

  void worst_cell_is_marked_without_zooming_out() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    const double before = camera_distance(*w);
    w->action("worst")->trigger();
    QVERIFY(w->scene()->marker_shown());
    QVERIFY(camera_distance(*w) <= before + 1e-9);
    const auto worst = static_cast<Index>(w->quality_panel()->summary()->worst_cell);
    QCOMPARE(w->quality_panel()->highlighted(), std::vector<Index>{worst});
    // Closer still, then again: the view does not move away.
    w->viewport()->renderer()->GetActiveCamera()->Dolly(3.0);
    const double close = camera_distance(*w);
    w->action("worst")->trigger();
    QVERIFY(camera_distance(*w) <= close + 1e-9);
    w->quality_panel()->clear_highlight();
    QVERIFY(!w->scene()->marker_shown());
  }

  void jobs_report_progress_and_cancel() {
    auto w = make_window();
    std::vector<double> fractions;
    QStringList stages;
    connect(w->jobs(), &app::JobRunner::progressed, w.get(), [&](const QString& stage, double f) {
      fractions.push_back(f);
      if (!stages.contains(stage)) stages << stage;
      QVERIFY(w->progress_bar()->isVisible());
    });
    QVERIFY(open_and_wait(*w, kBox));
    QVERIFY(!fractions.empty());
    QVERIFY(std::is_sorted(fractions.begin(), fractions.end()));
    QVERIFY2(stages.join('|').contains("reading") && stages.join('|').contains("evaluating"),
             qPrintable(stages.join('|')));
    QVERIFY(fractions.back() > 0.9);
    QVERIFY(!w->progress_bar()->isVisible());
    // A job that polls its progress object stops at Cancel, and its result is not applied.
    bool applied = false;
    w->jobs()->start("spin", [&applied](Progress& p) -> app::JobRunner::Apply {
      for (int i = 0; i < 5000; ++i) {
        p.check();
        p.set(i, 5000);
        QThread::msleep(2);
      }
      return [&applied] { applied = true; };
    });
    QTRY_VERIFY(w->progress_bar()->value() > 0);
    w->cancel_button()->click();
    QVERIFY(wait_idle(*w, 3000));
    QVERIFY(!applied);
    // Intermediate results reach the GUI thread while the job runs.
    QStringList labels;
    connect(w->jobs(), &app::JobRunner::intermediate, w.get(),
            [&labels](const QString& label, std::shared_ptr<const Mesh> mesh) {
              if (mesh && mesh->cell_count() == 1) labels << label;
            });
    w->jobs()->start("passes", [](Progress& p) -> app::JobRunner::Apply {
      for (int pass = 1; pass <= 3; ++pass) {
        p.publish("pass " + std::to_string(pass), std::make_shared<const Mesh>(test::regular_tetrahedron()));
        QThread::msleep(20);
      }
      return {};
    });
    QVERIFY(wait_idle(*w));
    QCOMPARE(labels, (QStringList{"pass 1", "pass 2", "pass 3"}));
  }

  // Previews ask for the latest state: a running job is cancelled, only the newest of the
  // requests made meanwhile starts (built from the state when it starts), idle comes once.
  void latest_request_wins() {
    app::JobRunner jobs;
    int idles = 0;
    connect(&jobs, &app::JobRunner::idle, &jobs, [&idles] { ++idles; });
    std::vector<int> applied, made;
    int state = 0;
    auto request = [&] {
      jobs.request_latest("preview", [&]() -> app::JobRunner::Work {
        const int seen = state;
        made.push_back(seen);
        return [&applied, seen](Progress& p) -> app::JobRunner::Apply {
          for (int i = 0; i < 500; ++i) {
            p.check();
            QThread::msleep(2);
          }
          return [&applied, seen] { applied.push_back(seen); };
        };
      });
    };
    request();  // starts at once, with state 0
    for (state = 1; state <= 3; ++state) request();
    state = 7;  // the pending request is built when it starts
    QTRY_COMPARE_WITH_TIMEOUT(idles, 1, 10000);
    QCOMPARE(made, (std::vector<int>{0, 7}));
    QCOMPARE(applied, (std::vector<int>{7}));
    // An empty job means nothing to do; cancel drops a pending request.
    jobs.request_latest("nothing", [] { return app::JobRunner::Work{}; });
    QVERIFY(!jobs.busy());
    request();
    request();
    jobs.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(idles, 2, 10000);
    QCOMPARE(made.size(), std::size_t{3});
    QCOMPARE(applied.size(), std::size_t{1});
  }

  void layers_move_without_a_new_mesh() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    const auto before = w->scene()->mesh_layer(box)->world_bounds();
    const auto mesh = w->document()->find(box)->mesh;
    w->operations()->set_transform(box, Transform::translation(2, 0, 0));
    const auto after = w->scene()->mesh_layer(box)->world_bounds();
    QCOMPARE(after[0], before[0] + 2);
    QCOMPARE(w->document()->find(box)->mesh, mesh);  // the same mesh
    QCOMPARE(w->scene()->mesh_layer(box)->cell_centre(0)[0], cell_barycentre(*mesh, 0)[0] + 2);
    // Rotation about the centre keeps the centre.
    w->operations()->set_transform(
        box, Transform::rotation(90, {0, 0, 1}, {0.5 + 2, 0.5, 0.5}) * Transform::translation(2, 0, 0));
    const auto turned = w->scene()->mesh_layer(box)->world_bounds();
    QVERIFY(std::abs((turned[0] + turned[1]) / 2 - (after[0] + after[1]) / 2) < 1e-9);
    w->action("undo")->trigger();
    w->action("undo")->trigger();
    QCOMPARE(w->scene()->mesh_layer(box)->world_bounds(), before);
  }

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

  void export_follows_the_typed_extension() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId square = open_and_wait(*w, kSquare);
    w->operations()->rename(square, "tux-large_garrett_cc0.png mesh (21 %)");
    QCOMPARE(app::file_name_for(w->document()->find(square)->name), QString("tux-large_garrett_cc0_mesh_21"));
    w->select_item(square);
    QString vtu_filter;
    for (const auto& f : io::mesh_formats())
      if (f.format == io::MeshFormat::Vtu)
        vtu_filter =
            QStringLiteral("%1 (*%2)")
                .arg(QString::fromUtf8(f.description.data(), int(f.description.size())), QString(f.extension.data()));
    const QString out = QString::fromStdString(dir.file("out.msh"));
    answer_file_dialog(out, vtu_filter);
    w->action("export_mesh")->trigger();
    QTest::qWait(200);
    std::ifstream f(out.toStdString());
    std::string first;
    std::getline(f, first);
    QCOMPARE(QString::fromStdString(first), QString("$MeshFormat"));
    QCOMPARE(io::read_mesh(out.toStdString()).cell_count(), w->document()->find(square)->mesh->cell_count());
    // An unknown extension is refused with a reason.
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, app::export_target("x.xyz", io::MeshFormat::Vtu));
    QCOMPARE(app::export_target("x", io::MeshFormat::Off).path, QString("x.off"));
    QCOMPARE(app::export_target("x.msh", io::MeshFormat::Msh22).format, io::MeshFormat::Msh22);
    QCOMPARE(app::export_target("x.msh", io::MeshFormat::Vtu).format, io::format_for_path("x.msh"));
  }

  void window_details() {
    auto w = make_window();
    // The docks are listed in the View menu.
    for (QDockWidget* dock : w->findChildren<QDockWidget*>()) {
      bool listed = false;
      for (QMenu* menu : w->menuBar()->findChildren<QMenu*>())
        for (QAction* a : menu->actions()) listed = listed || a == dock->toggleViewAction();
      QVERIFY2(listed, qPrintable(dock->windowTitle()));
    }
    // Quitting with Help > Usage open closes the usage window too.
    w->action("usage")->trigger();
    QVERIFY(w->usage_window() && w->usage_window()->isVisible());
    QPointer<QDialog> usage = w->usage_window();
    w->close();
    QVERIFY(!usage || !usage->isVisible());
  }

  void quitting_asks_about_results_not_exported() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->operations()->extract_hull(box);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->operations()->unsaved_items().size(), std::size_t{1});
    bool asked = false;
    when_dialog<QMessageBox>([&asked](QMessageBox* question) {
      asked = true;
      question->button(QMessageBox::Cancel)->click();
    });
    QVERIFY(!w->close());
    QVERIFY(asked);
    QVERIFY(w->isVisible());
    // Once exported, nothing is lost.
    w->operations()->export_mesh(w->document()->items()[1].id,
                                 {QString::fromStdString(dir.file("hull.off")), io::MeshFormat::Off});
    QVERIFY(w->operations()->unsaved_items().empty());
    QVERIFY(w->close());
  }

  void comparison_labels_and_shares() {
    auto w = make_window();
    const ItemId a = open_and_wait(*w, kBox);
    const ItemId b = open_and_wait(*w, kSquare);
    select_items(*w, {a, b});
    w->action("compare")->trigger();
    QVERIFY(w->scene()->comparing());
    w->quality_panel()->set_shares(true);
    const auto& series = w->histogram_chart()->series_data();
    QCOMPARE(series.size(), std::size_t{3});  // a, its highlighted cells (none), b
    for (std::size_t k : {std::size_t{0}, std::size_t{2}})
      QVERIFY(std::abs(std::accumulate(series[k].values.begin(), series[k].values.end(), 0.0) - 100.0) < 1e-6);
    QCOMPARE(std::accumulate(series[1].values.begin(), series[1].values.end(), 0.0), 0.0);
  }

  void studio_help_and_version_need_no_display() {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    env.remove("WAYLAND_DISPLAY");
    env.remove("QT_QPA_PLATFORM");
    p.setProcessEnvironment(env);
    const QString studio = AMESH_STUDIO_BINARY;
    for (const char* flag : {"--help", "--version"}) {
      p.start(studio, {flag});
      QVERIFY(p.waitForFinished(20000));
      QCOMPARE(p.exitCode(), 0);
      const QString out = p.readAllStandardOutput();
      QVERIFY2(out.contains("amesh-studio") || out.contains("--create-mesh"), qPrintable(out));
    }
  }

  // The Collision panel as a user drives it: two meshes selected, Mesh > Collision Preview, a
  // path typed in, the timeline dragged, Play, a chart bar clicked, the collision-free mesh
  // created and undone; the animation never edits the document; the preview ends when B leaves.
  // A window destroyed while the Collision panel shows a preview (as a test or a script does): the
  // panel's hide event used to redraw the scene from the already destroyed document.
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
    QVERIFY(w->scene()->stand_in_layer());
    QCOMPARE(&w->scene()->stand_in_layer()->mesh(), panel->iteration_mesh(1).get());
    QVERIFY(w->scene()->stand_in_layer()->visible());
    QVERIFY(!w->scene()->mesh_layer(made.id)->visible());
    QVERIFY(!w->scene()->mesh_layer(box)->visible());
    // Iteration 0 is the input itself.
    panel->show_iteration(0);
    QVERIFY(!w->scene()->stand_in_layer());
    QVERIFY(w->scene()->drawn(box));
    // Undo: the result goes.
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

  void wheel_over_a_panel_scrolls_it() {
    // A focused combo box does not take the wheel (it keeps the focus after a choice: scrolling
    // the panel on changed the boundary policy); the wheel goes to the panel's scroll bar.
    auto w = make_window();
    w->show();
    w->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    w->show_panel(app::Panel::Refine);
    QComboBox* combo = nullptr;
    for (QComboBox* c : w->refine_panel()->findChildren<QComboBox*>())
      if (c->count() == 3 && c->itemText(0) == "keep") combo = c;
    QVERIFY(combo);
    combo->setCurrentIndex(2);
    combo->setFocus();
    QTRY_VERIFY(combo->hasFocus());
    const QPointF at(combo->width() / 2.0, combo->height() / 2.0);
    QWheelEvent wheel(at, combo->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(combo, &wheel);
    QCOMPARE(combo->currentIndex(), 2);
  }

  void no_two_actions_share_a_shortcut() {
    auto w = make_window();
    std::map<QString, QString> seen;
    for (QAction* a : w->findChildren<QAction*>()) {
      for (const QKeySequence& k : a->shortcuts()) {
        const QString key = k.toString();
        QVERIFY2(!seen.count(key) || seen[key] == a->text(), qPrintable(key + ": " + seen[key] + " and " + a->text()));
        seen[key] = a->text();
      }
    }
    QVERIFY(seen.size() > 20);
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
  TestStudioFlow test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_studio_flow.moc"
