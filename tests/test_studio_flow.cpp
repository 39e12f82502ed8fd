// The studio's one way from action to document to view: actions as operations and QActions
// (no widget found by its text), one undo step per separate edit, the view derived from the
// document (compare and undo, hidden parents and overlays, clipping of highlights, framing, the
// worst-cell marker, one legend, the panel in front), progress of long jobs, per-layer transforms,
// exports that follow the typed extension, and the smaller defects of the studio-flow issue. The
// panels' own flows are in test_panels. Each test failed on the studio before that work.
#include <QAction>
#include <QCheckBox>
#include <QApplication>
#include <QComboBox>
#include <QListWidget>
#include <QSlider>
#include <QTableWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLocale>
#include <QListWidget>
#include <QWheelEvent>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMenu>
#include <QMessageBox>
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
#include <vtkScalarsToColors.h>
#include <vtkRenderer.h>

#include <fstream>
#include <map>
#include <numeric>

#include "core/classify.h"
#include "core/collision/collision.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/volume_io.h"
#include "core/volume/thesis_method.h"
#include "core/volume/volume_mesher.h"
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

  // Issue 27 item 4: meshes of one image have names that tell them apart (the fill mode, the
  // quality bounds, else a number).
  // Issue 27 item 1: the image panel's overlay belongs to its image: not drawn over the image's
  // mesh selected in the Quality panel, drawn again when the image is selected.
  void image_overlay_follows_its_item() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    w->select_item(image);
    QTRY_VERIFY(w->scene()->overlay_drawn());
    QVERIFY(w->operations()->create_image_mesh(image));
    QVERIFY(wait_idle(*w));
    const ItemId mesh = w->document()->items().back().id;
    w->select_item(mesh);
    QVERIFY(!w->scene()->overlay_drawn());
    QVERIFY(!w->scene()->preview_drawn());
    w->select_item(image);
    QTRY_VERIFY(w->scene()->overlay_drawn());
  }

  // Issue 27 item 5: the status bar does not keep describing a cell of a mesh that was hidden.
  void status_bar_forgets_a_hidden_meshs_cell() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    w->scene()->reset_camera();
    QTest::qWait(100);
    views::VtkViewport* view = w->viewport();
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, QPoint(view->width() / 2, view->height() / 2));
    QTRY_VERIFY(!w->pointer()->cell_text().isEmpty());
    w->document()->setData(w->document()->index_of(box), Qt::Unchecked, Qt::CheckStateRole);
    QTRY_VERIFY(w->pointer()->cell_text().isEmpty());
  }

  void meshes_of_one_image_have_distinct_names() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    QStringList names;
    for (int k = 0; k < 2; ++k) {
      QVERIFY(w->operations()->create_image_mesh(image));
      QVERIFY(wait_idle(*w));
      names << w->document()->items().back().name;
    }
    image::ImageMeshParams p = w->document()->find(image)->params;
    p.remesh.mode = image::FillMode::Holes;
    p.remesh.min_angle = 20;
    w->operations()->set_image_params(image, p);
    QVERIFY(w->operations()->create_image_mesh(image));
    QVERIFY(wait_idle(*w));
    names << w->document()->items().back().name;
    QCOMPARE(names.size(), 3);
    QCOMPARE(QSet<QString>(names.begin(), names.end()).size(), 3);
    QVERIFY2(names[1].endsWith("#2"), qPrintable(names[1]));
    QVERIFY2(names[2].contains("holes") && names[2].contains("20"), qPrintable(names[2]));
  }

  // Issue 27, per-item display: unticking an image hides it and its overlay, not its mesh (a mesh
  // is shown without its image); unticking the mesh hides it.
  void children_are_shown_without_their_parent() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    QTRY_VERIFY(w->scene()->overlay_drawn());
    w->operations()->create_image_mesh(image);
    QVERIFY(wait_idle(*w));
    const ItemId mesh = w->document()->items().back().id;
    QCOMPARE(w->document()->find(mesh)->parent, image);
    QVERIFY(w->scene()->drawn(mesh));
    // Unchecking the image in the tree hides its overlay and the image, not its mesh.
    w->document()->setData(w->document()->index_of(image), Qt::Unchecked, Qt::CheckStateRole);
    QVERIFY(!w->scene()->overlay_drawn());
    QVERIFY(!w->scene()->drawn(image));
    QVERIFY(w->scene()->drawn(mesh));
    QCOMPARE(w->document()->data(w->document()->index_of(mesh), Qt::CheckStateRole).toInt(),
             static_cast<int>(Qt::Checked));
    w->document()->setData(w->document()->index_of(mesh), Qt::Unchecked, Qt::CheckStateRole);
    QVERIFY(!w->scene()->drawn(mesh));
    QVERIFY(!w->scene()->mesh_layer(mesh)->pick(w->viewport()->renderer(), w->viewport()->width() / 2,
                                                w->viewport()->height() / 2));
    w->action("undo")->trigger();
    w->action("undo")->trigger();
    QVERIFY(w->scene()->drawn(mesh));
    w->select_item(image);  // (the overlay is drawn while its image is the selected item)
    QVERIFY(w->scene()->overlay_drawn());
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

  // Issue 27 item 4: typing "10" into the selected layer's tolerance gives 10 %, not 1.00 %.
  void layer_tolerance_takes_what_is_typed() {
    test::TempDir dir;
    auto w = make_window();
    const ItemId image = open_and_wait(*w, sample_picture(dir));
    w->select_item(image);
    w->image_panel()->pick_colour_at(1.5, 1.5);  // the border colour, as the eyedropper picks it
    QVERIFY(wait_idle(*w));
    QListWidget* layers = w->image_panel()->layers_list();
    QTRY_COMPARE(layers->count(), 1);
    QTest::mouseClick(layers->viewport(), Qt::LeftButton, {}, layers->visualItemRect(layers->item(0)).center());
    QDoubleSpinBox* spin = w->image_panel()->layer_tolerance_spin();
    QTRY_VERIFY(spin->isVisibleTo(w->image_panel()));
    spin->setFocus();
    spin->selectAll();
    // At a person's pace: the document may answer each keystroke before the next.
    QTest::keyClick(spin, Qt::Key_1);
    QTest::qWait(300);
    QTest::keyClick(spin, Qt::Key_0);
    QTest::qWait(300);
    QTest::keyClick(spin, Qt::Key_Return);
    QVERIFY(wait_idle(*w));
    QCOMPARE(spin->value(), 10.0);
    const app::Item* item = w->document()->find(image);
    QCOMPARE(item->params.layers.ignore.size(), std::size_t{1});
    QCOMPARE(item->params.layers.ignore[0].tolerance_percent, 10.0);
  }

  // Issue 27 item 3: a clicked histogram bar replaces the threshold's highlight, and its box is
  // unticked; the highlighted series then holds exactly the bin's cells.
  void a_clicked_bar_replaces_the_threshold() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    QCheckBox* threshold = w->quality_panel()->threshold_check();
    QTest::mouseClick(threshold, Qt::LeftButton, {}, QPoint(6, threshold->height() / 2));
    QVERIFY(threshold->isChecked());
    QVERIFY(!w->quality_panel()->highlighted().empty());
    views::BarChart* hist = w->histogram_chart();
    int bin = 0;
    while (hist->series_data()[0].values[static_cast<std::size_t>(bin)] == 0) ++bin;
    click_chart(hist, bin);
    QVERIFY(!threshold->isChecked());
    QCOMPARE(hist->selected(), std::set<int>{bin});
    QCOMPARE(static_cast<double>(w->quality_panel()->highlighted().size()),
             hist->series_data()[0].values[static_cast<std::size_t>(bin)]);
    QCOMPARE(hist->series_data()[1].values[static_cast<std::size_t>(bin)],
             hist->series_data()[0].values[static_cast<std::size_t>(bin)]);
    // The class chart writes each class's count under its name (small classes make no visible
    // bar); its CSV keeps one row per class.
    views::BarChart* classes = w->class_chart();
    for (int k = 0; k < classes->categories().size(); ++k) {
      const auto n = static_cast<qulonglong>(classes->series_data()[0].values[static_cast<std::size_t>(k)]);
      QVERIFY2(classes->categories()[k].endsWith("\n" + QLocale(QLocale::English).toString(n)),
               qPrintable(classes->categories()[k]));
    }
    QCOMPARE(classes->csv().count('\n'), classes->categories().size() + 1);
  }

  void one_legend_at_a_time() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    const ItemId square = open_and_wait(*w, kSquare);
    w->action("colour_class")->trigger();  // the square's colouring (the selected item's)
    w->select_item(box);
    w->action("colour_class")->trigger();
    QCOMPARE(w->scene()->legend_item(), box);
    int shown = 0;
    for (ItemId id : {box, square}) shown += w->scene()->mesh_layer(id)->legend()->GetVisibility();
    QCOMPARE(shown, 1);
    w->select_item(square);
    QCOMPARE(w->scene()->legend_item(), square);
    QVERIFY(!w->scene()->mesh_layer(box)->legend()->GetVisibility());
  }

  // Issue 27: colouring, edges, wireframe, opacity and point size belong to each item; the View
  // menu and the Display toolbar edit the selected ones and show the current one's.
  void display_properties_are_per_item() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    const ItemId square = open_and_wait(*w, kSquare);
    QVERIFY(box && square);
    w->select_item(box);
    w->action("colour_class")->trigger();
    QCOMPARE(w->scene()->mesh_layer(box)->colouring(), views::Colouring::Class);
    QCOMPARE(w->scene()->mesh_layer(square)->colouring(), views::Colouring::Solid);
    w->select_item(square);
    QVERIFY(w->action("colour_solid")->isChecked());
    QVERIFY(!w->action("colour_class")->isChecked());
    QCOMPARE(w->display_bar()->colour_combo()->currentText(), QString("Solid"));
    // Image colours: the square has none, so it cannot take them.
    QVERIFY(!w->action("colour_image")->isEnabled());
    w->display_bar()->opacity_spin()->setValue(40);
    w->action("edges")->setChecked(false);
    w->display_bar()->point_size_spin()->setValue(7);
    QCOMPARE(w->scene()->mesh_layer(square)->opacity(), 0.4);
    QVERIFY(!w->scene()->mesh_layer(square)->edges());
    QCOMPARE(w->scene()->mesh_layer(square)->point_size(), 7.0);
    QCOMPARE(w->scene()->mesh_layer(box)->opacity(), 1.0);
    QVERIFY(w->scene()->mesh_layer(box)->edges());
    // Back on the box: its own properties in the menu and the toolbar.
    w->select_item(box);
    QVERIFY(w->action("edges")->isChecked());
    QVERIFY(w->action("colour_class")->isChecked());
    QCOMPARE(w->display_bar()->colour_combo()->currentText(), QString("Class"));
    QCOMPARE(w->display_bar()->opacity_spin()->value(), 100);
    QVERIFY(w->scene()->legend_item() == box && w->scene()->mesh_layer(box)->legend()->GetVisibility());
    // A derived item starts with its parent's properties; a hull with interfaces is coloured by
    // its region pairs.
    w->display_bar()->opacity_spin()->setValue(60);
    w->action("hull")->trigger();
    QVERIFY(wait_idle(*w));
    const ItemId hull = w->document()->items().back().id;
    QCOMPARE(w->scene()->display(hull).opacity, 0.6);
    QCOMPARE(w->scene()->display(hull).colouring, views::Colouring::Region);
    QCOMPARE(w->display_bar()->colour_combo()->currentText(), QString("Region"));
    // Its legend names the region pairs, not their indices.
    vtkScalarsToColors* pairs = w->scene()->mesh_layer(hull)->legend()->GetLookupTable();
    QCOMPARE(pairs->GetNumberOfAnnotatedValues(), vtkIdType{2});  // the boundary of regions 1 and 2: their ids
    QCOMPARE(std::string(pairs->GetAnnotation(0)), std::string("1"));
    w->hull_panel()->set_selection(app::HullSelection::Both);
    w->select_item(box);
    w->action("hull")->trigger();
    QVERIFY(wait_idle(*w));
    const ItemId both = w->document()->items().back().id;
    QVERIFY(both != hull);
    pairs = w->scene()->mesh_layer(both)->legend()->GetLookupTable();
    QCOMPARE(pairs->GetNumberOfAnnotatedValues(), vtkIdType{3});
    QCOMPARE(std::string(pairs->GetAnnotation(0)), std::string("1 | outside"));
    QCOMPARE(std::string(pairs->GetAnnotation(1)), std::string("1 | 2"));
    QCOMPARE(std::string(pairs->GetAnnotation(2)), std::string("2 | outside"));
    QVERIFY(w->document()->undo_stack()->canUndo());
    w->action("undo")->trigger();
    // The square's legend never shows: it is solid (a legend of another colouring would lie).
    w->select_item(square);
    QVERIFY(!w->scene()->mesh_layer(square)->legend()->GetVisibility());
    // Nothing selected: every item and the default.
    w->tree()->selectionModel()->clearSelection();
    w->action("colour_solid")->trigger();
    for (ItemId id : {box, square, hull}) QCOMPARE(w->scene()->display(id).colouring, views::Colouring::Solid);
    QCOMPARE(w->scene()->default_display().colouring, views::Colouring::Solid);
  }

  // Issue 27: in Compare both sides are drawn in the left item's colouring, on one scale, each
  // with its legend.
  void compare_draws_both_in_one_colouring() {
    auto w = make_window();
    const ItemId a = open_and_wait(*w, kBox);
    const ItemId b = open_and_wait(*w, kBox);
    w->select_item(a);
    w->action("colour_quality")->trigger();
    w->select_item(b);
    w->action("colour_class")->trigger();
    auto* sel = w->tree()->selectionModel();
    sel->select(w->document()->index_of(a), QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    sel->select(w->document()->index_of(b), QItemSelectionModel::Select | QItemSelectionModel::Rows);
    w->action("compare")->trigger();
    QVERIFY(w->scene()->comparing());
    views::MeshLayer* right = w->scene()->compare_layer();
    QVERIFY(right);
    QCOMPARE(right->colouring(), views::Colouring::Quality);
    QVERIFY(right->can_colour(views::Colouring::Quality));
    QVERIFY(right->legend()->GetVisibility());
    QVERIFY(w->scene()->mesh_layer(a)->legend()->GetVisibility());
    QCOMPARE(std::string(right->legend()->GetTitle()), std::string(w->scene()->mesh_layer(a)->legend()->GetTitle()));
  }

  // Issue 27: the cell table: every cell, sorted, filtered, linked both ways with the highlight,
  // exported as CSV.
  void cell_table_sorts_filters_links_and_exports() {
    auto w = make_window();
    const ItemId box = open_and_wait(*w, kBox);
    w->select_item(box);
    app::CellTable* table = w->cell_table();
    app::CellTableModel* model = table->model();
    QCOMPARE(table->item(), box);
    QCOMPARE(model->rowCount(), 1296);
    QCOMPARE(table->status()->text(), QString("1,296 of 1,296 cells"));
    const auto evaluation = w->quality_panel()->evaluation_of(box);
    const std::vector<double>& shape = evaluation->cells.shape;
    // Sorted by shape through the header: the first row is the worst cell.
    table->view()->sortByColumn(app::CellTableModel::Shape, Qt::AscendingOrder);
    const auto worst = static_cast<Index>(std::min_element(shape.begin(), shape.end()) - shape.begin());
    QCOMPARE(model->cell_at(0), worst);
    for (int r = 1; r < model->rowCount(); ++r)
      QVERIFY(shape[static_cast<std::size_t>(model->cell_at(r - 1))] <=
              shape[static_cast<std::size_t>(model->cell_at(r))]);
    // Filter: shape <= 0.3.
    table->filter_column()->setCurrentIndex(table->filter_column()->findData(app::CellTableModel::Shape));
    table->filter_op()->setCurrentIndex(0);
    table->filter_value()->setText("0.3");
    emit table->filter_value()->editingFinished();
    const auto low = std::count_if(shape.begin(), shape.end(), [](double v) { return v <= 0.3; });
    QVERIFY(low > 0);
    QCOMPARE(model->rowCount(), static_cast<int>(low));
    // Not a number: said, and every cell shown.
    table->filter_value()->setText("abc");
    emit table->filter_value()->editingFinished();
    QCOMPARE(model->rowCount(), 1296);
    QVERIFY(table->status()->text().contains("not a number"));
    // A class by name.
    table->filter_column()->setCurrentIndex(table->filter_column()->findData(app::CellTableModel::Class));
    table->filter_value()->setText("Sliver");
    emit table->filter_value()->editingFinished();
    const auto& classes = evaluation->cells.classification.classes;
    QCOMPARE(model->rowCount(), static_cast<int>(std::count(classes.begin(), classes.end(), CellClass::Sliver)));
    table->filter_column()->setCurrentIndex(0);
    QCOMPARE(model->rowCount(), 1296);
    // Rows -> highlight.
    table->view()->selectionModel()->select(
        QItemSelection(model->index(0, 0), model->index(2, app::CellTableModel::ColumnCount - 1)),
        QItemSelectionModel::ClearAndSelect);
    std::vector<Index> rows{model->cell_at(0), model->cell_at(1), model->cell_at(2)};
    std::sort(rows.begin(), rows.end());
    QCOMPARE(w->quality_panel()->highlighted(), rows);
    QCOMPARE(w->scene()->mesh_layer(box)->highlight(), rows);
    // Pick (here: Go to worst cell) -> its row selected.
    table->view()->sortByColumn(app::CellTableModel::Cell, Qt::DescendingOrder);
    w->quality_panel()->go_to_worst();
    const QModelIndexList selected = table->view()->selectionModel()->selectedRows();
    QCOMPARE(selected.size(), 1);
    QCOMPARE(model->cell_at(selected.front().row()), worst);
    // A chart's highlight, "highlighted only".
    table->highlighted_only()->setChecked(true);
    w->quality_panel()->highlight_classes({CellClass::Sliver, CellClass::Dagger}, 0.0);
    QCOMPARE(model->rowCount(), static_cast<int>(w->quality_panel()->highlighted().size()));
    QVERIFY(model->rowCount() > 0);
    // CSV: the header and every row shown.
    test::TempDir dir;
    const QString path = QString::fromStdString(dir.file("cells.csv"));
    table->export_csv(path);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = f.readAll().split('\n');
    QCOMPARE(lines.front(), QByteArray("cell,region,shape,min dihedral,max dihedral,class,degree %,volume"));
    QCOMPARE(lines.size(), model->rowCount() + 2);  // the last line ends with a newline
    const QList<QByteArray> first = lines[1].split(',');
    QCOMPARE(first.size(), 8);
    const auto cell = static_cast<std::size_t>(first[0].toLongLong());
    QCOMPARE(first[2].toDouble(), shape[cell]);
    QCOMPARE(first[7].toDouble(), cell_measure(*w->document()->find(box)->mesh, cell));
  }

  // Issue 29: the Volume panel: a 3D image opens as an item, its slice follows the slider, labels
  // are ticked to mesh or not, Create mesh adds the library's (and `amesh volume`'s) mesh under it,
  // coloured by region, and the report stays with the image.
  void volume_panel_meshes_a_3d_image() {
    test::TempDir dir;
    volume::Volume v = volume::make_volume({24, 24, 24}, volume::VoxelType::U8);
    v.spacing = {0.5, 0.5, 0.5};
    for (std::int64_t k = 0; k < 24; ++k)
      for (std::int64_t j = 0; j < 24; ++j)
        for (std::int64_t i = 0; i < 24; ++i) {
          const double x = i - 11.5, y = j - 11.5, z = k - 11.5;
          v.bytes[v.index(i, j, k)] = x * x + y * y + z * z < 49                       ? 1
                                      : (i > 19 && j > 4 && j < 19 && k > 4 && k < 19) ? 2
                                                                                       : 0;
        }
    const std::string path = dir.file("ball.inr.gz");
    io::write_inr(v, path);
    auto w = make_window();
    const ItemId id = open_and_wait(*w, QString::fromStdString(path));
    QVERIFY(id);
    QCOMPARE(w->document()->find(id)->kind, app::ItemKind::Volume);
    w->select_item(id);
    app::VolumePanel* panel = w->volume_panel();
    QCOMPARE(panel->item(), id);
    QCOMPARE(w->current_panel(), app::Panel::Volume);
    QCOMPARE(panel->label_list()->count(), 3);  // 0 (the outside), 1, 2
    panel->slice_slider()->setValue(5);
    QCOMPARE(w->scene()->volume_layer(id)->index(), std::int64_t{5});
    QCOMPARE(w->scene()->volume_layer(id)->axis(), 2);
    panel->axis_combo()->setCurrentIndex(0);
    QCOMPARE(w->scene()->volume_layer(id)->axis(), 0);
    // Label 2 set aside: drawn grey, not meshed.
    panel->label_list()->item(2)->setCheckState(Qt::Unchecked);
    QCOMPARE(panel->params().labels.ignore, std::vector<std::int64_t>{2});
    const auto grey = w->scene()->volume_layer(id)->label_colour(2);
    QVERIFY(grey[0] == grey[1] && grey[1] == grey[2]);
    panel->facet_distance_spin()->setValue(0.2);
    const volume::VolumeMeshParams params = panel->params();
    QTest::mouseClick(panel->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w, 60000));
    QCOMPARE(w->document()->size(), std::size_t{2});
    const app::Item& made = w->document()->items()[1];
    QCOMPARE(made.parent, id);
    QCOMPARE(std::set<Index>(made.mesh->regions.begin(), made.mesh->regions.end()), std::set<Index>{1});
    const volume::VolumeMeshResult same = volume::mesh_volume(io::read_volume(path), params);
    QVERIFY(same.mesh.points == made.mesh->points);
    QVERIFY(same.mesh.cells == made.mesh->cells);
    QCOMPARE(w->scene()->display(made.id).colouring, views::Colouring::Region);
    // Its regions in the slice's label colours (so the mesh and the slice agree).
    {
      const auto c = w->scene()->volume_layer(id)->label_colour(1);
      vtkScalarsToColors* lut = w->scene()->mesh_layer(made.id)->legend()->GetLookupTable();
      double rgb[3];
      lut->GetColor(1.0, rgb);
      QVERIFY2(
          std::abs(rgb[0] * 255 - c[0]) < 1 && std::abs(rgb[1] * 255 - c[1]) < 1 && std::abs(rgb[2] * 255 - c[2]) < 1,
          qPrintable(QString("%1 %2 %3").arg(rgb[0]).arg(rgb[1]).arg(rgb[2])));
    }
    w->select_item(id);
    QCOMPARE(panel->report_table()->rowCount(), 1);
    QVERIFY(panel->summary_label()->text().contains("tetrahedra"));
    // The choices stay with the image while another item is selected (the slice still draws
    // label 2 grey, and the list says so).
    QCOMPARE(panel->label_list()->item(2)->checkState(), Qt::Unchecked);
    QCOMPARE(panel->facet_distance_spin()->value(), 0.2);
    QCOMPARE(panel->params().labels.ignore, std::vector<std::int64_t>{2});
    // The thesis method: its important voxels drawn on the slice at once (the label changes of
    // the labels meshed; label 2 is set aside), no refinement by default, the same mesh as the
    // library's for the same parameters.
    panel->axis_combo()->setCurrentIndex(2);
    panel->slice_slider()->setValue(12);
    panel->method_combo()->setCurrentIndex(panel->method_combo()->findData("thesis"));
    QCOMPARE(panel->params().method, volume::VolumeMethod::Thesis);
    QCOMPARE(panel->min_dihedral_spin()->value(), 0.0);
    QVERIFY(!panel->threshold_spin()->isEnabled());  // a label image: every label change counts
    const views::VolumeSliceLayer* layer = w->scene()->volume_layer(id);
    const std::size_t marks = layer->marks_shown();
    QVERIFY(marks > 0);
    QVERIFY2(panel->marks_label()->text().contains("on the boundary"), qPrintable(panel->marks_label()->text()));
    {
      volume::ThesisInput in;
      const volume::Volume codes = volume::prepare_labels(v, panel->params().labels).image;
      in.codes = &codes;
      std::size_t expected = 0;
      for (const std::uint8_t m : volume::important_voxels_slice(in, 2, 12)) expected += m != 0;
      QCOMPARE(marks, expected);
    }
    panel->show_important_check()->setChecked(false);
    QCOMPARE(layer->marks_shown(), std::size_t{0});
    panel->show_important_check()->setChecked(true);
    const volume::VolumeMeshParams thesis = panel->params();
    QTest::mouseClick(panel->create_button(), Qt::LeftButton);
    QVERIFY(wait_idle(*w, 60000));
    QCOMPARE(w->document()->size(), std::size_t{3});
    const app::Item& by_thesis = w->document()->items()[2];
    const volume::VolumeMeshResult library = volume::mesh_volume(io::read_volume(path), thesis);
    QVERIFY(library.mesh.cells == by_thesis.mesh->cells);
    QVERIFY(library.mesh.regions == by_thesis.mesh->regions);
    w->select_item(id);
    QVERIFY2(panel->summary_label()->text().contains("Thesis:"), qPrintable(panel->summary_label()->text()));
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
  // Issue 27 item 5: Open with several files opens them all (a bad one named, the others kept);
  // an export does not push the opened files out of Open Recent; a screenshot named without an
  // extension is written as NAME.png.
  void open_several_recent_and_screenshot_names() {
    auto w = make_window();
    test::TempDir dir;
    const std::string bad = dir.file("bad.vtk");
    std::ofstream(bad) << "not a mesh\n";
    const std::size_t before = w->document()->size();
    answer_file_dialog(QStringLiteral("\"%1\" \"%2\" \"%3\"").arg(kBox, kSquare, QString::fromStdString(bad)));
    bool reported = false;
    when_dialog<QMessageBox>([&reported](QMessageBox* box) {
      reported = box->text().contains("bad.vtk");
      box->accept();
    });
    w->action("open_mesh")->trigger();
    QVERIFY(wait_idle(*w));
    QTRY_VERIFY_WITH_TIMEOUT(reported, 5000);
    QCOMPARE(w->document()->size(), before + 2);
    QCOMPARE(w->recent()->files().value(0), QFileInfo(kSquare).absoluteFilePath());
    QCOMPARE(w->recent()->files().value(1), QFileInfo(kBox).absoluteFilePath());
    // Export the square: Open Recent still starts with what was opened.
    const QString exported = QString::fromStdString(dir.file("square-out.vtu"));
    w->select_item(w->document()->items().back().id);
    answer_file_dialog(exported);
    w->action("export_mesh")->trigger();
    QVERIFY(wait_idle(*w));
    QVERIFY(QFileInfo::exists(exported));
    QCOMPARE(w->recent()->files().value(0), QFileInfo(kSquare).absoluteFilePath());
    QVERIFY(!w->recent()->files().contains(QFileInfo(exported).absoluteFilePath()));
    // A screenshot typed without an extension.
    const QString shot = QString::fromStdString(dir.file("view"));
    answer_file_dialog(shot);
    w->action("screenshot")->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(QFileInfo::exists(shot + ".png"), 10000);
    QVERIFY(!QFileInfo::exists(shot));
  }

  void wheel_over_a_panel_scrolls_it() {
    // A focused combo box does not take the wheel (it keeps the focus after a choice: scrolling
    // the panel on changed the boundary policy); the wheel goes to the panel's scroll bar.
    auto w = make_window();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    // Without a window manager the X server may never activate the window (CI failed on
    // qWaitForWindowActive once); Qt's own notion of the active window is what focus needs.
    QApplication::setActiveWindow(w.get());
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
};

int main(int argc, char** argv) {
  views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudioTests");
  TestStudioFlow test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_studio_flow.moc"
