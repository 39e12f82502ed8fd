#include "app/main_window.h"

#include <algorithm>

#include <QCloseEvent>
#include <QDockWidget>
#include <QHeaderView>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QTreeView>

#include "app/widget_helpers.h"
#include "core/engines/worker_process.h"
#include "core/io/image_io.h"

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

// The Document dock's tree: the items, several selectable, renamed in place.
QTreeView* document_tree(Document* doc, QWidget* parent) {
  auto* tree = new QTreeView(parent);
  tree->setModel(doc);
  tree->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree->setEditTriggers(QAbstractItemView::EditKeyPressed | QAbstractItemView::DoubleClicked);
  tree->header()->setStretchLastSection(true);
  tree->setColumnWidth(0, 190);
  tree->setColumnWidth(1, 80);
  return tree;
}

// The actions whose keys win over the tree's own (Home, the digits of its search).
std::vector<QAction*> view_key_actions(const MainWindow& window) {
  std::vector<QAction*> view_keys;
  for (const char* name :
       {"reset_camera", "view_pX", "view_mX", "view_pY", "view_mY", "view_pZ", "view_mZ", "worst", "collide"})
    view_keys.push_back(window.action(name));
  return view_keys;
}

// The sources' message(QString) signals are shown in the status bar.
void forward_messages(std::initializer_list<QObject*> sources, QStatusBar* bar) {
  for (auto* source : sources) QObject::connect(source, SIGNAL(message(QString)), bar, SLOT(showMessage(QString)));
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("Adaptive Mesh Studio");
  setAcceptDrops(true);
  viewport_ = new views::VtkViewport(this);
  setCentralWidget(viewport_);
  scene_ = new Scene(&doc_, viewport_, this);
  jobs_ = new JobRunner(this);
  ops_ = new Operations(&doc_, jobs_, this);
  histogram_ = new views::BarChart(this);
  angles_ = new views::BarChart(this);
  classes_ = new views::BarChart(this);
  image_panel_ = new ImagePanel(&doc_, ops_, scene_, this);
  quality_panel_ = new QualityPanel(&doc_, scene_, histogram_, angles_, classes_, this);
  hull_panel_ = new HullPanel(&doc_, ops_, this);
  collision_panel_ = new CollisionPanel(&doc_, ops_, scene_, viewport_, this);
  refine_panel_ = new RefinePanel(&doc_, ops_, jobs_, scene_, this);
  volume_panel_ = new VolumePanel(&doc_, ops_, scene_, this);
  // Engine workers kept between jobs leave after five idle minutes: waited for here, so that a
  // studio that runs no engine for a while keeps no zombie processes.
  auto* reaper = new QTimer(this);
  connect(reaper, &QTimer::timeout, this, [] { engines::reap_kept_workers(); });
  reaper->start(60'000);

  tree_ = document_tree(&doc_, this);
  panels_ = new QTabWidget(this);
  panels_->addTab(scrolled_panel(image_panel_, this), "Image Meshing");
  panels_->addTab(scrolled_panel(quality_panel_, this), "Quality");
  panels_->addTab(scrolled_panel(hull_panel_, this), "Hull");
  panels_->addTab(scrolled_panel(refine_panel_, this), "Refinement");
  panels_->addTab(scrolled_panel(collision_panel_, this), "Collision");
  panels_->addTab(scrolled_panel(volume_panel_, this), "Volume");
  charts_ = new QTabWidget(this);
  charts_->addTab(histogram_, "Quality");
  charts_->addTab(angles_, "Angles");
  charts_->addTab(classes_, "Classes");
  cell_table_ = new CellTable(&doc_, quality_panel_, this);
  charts_->addTab(cell_table_, "Cells");
  charts_->addTab(refine_panel_->charts(), "Refinement");
  charts_->addTab(image_panel_->charts(), "Rate-distortion");
  QDockWidget* doc_dock = add_dock("Document", "DocumentDock", tree_, Qt::LeftDockWidgetArea);
  QDockWidget* panel_dock = add_dock("Panels", "PanelDock", panels_, Qt::LeftDockWidgetArea);
  panels_->setMinimumWidth(380);  // the Collision panel's three move fields side by side
  QDockWidget* chart_dock = add_dock("Charts", "ChartDock", charts_, Qt::BottomDockWidgetArea);
  splitDockWidget(doc_dock, panel_dock, Qt::Vertical);
  resizeDocks({doc_dock, panel_dock}, {200, 600}, Qt::Vertical);
  resizeDocks({doc_dock}, {440}, Qt::Horizontal);
  resizeDocks({chart_dock}, {300}, Qt::Vertical);
  build_menus();
  // The Display toolbar edits the selected items, the current one first.
  auto targets = [this] {
    std::vector<ItemId> all = selected_items();
    if (const auto it = std::find(all.begin(), all.end(), selected_item()); it != all.end() && it != all.begin())
      std::rotate(all.begin(), it, it + 1);
    return all;
  };
  display_bar_ = new DisplayBar(&doc_, scene_, targets, colour_actions_, action("edges"), action("wireframe"), this);
  addToolBar(display_bar_);
  build_status_bar();
  restore_settings();

  connect(tree_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] { on_selection_changed(); });
  give_shortcuts_priority(tree_, view_key_actions(*this));
  forward_messages({image_panel_, quality_panel_, ops_, refine_panel_, volume_panel_}, statusBar());
  connect(ops_, &Operations::error, this, &MainWindow::show_error);
  connect(cell_table_, &CellTable::export_requested, this, &MainWindow::export_cell_table);
  connect(refine_panel_, &RefinePanel::charts_wanted, this,
          [this] { charts_->setCurrentWidget(refine_panel_->charts()); });
  connect(image_panel_, &ImagePanel::charts_wanted, this,
          [this] { charts_->setCurrentWidget(image_panel_->charts()); });
  connect(ops_, &Operations::engine_warnings, this, [this](const QString& w) { job_status_->set_warnings(w); });
  // The engine comparison's table, in a window of its own; a click selects that engine's mesh.
  connect(ops_, &Operations::engines_compared, this, [this](ItemId source, auto rows, std::vector<ItemId> items) {
    const Item* item = doc_.find(source);
    QDialog* table = engine_table_window(
        this, "Engines on " + (item ? item->name : QString("the mesh")), *rows, [this, items](int row) {
          if (row >= 0 && row < static_cast<int>(items.size()) && items[row] && doc_.find(items[row]))
            select_item(items[row]);
        });
    table->setObjectName("engine_table_window");
    table->show();
  });
  connect(ops_, &Operations::opened, this, [this](const QString& path) { recent_->add(path); });
  // A hull with interfaces is coloured by its region pairs (the Hull panel lists them).
  connect(ops_, &Operations::hull_extracted, this,
          [this](ItemId, ItemId hull, const HullReport&, const HullPairs& pairs) {
            if (pairs.pairs.size() > 1) {
              Display d = scene_->display(hull);
              d.colouring = views::Colouring::Region;
              scene_->set_display(hull, d);
              display_bar_->refresh();
            }
          });
  // A mesh of a 3D image is coloured by its regions (the labels).
  connect(ops_, &Operations::volume_meshed, this, [this](ItemId, ItemId mesh, auto) {
    Display d = scene_->display(mesh);
    d.colouring = views::Colouring::Region;
    scene_->set_display(mesh, d);
    display_bar_->refresh();
  });
  connect(&doc_, &Document::item_added, this, [this](ItemId id) {
    select_item(id);
    tree_->expandAll();
  });
  // An item removed (deleted, or an undone open or result): its parent is selected when nothing
  // else is, so that its panel and overlay come back; the cell description under the cursor goes.
  connect(&doc_, &Document::item_removed, this, [this](ItemId, ItemId removed_parent) {
    pointer_->clear_cell();
    if (!selected_item() && doc_.find(removed_parent)) select_item(removed_parent);
    on_selection_changed();
  });
  connect(&doc_, &Document::item_changed, this, [this] { update_actions(); });
  connect(scene_, &Scene::compare_ended, this, [this] { quality_panel_->set_compare(0); });
  on_selection_changed();
}

