// The studio driven through its real widgets under Xvfb: File actions with their dialogs, the
// threshold slider, Create mesh, undo/redo, Export Mesh As, the linked charts, picking, errors and
// cancellation.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QSpinBox>
#include <fstream>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QScreen>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QStandardPaths>
#include <QSettings>
#include <QTableWidget>
#include <QTimer>
#include <QTreeView>

#include <functional>
#include <numeric>

#include <QChart>

#include "app/main_window.h"
#include "core/classify.h"
#include "core/evaluation.h"
#include "core/geometry.h"
#include "core/image/image.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "studio_support.h"

using namespace amesh;
using amesh::app::ItemKind;
using amesh::app::MainWindow;
using namespace amesh::test;

class TestStudio : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void threshold_slider_matches_the_cli() {
    test::TempDir dir;
    const QString picture = sample_picture(dir);
    auto w = make_window();
    open_through_menu(*w, "open_image", picture);
    QCOMPARE(w->document()->size(), std::size_t{1});
    QCOMPARE(w->document()->items()[0].kind, ItemKind::Image);
    app::ImagePanel* panel = w->image_panel();
    QCOMPARE(panel->threshold_spin()->value(), 4.0);
    // One drag of the slider's handle with the mouse, from 4 % to 8 %.
    drag_slider(panel->threshold_slider(), 16);  // 0.5 % per step
    QCOMPARE(panel->threshold_spin()->value(), 8.0);
    QCOMPARE(w->document()->items()[0].params.threshold_percent, 8.0);
    QProcess cli;
    cli.start(AMESH_BINARY,
              {"image", picture, "-o", QString::fromStdString(dir.file("cli.vtu")), "--threshold", "8", "--json"});
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitCode(), 0);
    const QJsonObject report = QJsonDocument::fromJson(cli.readAllStandardOutput()).object();
    const auto expected = static_cast<std::size_t>(report["important_before_thinning"].toInteger());
    QVERIFY(expected > 0);
    // The overlay follows after the queued events (only the latest value is computed).
    QTRY_COMPARE(panel->important_count(), expected);
    QVERIFY(panel->important_label()->text().contains(
        QLocale(QLocale::English).toString(static_cast<qulonglong>(expected))));
    QTRY_COMPARE(w->scene()->overlay_count(), panel->thinned_count());
    QVERIFY(w->scene()->overlay_drawn());
    // The slider drag is one undo step.
    w->action("undo")->trigger();
    QCOMPARE(panel->threshold_spin()->value(), 4.0);
    QCOMPARE(w->document()->items()[0].params.threshold_percent, 4.0);
    w->action("redo")->trigger();
    QCOMPARE(panel->threshold_spin()->value(), 8.0);
  }

  void error_strategy_panel_matches_the_cli() {
    test::TempDir dir;
    const QString picture = sample_picture(dir);
    auto w = make_window();
    open_through_menu(*w, "open_image", picture);
    app::ImagePanel* panel = w->image_panel();
    // The strategy and the budget chosen with the keyboard, as a user would.
    panel->strategy_combo()->setFocus();
    QTest::keyClick(panel->strategy_combo(), Qt::Key_Down);
    QCOMPARE(w->document()->items()[0].params.strategy, image::Strategy::Error);
    QVERIFY(panel->budget_spin()->isVisible());
    QVERIFY(!panel->threshold_slider()->isVisible());
    // The picture's outline needs 588 vertices: the spin box starts there.
    QTRY_COMPARE(panel->budget_spin()->minimum(), 588);
    panel->budget_spin()->setFocus();
    panel->budget_spin()->selectAll();
    QTest::keyClicks(panel->budget_spin(), "1500");
    QTest::keyClick(panel->budget_spin(), Qt::Key_Enter);
    QTRY_COMPARE(w->document()->items()[0].params.vertices, std::size_t{1500});
    QTRY_COMPARE(panel->important_count(), std::size_t{1500});
    QTRY_VERIFY(panel->preview_report() && panel->preview_report()->vertices == 1500);
    QCOMPARE(panel->preview_report()->colours, image::VertexColours::Fitted);
    const double preview_psnr = panel->preview_report()->fidelity.psnr_db;
    QTest::mouseClick(panel->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{2});
    const app::Item& made = w->document()->items()[1];
    QVERIFY(made.name.contains("1500 vertices"));
    // The same mesh as the CLI's.
    const QString cli_out = QString::fromStdString(dir.file("cli.vtu"));
    QProcess cli;
    cli.start(AMESH_BINARY, {"image", picture, "-o", cli_out, "--strategy", "error", "--vertices", "1500", "--json"});
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitCode(), 0);
    // The preview showed exactly the mesh the CLI makes (its fidelity to the last digit).
    QCOMPARE(QJsonDocument::fromJson(cli.readAllStandardOutput()).object()["psnr_db"].toDouble(), preview_psnr);
    const Mesh from_cli = io::read_mesh(cli_out.toStdString());
    QVERIFY(from_cli.points == made.mesh->points);
    QVERIFY(from_cli.cells == made.mesh->cells);
    // Rate-distortion curves in the background; clicking a point of the error curve takes its budget.
    QTest::mouseClick(panel->curves_button(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!panel->curve_jobs()->busy() && !panel->rate_chart()->curve(1).empty(), 60000);
    views::RateChart* chart = panel->rate_chart();
    QCOMPARE(chart->curve(0).size(), std::size_t{10});
    QVERIFY(chart->curve(1).size() >= 3);
    QVERIFY(chart->has_current());
    // The mark says its numbers: the panel's report.
    QVERIFY2(
        chart->current_label().contains(QString::number(panel->preview_report()->fidelity.psnr_db, 'f', 2) + " dB"),
        qPrintable(chart->current_label()));
    // At about the threshold method's vertex count at 4 %, the error-driven curve lies higher.
    const views::RatePoint& t4 = chart->curve(0)[3];
    double best_error = 0;
    for (const views::RatePoint& p : chart->curve(1))
      if (p.vertices <= t4.vertices) best_error = std::max(best_error, p.psnr_db);
    QVERIFY2(best_error > t4.psnr_db, qPrintable(QString::number(best_error) + " vs " + QString::number(t4.psnr_db)));
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    chart->show();
    const views::RatePoint chosen = chart->curve(1)[1];
    QCOMPARE(chart->point_at(chart->position_of(1, 1)), std::make_pair(1, 1));
    QTest::mouseClick(chart->viewport(), Qt::LeftButton, {}, chart->position_of(1, 1));
    QTRY_COMPARE(w->document()->items()[0].params.vertices, static_cast<std::size_t>(chosen.vertices));
    QCOMPARE(panel->budget_spin()->value(), static_cast<int>(chosen.vertices));
    // A PSNR target: the preview reaches it.
    panel->target_combo()->setFocus();
    QTest::keyClick(panel->target_combo(), Qt::Key_Down);
    QTRY_COMPARE(w->document()->items()[0].params.vertices, std::size_t{0});
    QCOMPARE(w->document()->items()[0].params.psnr_db, panel->psnr_spin()->value());
    QTRY_VERIFY_WITH_TIMEOUT(panel->preview_report() && panel->preview_report()->psnr_target > 0, 30000);
    QVERIFY(panel->preview_report()->fidelity.psnr_db >= panel->psnr_spin()->value());
    // Undo walks back through the target, the budget and the strategy.
    w->action("undo")->trigger();
    QCOMPARE(w->document()->items()[0].params.vertices, static_cast<std::size_t>(chosen.vertices));
    // A minimum angle: the pixels are chosen on the quality mesh; the spin box starts at the
    // boundary's quality mesh, the budget holds the Steiner points, the preview is the CLI's mesh.
    panel->min_angle_spin()->setFocus();
    panel->min_angle_spin()->selectAll();
    QTest::keyClicks(panel->min_angle_spin(), "20");
    QTest::keyClick(panel->min_angle_spin(), Qt::Key_Enter);
    QTRY_COMPARE(w->document()->items()[0].params.remesh.min_angle, 20.0);
    const image::ImageMeshParams bounded = w->document()->items()[0].params;
    image::ImagePipeline pipeline(io::read_image(picture.toStdString()));
    QTRY_COMPARE(static_cast<std::size_t>(panel->budget_spin()->minimum()), pipeline.smallest_budget(bounded));
    QTRY_VERIFY_WITH_TIMEOUT(panel->preview_report() && panel->preview_report()->quality_insertion, 30000);
    QVERIFY(panel->preview_report()->vertices <= bounded.vertices);
    QVERIFY(panel->preview_report()->min_angle >= 20.0 - 1e-9);
    QCOMPARE(panel->preview_report()->fidelity.psnr_db,
             image::mesh_image(pipeline.image(), bounded).report.fidelity.psnr_db);
    // The overlay's dots are the preview's vertices (moved off the pixels, Steiner points too).
    QTRY_COMPARE(w->scene()->overlay_count(), panel->preview_report()->vertices);
  }

  void create_mesh_undo_redo_and_export() {
    test::TempDir dir;
    const QString picture = sample_picture(dir);
    auto w = make_window();
    open_through_menu(*w, "open_image", picture);
    QTest::mouseClick(w->image_panel()->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{2});
    const app::Item mesh_item = w->document()->items()[1];
    QCOMPARE(mesh_item.kind, ItemKind::Mesh);
    QCOMPARE(mesh_item.parent, w->document()->items()[0].id);
    QVERIFY(mesh_item.mesh->cell_count() > 100);
    QVERIFY(mesh_item.mesh->find_vertex_attribute("color"));
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    w->action("redo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{2});
    // Export through the menu and read it back.
    w->select_item(w->document()->items()[1].id);
    const QString out = QString::fromStdString(dir.file("exported.vtu"));
    QString filter;
    for (const auto& f : io::mesh_formats())
      if (f.format == io::MeshFormat::Vtu)
        filter = QStringLiteral("%1 (*%2)")
                     .arg(QString::fromUtf8(f.description.data(), static_cast<int>(f.description.size())),
                          QString(f.extension.data()));
    answer_file_dialog(out, filter);
    w->action("export_mesh")->trigger();
    QTest::qWait(200);
    QVERIFY2(QFileInfo::exists(out), qPrintable(w->last_error()));
    const Mesh back = io::read_mesh(out.toStdString());
    const Mesh& original = *w->document()->items()[1].mesh;
    QCOMPARE(back.cells, original.cells);
    QCOMPARE(back.points.size(), original.points.size());
    for (std::size_t i = 0; i < back.points.size(); ++i) QCOMPARE(back.points[i], original.points[i]);
    QVERIFY(back.find_vertex_attribute("color"));
    QCOMPARE(back.find_vertex_attribute("color")->values, original.find_vertex_attribute("color")->values);
  }

  // Save Screenshot writes what the screen shows, also where highlighted cells leave the rest of
  // the mesh translucent (the framebuffer's alpha below 1 made the saved file lighter).
  void saved_screenshot_equals_the_screen() {
    auto w = make_window();
    const QString sample = QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh";
    open_through_menu(*w, "open_mesh", sample);
    drag_chart(w->histogram_chart(), 8, 12);  // highlighted cells: the others are drawn faded
    QVERIFY(!w->quality_panel()->highlighted().empty());
    for (int k = 0; k < 5; ++k) QTest::qWait(100);
    test::TempDir dir;
    const QString path = QString::fromStdString(dir.file("shot.png"));
    w->save_screenshot(path);
    const QImage saved = QImage(path).convertToFormat(QImage::Format_RGB32);
    const QImage screen =
        QGuiApplication::primaryScreen()->grabWindow(w->winId()).toImage().convertToFormat(QImage::Format_RGB32);
    QCOMPARE(saved.size(), screen.size());
    std::int64_t differing = 0;
    for (int y = 0; y < saved.height(); ++y)
      for (int x = 0; x < saved.width(); ++x) {
        const QRgb a = saved.pixel(x, y), b = screen.pixel(x, y);
        if (std::abs(qRed(a) - qRed(b)) > 2 || std::abs(qGreen(a) - qGreen(b)) > 2 || std::abs(qBlue(a) - qBlue(b)) > 2)
          ++differing;
      }
    QVERIFY2(differing == 0, qPrintable(QString("%1 pixels differ").arg(differing)));
  }

  // Issue 27: the legend shows its colour bar on the screen (a light panel behind it was drawn
  // over the bar in the on-screen window and left a white box; offscreen renders did not show it).
  void legend_bar_is_on_the_screen() {
    auto w = make_window();
    open_through_menu(*w, "open_mesh", QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh");
    w->action("colour_quality")->trigger();
    for (int k = 0; k < 5; ++k) QTest::qWait(100);
    views::VtkViewport* view = w->viewport();
    const QImage screen = QGuiApplication::primaryScreen()
                              ->grabWindow(w->winId())
                              .toImage()
                              .convertToFormat(QImage::Format_RGB32)
                              .copy(QRect(view->mapTo(w.get(), QPoint(0, 0)), view->size()));
    int red = 0, green = 0;
    for (int y = 0; y < screen.height(); ++y)
      for (int x = static_cast<int>(0.85 * screen.width()); x < screen.width(); ++x) {
        const QRgb p = screen.pixel(x, y);
        red += qRed(p) > 200 && qGreen(p) < 80 && qBlue(p) < 80;
        green += qGreen(p) > 200 && qRed(p) < 80 && qBlue(p) < 80;
      }
    QVERIFY2(red > 20 && green > 20, qPrintable(QString("legend bar: %1 red, %2 green pixels").arg(red).arg(green)));
  }

  void histogram_counts_range_selection_classes_and_picking() {
    auto w = make_window();
    const QString sample = QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh";
    open_through_menu(*w, "open_mesh", sample);
    QCOMPARE(w->document()->size(), std::size_t{1});
    const Mesh& mesh = *w->document()->items()[0].mesh;
    const std::vector<double> shape = cell_quality(mesh, QualityMeasure::Shape);
    const QualitySummary core = quality_summary(shape, QualityMeasure::Shape, {20, std::nullopt, std::nullopt});
    views::BarChart* hist = w->histogram_chart();
    QCOMPARE(hist->categories().size(), 20);
    for (std::size_t k = 0; k < core.histogram.counts.size(); ++k)
      QCOMPARE(hist->series_data()[0].values[k], static_cast<double>(core.histogram.counts[k]));
    QCOMPARE(w->quality_panel()->summary()->worst_cell, core.worst_cell);
    // Drag across bins 8..12: exactly the cells in those bins light up.
    drag_chart(hist, 8, 12);
    std::int64_t expected = 0;
    for (int k = 8; k <= 12; ++k) expected += core.histogram.counts[static_cast<std::size_t>(k)];
    QCOMPARE(static_cast<std::int64_t>(w->quality_panel()->highlighted().size()), expected);
    for (Index c : w->quality_panel()->highlighted()) {
      const auto bin = core.histogram.bin_of(shape[static_cast<std::size_t>(c)]);
      QVERIFY(bin >= 8 && bin <= 12);
    }
    QCOMPARE(hist->selected(), (std::set<int>{8, 9, 10, 11, 12}));
    QCOMPARE(w->scene()->mesh_layer(w->document()->items()[0].id)->highlight().size(),
             static_cast<std::size_t>(expected));
    // A class bar: that class, at the panel's minimum degree.
    const Classification classes = classify_cells(mesh);
    const auto order = classes_for_dimension(3);
    const int sliver = static_cast<int>(std::find(order.begin(), order.end(), CellClass::Sliver) - order.begin());
    click_chart(w->class_chart(), sliver);
    QCOMPARE(w->quality_panel()->highlighted(),
             filter_cells(classes, {CellClass::Sliver}, w->quality_panel()->min_degree_spin()->value()));
    const auto counts = class_counts(classes);
    for (std::size_t k = 0; k < counts.size(); ++k)
      QCOMPARE(w->class_chart()->series_data()[0].values[k], static_cast<double>(counts[k].count));
    // Picking a cell in the middle of the view selects it and its histogram bar.
    w->scene()->reset_camera();
    QTest::qWait(100);
    views::VtkViewport* view = w->viewport();
    const QPoint centre(view->width() / 2, view->height() / 2);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre);
    QTest::qWait(100);
    QCOMPARE(w->quality_panel()->highlighted().size(), std::size_t{1});
    const Index picked = w->quality_panel()->highlighted()[0];
    // (Issue 27: its bar is not selected, which would paint the whole bin in the highlight's colour;
    // the "highlighted" series holds the one cell, in its bin.)
    QVERIFY(hist->selected().empty());
    const int picked_bin = static_cast<int>(core.histogram.bin_of(shape[static_cast<std::size_t>(picked)]));
    const std::vector<double>& marked = hist->series_data()[1].values;
    for (std::size_t k = 0; k < marked.size(); ++k) QCOMPARE(marked[k], static_cast<int>(k) == picked_bin ? 1.0 : 0.0);
    QVERIFY(
        w->quality_panel()->describe(w->document()->items()[0].id, picked).contains(QString("cell %1").arg(picked)));
    // Go to worst cell selects the worst cell.
    QTest::mouseClick(w->quality_panel()->worst_button(), Qt::LeftButton);
    QCOMPARE(w->quality_panel()->highlighted(), std::vector<Index>{static_cast<Index>(core.worst_cell)});
    // The threshold highlight.
    w->quality_panel()->threshold_spin()->setValue(0.3);
    w->quality_panel()->threshold_check()->setChecked(true);
    std::size_t below = 0;
    for (double v : shape) below += v <= 0.3;
    QCOMPARE(w->quality_panel()->highlighted().size(), below);
    // Another measure brings its own threshold (degrees for the angles) and highlights by it.
    QComboBox* measure = w->quality_panel()->measure_combo();
    measure->setCurrentIndex(measure->findData(static_cast<int>(QualityMeasure::MinAngle)));
    QCOMPARE(w->quality_panel()->threshold_spin()->value(), 30.0);
    QCOMPARE(w->quality_panel()->threshold_spin()->suffix(), QString("°"));
    const std::vector<double> angles = cell_quality(*w->document()->items()[0].mesh, QualityMeasure::MinAngle);
    QCOMPARE(w->quality_panel()->highlighted().size(),
             static_cast<std::size_t>(std::count_if(angles.begin(), angles.end(), [](double a) { return a <= 30.0; })));
    measure->setCurrentIndex(measure->findData(static_cast<int>(QualityMeasure::Shape)));
    QCOMPARE(w->quality_panel()->threshold_spin()->value(), 0.3);
    QVERIFY(w->quality_panel()->threshold_spin()->suffix().isEmpty());
    // The chart's exports: the table is the chart's counts; a failed export says why and keeps
    // the old file.
    test::TempDir dir;
    const QString csv = QString::fromStdString(dir.file("hist.csv"));
    hist->save_csv(csv);
    hist->save_png(QString::fromStdString(dir.file("hist.png")));
    hist->save_svg(QString::fromStdString(dir.file("hist.svg")));
    QFile table(csv);
    QVERIFY(table.open(QIODevice::ReadOnly));
    QCOMPARE(QString::fromUtf8(table.readAll()), hist->csv());
    QVERIFY(QImage(QString::fromStdString(dir.file("hist.png"))).width() > 100);
    QVERIFY(QFileInfo(QString::fromStdString(dir.file("hist.svg"))).size() > 1000);
    try {
      hist->save_csv(QString::fromStdString(dir.file("missing/hist.csv")));
      QFAIL("an export into a missing folder succeeded");
    } catch (const FileError& e) {
      QVERIFY2(QString(e.what()).contains("does not exist"), e.what());
    }
  }

  void corrupt_file_shows_an_error_and_keeps_the_document() {
    test::TempDir dir;
    auto w = make_window();
    open_through_menu(*w, "open_image", sample_picture(dir));
    QCOMPARE(w->document()->size(), std::size_t{1});
    const std::string corrupt = dir.file("corrupt.png");
    {
      std::ofstream f(corrupt, std::ios::binary);
      f << "\x89PNG\r\n\x1a\n" << std::string(64, 'x');
    }
    open_through_menu(*w, "open_image", QString::fromStdString(corrupt));
    QCOMPARE(w->document()->size(), std::size_t{1});
    QMessageBox* box = visible_message_box();
    QVERIFY(box);
    QVERIFY2(box->text().contains("corrupt.png"), qPrintable(box->text()));
    box->close();
    // A mesh file with a bad line: the message names the file and line.
    const std::string bad = dir.file("bad.off");
    {
      std::ofstream f(bad);
      f << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 zero\n3 0 1 2\n";
    }
    open_through_menu(*w, "open_mesh", QString::fromStdString(bad));
    QCOMPARE(w->document()->size(), std::size_t{1});
    box = visible_message_box();
    QVERIFY(box);
    QVERIFY2(box->text().contains("bad.off") && box->text().contains("5"), qPrintable(box->text()));
    box->close();
  }

  // Issue 31 in the studio: the Remesh dialog offers each engine's own settings and disables the
  // bounds it does not take; Mesh > Compare Engines meshes with each ticked engine, adds the meshes
  // under the input in one undo step (one shown, the others hidden) and shows the table, whose rows
  // select their meshes.
  void remesh_dialog_and_engine_comparison() {
    AMESH_REQUIRE_SHARED_DATA();
    QSettings().remove("remesh");  // (the dialog starts from the last choice)
    auto w = make_window();
    open_through_menu(*w, "open_mesh", QString::fromStdString(test::shared_file("meshes/surface/elephant.off")));
    const app::ItemId input = w->document()->items()[0].id;
    w->select_item(input);
    bool checked = false;
    when_dialog<QDialog>([&checked](QDialog* d) {
      d->findChild<QComboBox*>("engine")->setCurrentText("netgen");
      checked = !d->findChild<QDoubleSpinBox*>("radius_edge")->isEnabled() &&
                !d->findChild<QDoubleSpinBox*>("min_dihedral")->isEnabled() &&
                d->findChild<QLabel*>("guarantees")->text().contains("Keeps the surface triangles") &&
                !d->findChild<QDoubleSpinBox*>("option_optsteps")->isEnabled();
      d->findChild<QDoubleSpinBox*>("max_volume")->setValue(0);
      d->findChild<QCheckBox*>("use_optsteps")->setChecked(true);
      d->findChild<QDoubleSpinBox*>("option_optsteps")->setValue(5);
      d->accept();
    });
    w->action("remesh")->trigger();
    QVERIFY(wait_idle(*w));
    QVERIFY(checked);
    QCOMPARE(w->document()->size(), std::size_t{2});
    QVERIFY2(w->document()->items()[1].source.contains("optsteps_3d = 5"),
             qPrintable(w->document()->items()[1].source));
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    // The comparison: tetgen and gmsh, a radius-edge bound that gmsh does not take.
    w->select_item(input);
    when_dialog<QDialog>([](QDialog* d) {
      for (const char* off : {"engine_cgal3d", "engine_netgen"}) d->findChild<QCheckBox*>(off)->setChecked(false);
      d->findChild<QDoubleSpinBox*>("radius_edge")->setValue(2);
      d->accept();
    });
    w->action("compare_engines")->trigger();
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{2});  // gmsh refused: only tetgen's mesh
    QTRY_VERIFY(w->findChild<QDialog*>("engine_table_window"));
    auto* table = w->findChild<QDialog*>("engine_table_window")->findChild<QTableWidget*>("engine_table");
    QCOMPARE(table->rowCount(), 2);
    QCOMPARE(table->item(0, 0)->text(), QString("tetgen"));
    QVERIFY(table->item(1, 9)->text().contains("refused: engine gmsh cannot bound the radius-edge ratio"));
    w->findChild<QDialog*>("engine_table_window")->close();
    QTest::qWait(50);
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    // Both meshed: two items under the input, one shown over the hidden input, one undo step.
    w->select_item(input);
    when_dialog<QDialog>([](QDialog* d) {
      for (const char* off : {"engine_cgal3d", "engine_netgen"}) d->findChild<QCheckBox*>(off)->setChecked(false);
      d->findChild<QDoubleSpinBox*>("radius_edge")->setValue(0);
      d->accept();
    });
    const int steps = w->document()->undo_stack()->index();
    w->action("compare_engines")->trigger();
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{3});
    QCOMPARE(w->document()->undo_stack()->index(), steps + 1);
    const auto& items = w->document()->items();
    QVERIFY(!items[0].visible && items[1].visible && !items[2].visible);
    QVERIFY(items[1].name.contains("tetgen") && items[2].name.contains("gmsh"));
    QTRY_VERIFY(w->findChild<QDialog*>("engine_table_window"));
    table = w->findChild<QDialog*>("engine_table_window")->findChild<QTableWidget*>("engine_table");
    QCOMPARE(table->item(1, 1)->text().toULongLong(), static_cast<qulonglong>(items[2].mesh->cell_count()));
    QVERIFY(table->item(1, 8)->text().endsWith("MB"));
    const app::ItemId gmsh_item = items[2].id;
    emit table->cellClicked(1, 0);
    QCOMPARE(w->selected_item(), gmsh_item);
    w->findChild<QDialog*>("engine_table_window")->close();
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{1});
    QVERIFY(w->document()->items()[0].visible);
    QSettings().remove("remesh");
  }

  // A triangle mesh in the plane: Remesh offers the 2D engines with 2D bounds (an area, an angle
  // only where the engine takes one) and adds the remeshed domain, its area and regions kept.
  void remesh_dialog_on_a_plane_mesh() {
    QSettings().remove("remesh2d");
    test::TempDir dir;
    const std::string path = dir.file("plane.vtu");
    Mesh plane;
    plane.dimension = 2;
    plane.cell_dimension = 2;
    plane.points = {0, 0, 2, 0, 2, 1, 0, 1, 1, 0, 1, 1};
    plane.cells = {0, 4, 5, 0, 5, 3, 4, 1, 2, 4, 2, 5};
    plane.regions = {3, 3, 7, 7};
    io::write_mesh(plane, path);
    auto w = make_window();
    open_through_menu(*w, "open_mesh", QString::fromStdString(path));
    QCOMPARE(w->document()->size(), std::size_t{1});
    w->select_item(w->document()->items()[0].id);
    QVERIFY(w->action("remesh")->isEnabled());
    QStringList engines;
    bool angle_off = false, labelled = false;
    when_dialog<QDialog>([&](QDialog* d) {
      auto* engine = d->findChild<QComboBox*>("engine");
      for (int k = 0; k < engine->count(); ++k) engines << engine->itemText(k);
      engine->setCurrentText("gmsh2d");
      angle_off = !d->findChild<QDoubleSpinBox*>("min_dihedral")->isEnabled() &&
                  !d->findChild<QDoubleSpinBox*>("radius_edge")->isVisible();
      for (QLabel* label : d->findChildren<QLabel*>()) labelled |= label->text() == "Maximum area";
      d->findChild<QDoubleSpinBox*>("max_volume")->setValue(0.01);
      d->accept();
    });
    w->action("remesh")->trigger();
    QVERIFY(wait_idle(*w));
    QCOMPARE(engines, QStringList({"cgal2d", "netgen2d", "gmsh2d"}));
    QVERIFY(angle_off);
    QVERIFY(labelled);
    QCOMPARE(w->document()->size(), std::size_t{2});
    const Mesh& made = *w->document()->items()[1].mesh;
    QVERIFY(made.cell_count() > 100);
    std::map<Index, double> areas;
    for (std::size_t c = 0; c < made.cell_count(); ++c) areas[made.regions[c]] += cell_measure(made, c);
    QCOMPARE(areas.size(), std::size_t{2});
    QVERIFY(std::abs(areas[3] - 1.0) < 1e-9 && std::abs(areas[7] - 1.0) < 1e-9);
    QSettings().remove("remesh2d");
  }

  void cancelling_a_long_job_keeps_the_document() {
    auto w = make_window();
    open_through_menu(*w, "open_mesh", QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh");
    QCOMPARE(w->document()->size(), std::size_t{1});
    w->select_item(w->document()->items()[0].id);
    // Remesh with a volume bound that would give tens of millions of tetrahedra.
    when_dialog<QDialog>([](QDialog* d) {
      d->findChild<QComboBox*>("engine")->setCurrentText("tetgen");  // (the dialog starts from the last choice)
      d->findChild<QDoubleSpinBox*>("max_volume")->setValue(1e-6);
      d->accept();
    });
    w->action("remesh")->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(w->jobs()->busy(), 5000);
    QTest::qWait(300);
    QVERIFY(w->cancel_button()->isVisible());
    QElapsedTimer t;
    t.start();
    QTest::mouseClick(w->cancel_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w, 10000));
    QVERIFY(t.elapsed() < 3000);
    QCOMPARE(w->document()->size(), std::size_t{1});
    QCOMPARE(w->document()->undo_stack()->count(), 1);  // only the open
  }

  void view_and_mesh_menus() {
    auto w = make_window();
    open_through_menu(*w, "open_mesh", QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh");
    const auto id = w->document()->items()[0].id;
    w->select_item(id);
    for (const char* a : {"colour_quality", "colour_class", "colour_region", "colour_solid"}) {
      w->action(a)->trigger();
      QTest::qWait(30);
    }
    w->action("clip")->setChecked(true);
    QVERIFY(w->scene()->mesh_layer(id)->clipped());
    w->action("clip")->setChecked(false);
    w->action("hull")->trigger();
    QVERIFY(wait_idle(*w));
    QCOMPARE(w->document()->size(), std::size_t{2});
    QCOMPARE(w->document()->items()[1].mesh->cell_dimension, 2);
    // Rename through the model, duplicate, delete, all undoable.
    w->document()->setData(w->document()->index_of(id), "box", Qt::EditRole);
    QCOMPARE(w->document()->find(id)->name, QString("box"));
    w->select_item(id);
    w->action("duplicate")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{3});
    w->action("undo")->trigger();
    w->action("undo")->trigger();
    QCOMPARE(w->document()->find(id)->name, QString("box-bad-cells.mesh"));
    w->select_item(id);
    w->action("delete")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{0});  // the hull goes with its parent
    w->action("undo")->trigger();
    QCOMPARE(w->document()->size(), std::size_t{2});
    // Help > About names the versions of the libraries.
    QString about;
    when_dialog<QMessageBox>([&about](QMessageBox* box) {
      about = box->text();
      box->accept();
    });
    w->action("about")->trigger();
    for (const char* name : {"Qt 6", "VTK 9", "CGAL 5", "TetGen 1.5", "OpenImageIO 2"})
      QVERIFY2(about.contains(name), qPrintable(about));
    // A screenshot is written.
    test::TempDir dir;
    w->save_screenshot(QString::fromStdString(dir.file("shot.png")));
    QVERIFY(QImage(QString::fromStdString(dir.file("shot.png"))).width() > 100);
  }
};

int main(int argc, char** argv) {
  views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudioTests");
  TestStudio test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_studio.moc"