MainWindow::~MainWindow() {
  // Hidden while the document still exists: QWidget's destructor, which runs after the members
  // are gone, would otherwise send hide events to visible panels (the Collision panel ends its
  // preview on hide, which redraws the scene from the destroyed document).
  for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->hide();
  hide();
  jobs_->cancel();
  jobs_->wait();
}

QDockWidget* MainWindow::add_dock(const QString& title, const char* name, QWidget* widget, Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);
  dock->setWidget(widget);
  addDockWidget(area, dock);
  return dock;
}

QAction* MainWindow::add_action(QMenu* menu, const QString& name, const QString& text, const QKeySequence& shortcut) {
  auto* a = menu->addAction(text);
  a->setObjectName(name);
  if (!shortcut.isEmpty()) a->setShortcut(shortcut);
  actions_[name] = a;
  return a;
}

QAction* MainWindow::action(const QString& name) const {
  auto it = actions_.find(name);
  return it == actions_.end() ? nullptr : it->second;
}

void MainWindow::build_status_bar() {
  pointer_ = new PointerReadout(viewport_, scene_, image_panel_, quality_panel_, statusBar(), this);
  job_status_ = new JobStatus(
      jobs_, statusBar(), [this](const QString& title, const QString& why) { show_error(title, why); }, this);
}

void MainWindow::restore_settings() {
  QSettings s;
  recent_->load();
  preferences_.hover_pick = s.value("hover_pick", true).toBool();
  preferences_.confirm_quit = s.value("confirm_quit", true).toBool();
  preferences_.eyedropper_tolerance = s.value("eyedropper_tolerance", 2.0).toDouble();
  image_panel_->eyedropper_tolerance = preferences_.eyedropper_tolerance;
  pointer_->set_hover_pick(preferences_.hover_pick);
  image::ImageMeshParams& d = ops_->image_defaults;
  d.threshold_percent = s.value("image/threshold", d.threshold_percent).toDouble();
  d.thinning_iterations = s.value("image/thinning", d.thinning_iterations).toInt();
  if (s.value("image/mode").toString() == "holes") d.remesh.mode = image::FillMode::Holes;
  if (s.value("image/strategy").toString() == "error") d.strategy = image::Strategy::Error;
  d.vertices = s.value("image/vertices", 0).toULongLong();
  d.psnr_db = s.value("image/psnr", 0.0).toDouble();
  if (d.strategy == image::Strategy::Error && (d.vertices > 0) == (d.psnr_db > 0))
    d.strategy = image::Strategy::Threshold;  // inconsistent settings
  if (s.contains("image/colours")) {
    try {
      d.remesh.colours = image::parse_vertex_colours(s.value("image/colours").toString().toStdString());
    } catch (const std::exception&) {
    }
  }
  if (s.contains("geometry")) restoreGeometry(s.value("geometry").toByteArray());
  if (s.contains("state")) restoreState(s.value("state").toByteArray());
  clip_bar_->setVisible(false);  // shown with View > Clipping Plane only
}

void MainWindow::closeEvent(QCloseEvent* event) {
  const auto unsaved = ops_->unsaved_items();
  if (preferences_.confirm_quit && !unsaved.empty()) {
    QStringList names;
    for (ItemId id : unsaved) names << doc_.find(id)->name;
    const auto answer =
        QMessageBox::question(this, "Quit",
                              QStringLiteral("%1 result(s) made in this session were not exported:\n%2\n\nQuit anyway?")
                                  .arg(unsaved.size())
                                  .arg(names.mid(0, 8).join("\n")),
                              QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Cancel);
    if (answer != QMessageBox::Discard) {
      event->ignore();
      return;
    }
  }
  QSettings s;
  s.setValue("geometry", saveGeometry());
  s.setValue("state", saveState());
  recent_->save();
  if (const Item* item = doc_.find(image_panel_->item())) {
    s.setValue("image/threshold", item->params.threshold_percent);
    s.setValue("image/thinning", item->params.thinning_iterations);
    s.setValue("image/mode", q(image::fill_mode_name(item->params.remesh.mode)));
    s.setValue("image/strategy", q(image::strategy_name(item->params.strategy)));
    s.setValue("image/vertices", static_cast<qulonglong>(item->params.vertices));
    s.setValue("image/psnr", item->params.psnr_db);
    s.setValue("image/colours", q(image::vertex_colours_name(item->params.remesh.colours)));
  }
  if (usage_) usage_->close();  // the last window: the application quits with this one
  jobs_->cancel();
  jobs_->wait();
  event->accept();
}

void MainWindow::show_error(const QString& title, const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(title + ": " + message, 10000);
  auto* box = new QMessageBox(QMessageBox::Critical, title, message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setObjectName("error_box");
  box->open();
}

ItemId MainWindow::selected_item() const {
  const QModelIndex index = tree_->selectionModel()->currentIndex();
  if (index.isValid() && tree_->selectionModel()->isSelected(index.siblingAtColumn(0))) return doc_.id_of(index);
  const auto rows = tree_->selectionModel()->selectedRows();
  return rows.isEmpty() ? 0 : doc_.id_of(rows.front());
}

std::vector<ItemId> MainWindow::selected_items() const {
  std::vector<ItemId> out;
  for (const QModelIndex& row : tree_->selectionModel()->selectedRows()) out.push_back(doc_.id_of(row));
  return out;
}

void MainWindow::select_item(ItemId id) {
  const QModelIndex index = doc_.index_of(id);
  if (index.isValid())
    tree_->selectionModel()->setCurrentIndex(index, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

void MainWindow::show_panel(Panel panel) { panels_->setCurrentIndex(static_cast<int>(panel)); }
Panel MainWindow::current_panel() const { return static_cast<Panel>(panels_->currentIndex()); }

// Every panel, chart and action follows the selection; the panel in front is one that applies to it.
void MainWindow::on_selection_changed() {
  const ItemId id = selected_item();
  const Item* item = doc_.find(id);
  image_panel_->set_item(id);
  quality_panel_->set_item(item && item->kind == ItemKind::Mesh ? id : 0);
  cell_table_->set_item(quality_panel_->item());
  hull_panel_->set_item(id);
  refine_panel_->set_item(id);
  volume_panel_->set_item(id);
  scene_->set_active(id);
  if (item) {
    const bool image_applies = image_panel_->item() != 0;
    const bool quality_applies = quality_panel_->item() != 0;
    const bool hull_applies = hull_panel_->item() != 0;
    const Panel now = current_panel();
    const bool current_applies = (now == Panel::Image && image_applies) || (now == Panel::Quality && quality_applies) ||
                                 (now == Panel::Hull && hull_applies) ||
                                 (now == Panel::Refine && refine_panel_->item() != 0) ||
                                 (now == Panel::Volume && volume_panel_->item() != 0);
    if (!current_applies) {
      if (item->kind == ItemKind::Image)
        show_panel(Panel::Image);
      else if (item->kind == ItemKind::Volume)
        show_panel(Panel::Volume);
      else if (quality_applies)
        show_panel(Panel::Quality);
      else if (hull_applies)
        show_panel(Panel::Hull);
    }
  }
  display_bar_->refresh();
  update_actions();
}

void MainWindow::update_actions() {
  const Item* item = doc_.find(selected_item());
  const bool mesh = item && item->mesh;
  for (const char* name : {"export_mesh", "quality", "classify", "place"})
    action(name)->setEnabled(name[0] == 'p' ? item != nullptr : mesh);
  action("worst")->setEnabled(quality_panel_->item() != 0);
  action("hull")->setEnabled(hull_panel_->item() != 0);
  action("refine")->setEnabled(refine_panel_->item() != 0);
  action("remesh")->setEnabled(mesh && item->mesh->cell_dimension >= 2 &&
                               (item->mesh->dimension == 3 || item->mesh->cell_dimension == 2));
  for (const char* name : {"rename", "duplicate", "delete"}) action(name)->setEnabled(item != nullptr);
  int meshes = 0;
  for (ItemId id : selected_items())
    if (const Item* i = doc_.find(id); i && i->mesh) ++meshes;
  action("compare")->setEnabled(meshes == 2);
  action("collide")->setEnabled(meshes == 2);
  action("end_compare")->setEnabled(scene_->comparing());
}

}  // namespace amesh::app
