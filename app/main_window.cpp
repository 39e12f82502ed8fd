#include "app/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QAbstractSpinBox>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QTreeView>

#include <vtkRenderer.h>

#include "core/errors.h"
#include "core/io/image_io.h"

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

// The wheel over a panel scrolls the panel: a combo box, spin box or slider that passes under the
// cursor takes the wheel only once the user has clicked it (it has focus).
class WheelGuard : public QObject {
 public:
  WheelGuard(QScrollArea* scroll) : QObject(scroll), scroll_(scroll) {}
  bool eventFilter(QObject* watched, QEvent* event) override {
    auto* w = qobject_cast<QWidget*>(watched);
    if (event->type() != QEvent::Wheel || !w || w->hasFocus()) return false;
    QApplication::sendEvent(scroll_->verticalScrollBar(), event);
    return true;
  }

 private:
  QScrollArea* scroll_;
};

// The window's view shortcuts (Home, Ctrl+Alt+1..6, ...) work while the document tree has the
// focus: the tree would take Home for navigation and digits for its keyboard search.
class ShortcutsFirst : public QObject {
 public:
  ShortcutsFirst(QObject* parent, std::vector<QAction*> actions) : QObject(parent), actions_(std::move(actions)) {}
  bool eventFilter(QObject*, QEvent* event) override {
    if (event->type() != QEvent::ShortcutOverride) return false;
    const auto* key = static_cast<QKeyEvent*>(event);
    const QKeySequence pressed(key->keyCombination());
    for (QAction* a : actions_)
      if (a->isEnabled() && a->shortcut() == pressed) {
        event->ignore();  // not overridden: the window's shortcut runs
        return true;
      }
    return false;
  }

 private:
  std::vector<QAction*> actions_;
};

QWidget* scrolled(QWidget* w, QWidget* parent) {
  auto* scroll = new QScrollArea(parent);
  scroll->setWidget(w);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* guard = new WheelGuard(scroll);
  for (QWidget* child : w->findChildren<QWidget*>()) {
    if (qobject_cast<QComboBox*>(child) || qobject_cast<QAbstractSpinBox*>(child) || qobject_cast<QSlider*>(child)) {
      child->setFocusPolicy(Qt::StrongFocus);
      child->installEventFilter(guard);
    }
  }
  return scroll;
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
  hover_timer_ = new QTimer(this);
  hover_timer_->setSingleShot(true);
  hover_timer_->setInterval(60);

  tree_ = new QTreeView(this);
  tree_->setModel(&doc_);
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->setEditTriggers(QAbstractItemView::EditKeyPressed | QAbstractItemView::DoubleClicked);
  tree_->header()->setStretchLastSection(true);
  tree_->setColumnWidth(0, 190);
  tree_->setColumnWidth(1, 80);
  panels_ = new QTabWidget(this);
  panels_->addTab(scrolled(image_panel_, this), "Image Meshing");
  panels_->addTab(scrolled(quality_panel_, this), "Quality");
  panels_->addTab(scrolled(hull_panel_, this), "Hull");
  panels_->addTab(scrolled(refine_panel_, this), "Refinement");
  panels_->addTab(scrolled(collision_panel_, this), "Collision");
  charts_ = new QTabWidget(this);
  charts_->addTab(histogram_, "Quality");
  charts_->addTab(angles_, "Angles");
  charts_->addTab(classes_, "Classes");
  charts_->addTab(refine_panel_->charts(), "Refinement");
  QDockWidget* doc_dock = add_dock("Document", "DocumentDock", tree_, Qt::LeftDockWidgetArea);
  QDockWidget* panel_dock = add_dock("Panels", "PanelDock", panels_, Qt::LeftDockWidgetArea);
  panels_->setMinimumWidth(380);  // the Collision panel's three move fields side by side
  QDockWidget* chart_dock = add_dock("Charts", "ChartDock", charts_, Qt::BottomDockWidgetArea);
  splitDockWidget(doc_dock, panel_dock, Qt::Vertical);
  resizeDocks({doc_dock, panel_dock}, {200, 600}, Qt::Vertical);
  resizeDocks({doc_dock}, {440}, Qt::Horizontal);
  resizeDocks({chart_dock}, {300}, Qt::Vertical);
  build_menus();
  build_status_bar();
  wire_jobs();
  restore_settings();

  connect(tree_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] { on_selection_changed(); });
  std::vector<QAction*> view_keys;
  for (const char* name : {"reset_camera", "view_pX", "view_mX", "view_pY", "view_mY", "view_pZ", "view_mZ", "worst", "collide"}) view_keys.push_back(action(name));
  tree_->installEventFilter(new ShortcutsFirst(this, view_keys));
  connect(viewport_, &views::VtkViewport::clicked, this, [this](int x, int y) { on_clicked(x, y); });
  connect(viewport_, &views::VtkViewport::hovered, this, [this](int x, int y) {
    hover_x_ = x;
    hover_y_ = y;
    hover_timer_->start();
  });
  connect(hover_timer_, &QTimer::timeout, this, [this] { on_hovered(hover_x_, hover_y_); });
  for (auto* source : {static_cast<QObject*>(image_panel_), static_cast<QObject*>(quality_panel_), static_cast<QObject*>(ops_), static_cast<QObject*>(refine_panel_)})
    connect(source, SIGNAL(message(QString)), statusBar(), SLOT(showMessage(QString)));
  connect(ops_, &Operations::error, this, &MainWindow::show_error);
  connect(refine_panel_, &RefinePanel::charts_wanted, this, [this] { charts_->setCurrentWidget(refine_panel_->charts()); });
  connect(ops_, &Operations::engine_warnings, this, [this](const QString& w) { job_warnings_ = w; });
  connect(ops_, &Operations::opened, this, [this](const QString& path) { add_recent(path); });
  // A hull with interfaces is coloured by its region pairs (the Hull panel lists them).
  connect(ops_, &Operations::hull_extracted, this, [this](ItemId, ItemId, const HullReport&, const HullPairs& pairs) {
    if (pairs.pairs.size() > 1) action("colour_region")->setChecked(true);
  });
  connect(&doc_, &Document::item_added, this, [this](ItemId id) {
    select_item(id);
    tree_->expandAll();
  });
  // An item removed (deleted, or an undone open or result): its parent is selected when nothing
  // else is, so that its panel and overlay come back; the cell description under the cursor goes.
  connect(&doc_, &Document::item_removed, this, [this](ItemId, ItemId removed_parent) {
    cell_label_->clear();
    if (!selected_item() && doc_.find(removed_parent)) select_item(removed_parent);
    on_selection_changed();
  });
  connect(&doc_, &Document::item_changed, this, [this] { update_actions(); });
  connect(scene_, &Scene::compare_ended, this, [this] { quality_panel_->set_compare(0); });
  on_selection_changed();
}

MainWindow::~MainWindow() {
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

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  connect(add_action(file, "open_image", "Open &Image...", QKeySequence("Ctrl+I")), &QAction::triggered, this, [this] { open_dialog(true); });
  connect(add_action(file, "open_mesh", "&Open Mesh...", QKeySequence::Open), &QAction::triggered, this, [this] { open_dialog(false); });
  recent_menu_ = file->addMenu("Open &Recent");
  file->addSeparator();
  connect(add_action(file, "export_mesh", "&Export Mesh As...", QKeySequence("Ctrl+E")), &QAction::triggered, this, &MainWindow::export_dialog);
  QMenu* chart = file->addMenu("Export &Chart");
  connect(add_action(chart, "export_chart_png", "as PNG..."), &QAction::triggered, this, [this] { export_chart("png"); });
  connect(add_action(chart, "export_chart_svg", "as SVG..."), &QAction::triggered, this, [this] { export_chart("svg"); });
  connect(add_action(chart, "export_chart_csv", "bin counts as CSV..."), &QAction::triggered, this, [this] { export_chart("csv"); });
  connect(add_action(file, "screenshot", "Save &Screenshot...", QKeySequence("Ctrl+Shift+S")), &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Save screenshot", last_dir_ + "/screenshot.png", "PNG image (*.png)");
    if (!path.isEmpty() && !save_screenshot(path)) show_error("Save screenshot", "Cannot write " + path);
  });
  file->addSeparator();
  connect(add_action(file, "quit", "&Quit", QKeySequence::Quit), &QAction::triggered, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  for (const char* name : {"undo", "redo"}) {
    const bool undo = name[0] == 'u';
    QAction* a = undo ? doc_.undo_stack()->createUndoAction(this, "&Undo") : doc_.undo_stack()->createRedoAction(this, "&Redo");
    a->setShortcut(undo ? QKeySequence::Undo : QKeySequence::Redo);
    a->setObjectName(name);
    actions_[name] = a;
    edit->addAction(a);
  }
  edit->addSeparator();
  connect(add_action(edit, "rename", "Re&name Item", QKeySequence("F2")), &QAction::triggered, this, [this] {
    const Item* item = doc_.find(selected_item());
    bool ok = false;
    const QString name = item ? QInputDialog::getText(this, "Rename", "Name", QLineEdit::Normal, item->name, &ok) : QString();
    if (ok) ops_->rename(item->id, name);
  });
  connect(add_action(edit, "duplicate", "&Duplicate Item", QKeySequence("Ctrl+D")), &QAction::triggered, this, [this] { ops_->duplicate(selected_item()); });
  connect(add_action(edit, "delete", "De&lete Item", QKeySequence::Delete), &QAction::triggered, this, [this] { ops_->remove(selected_item()); });
  connect(add_action(edit, "place", "&Place Item...", QKeySequence("Ctrl+T")), &QAction::triggered, this, &MainWindow::place_dialog);
  edit->addSeparator();
  connect(add_action(edit, "preferences", "&Preferences..."), &QAction::triggered, this, [this] {
    if (auto p = ask_preferences(this, preferences_)) {
      preferences_ = *p;
      image_panel_->eyedropper_tolerance = p->eyedropper_tolerance;
      QSettings s;
      s.setValue("eyedropper_tolerance", p->eyedropper_tolerance);
      s.setValue("hover_pick", p->hover_pick);
      s.setValue("confirm_quit", p->confirm_quit);
    }
  });

  build_view_menu(menuBar()->addMenu("&View"));

  QMenu* mesh = menuBar()->addMenu("&Mesh");
  connect(add_action(mesh, "quality", "&Quality", QKeySequence("Ctrl+Shift+Q")), &QAction::triggered, this, [this] {
    show_panel(Panel::Quality);
    action("colour_quality")->trigger();
  });
  connect(add_action(mesh, "classify", "&Classify", QKeySequence("Ctrl+Shift+K")), &QAction::triggered, this, [this] {
    show_panel(Panel::Quality);
    charts_->setCurrentIndex(2);
    action("colour_class")->trigger();
  });
  connect(add_action(mesh, "worst", "Go to &Worst Cell", QKeySequence("Ctrl+G")), &QAction::triggered, quality_panel_, &QualityPanel::go_to_worst);
  connect(add_action(mesh, "hull", "Extract &Hull", QKeySequence("Ctrl+H")), &QAction::triggered, this, [this] {
    show_panel(Panel::Hull);
    hull_panel_->create();
  });
  connect(add_action(mesh, "remesh", "&Remesh with Engine...", QKeySequence("Ctrl+M")), &QAction::triggered, this, &MainWindow::remesh_dialog);
  connect(add_action(mesh, "refine", "Re&fine Quality...", QKeySequence("Ctrl+Shift+R")), &QAction::triggered, this, [this] { show_panel(Panel::Refine); });
  connect(add_action(mesh, "collide", "Collision &Preview of Two Selected Meshes", QKeySequence("Ctrl+Shift+L")), &QAction::triggered, this, [this] {
    std::vector<ItemId> meshes;
    for (ItemId id : selected_items())
      if (const Item* i = doc_.find(id); i && i->mesh) meshes.push_back(id);
    show_panel(Panel::Collision);
    if (meshes.size() == 2) collision_panel_->set_pair(meshes[0], meshes[1]);
  });

  QMenu* help = menuBar()->addMenu("&Help");
  connect(add_action(help, "usage", "&Usage", QKeySequence::HelpContents), &QAction::triggered, this, [this] {
    if (!usage_) usage_ = make_usage_window(this);
    usage_->show();
    usage_->raise();
  });
  connect(add_action(help, "about", "&About Adaptive Mesh Studio"), &QAction::triggered, this, [this] { show_about(this); });
}

void MainWindow::build_view_menu(QMenu* view) {
  connect(add_action(view, "reset_camera", "&Reset Camera", QKeySequence("Home")), &QAction::triggered, scene_, &Scene::reset_camera);
  const char* axes[] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      const QString name = QStringLiteral("view_%1%2").arg(sign > 0 ? "p" : "m").arg(axes[axis]);
      const QString text = QStringLiteral("View from %1%2").arg(sign > 0 ? "+" : "-").arg(axes[axis]);
      connect(add_action(view, name, text, QKeySequence(QStringLiteral("Ctrl+Alt+%1").arg(axis * 2 + (sign > 0 ? 1 : 2)))), &QAction::triggered, this,
              [this, axis, sign] { scene_->view_along(axis, sign); });
    }
  }
  auto toggle = [this, view](const char* name, const QString& text, const char* keys, bool on, auto apply) {
    QAction* a = add_action(view, name, text, QKeySequence(keys));
    a->setCheckable(true);
    a->setChecked(on);
    connect(a, &QAction::toggled, this, apply);
    return a;
  };
  QAction* parallel = toggle("parallel", "&Parallel Projection", "Ctrl+P", false, [this](bool on) { scene_->set_parallel(on); });
  connect(scene_, &Scene::layers_changed, this, [this, parallel] {
    const QSignalBlocker block(parallel);
    parallel->setChecked(scene_->parallel());
  });
  toggle("edges", "Show &Edges", "Ctrl+Shift+E", true, [this](bool on) { scene_->set_edges(on); });
  toggle("wireframe", "&Wireframe", "Ctrl+Shift+W", false, [this](bool on) { scene_->set_wireframe(on); });
  clip_bar_ = addToolBar("Clipping");
  clip_bar_->setObjectName("ClipBar");
  clip_bar_->addWidget(new QLabel(" Clip along ", this));
  clip_axis_ = new QComboBox(this);
  clip_axis_->addItems({"x", "y", "z"});
  clip_bar_->addWidget(clip_axis_);
  clip_slider_ = new QSlider(Qt::Horizontal, this);
  clip_slider_->setRange(0, 100);
  clip_slider_->setValue(50);
  clip_slider_->setMinimumWidth(200);
  clip_slider_->setMaximumWidth(360);
  clip_bar_->addWidget(clip_slider_);
  clip_bar_->hide();
  QAction* clip = toggle("clip", "&Clipping Plane", "Ctrl+Shift+C", false, [this](bool on) {
    clip_bar_->setVisible(on);
    scene_->set_clip(on, clip_axis_->currentIndex(), clip_slider_->value() / 100.0);
  });
  auto apply_clip = [this, clip] { scene_->set_clip(clip->isChecked(), clip_axis_->currentIndex(), clip_slider_->value() / 100.0); };
  connect(clip_axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, apply_clip);
  connect(clip_slider_, &QSlider::valueChanged, this, apply_clip);
  view->addSeparator();
  QMenu* colour = view->addMenu("C&olour By");
  auto* group = new QActionGroup(this);
  const std::pair<views::Colouring, const char*> colourings[] = {{views::Colouring::Solid, "colour_solid"},
                                                                 {views::Colouring::Quality, "colour_quality"},
                                                                 {views::Colouring::Class, "colour_class"},
                                                                 {views::Colouring::ImageColour, "colour_image"},
                                                                 {views::Colouring::Region, "colour_region"}};
  int k = 1;
  for (const auto& [c, name] : colourings) {
    QString label = views::colouring_label(c);
    label[0] = label[0].toUpper();
    QAction* a = add_action(colour, name, label, QKeySequence(QStringLiteral("Ctrl+%1").arg(k++)));
    a->setCheckable(true);
    a->setChecked(c == views::Colouring::Solid);
    group->addAction(a);
    connect(a, &QAction::toggled, this, [this, c = c](bool on) {
      if (on) scene_->set_colouring(c);
    });
  }
  view->addSeparator();
  connect(add_action(view, "compare", "Compare &Two Selected Items", QKeySequence("Ctrl+K")), &QAction::triggered, this, &MainWindow::compare_selected);
  connect(add_action(view, "end_compare", "End Comparison"), &QAction::triggered, this, [this] {
    scene_->end_compare();
    quality_panel_->set_compare(0);
  });
  view->addSeparator();
  docks_menu_ = view->addMenu("&Docks and Toolbars");
  for (QDockWidget* dock : findChildren<QDockWidget*>()) docks_menu_->addAction(dock->toggleViewAction());
}

void MainWindow::build_status_bar() {
  position_label_ = new QLabel(this);
  position_label_->setMinimumWidth(200);
  cell_label_ = new QLabel(this);
  job_label_ = new QLabel(this);
  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(200);
  progress_->setRange(0, 1000);
  progress_->setFormat("%p %");
  progress_->hide();
  cancel_ = new QPushButton("Cancel", this);
  cancel_->setObjectName("cancel_job");
  cancel_->hide();
  connect(cancel_, &QPushButton::clicked, jobs_, &JobRunner::cancel);
  statusBar()->addWidget(position_label_);
  statusBar()->addWidget(cell_label_, 1);
  statusBar()->addPermanentWidget(job_label_);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
}

void MainWindow::wire_jobs() {
  connect(jobs_, &JobRunner::started, this, [this](const QString& title) {
    job_label_->setText(title + "...");
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    progress_->show();
    cancel_->show();
  });
  connect(jobs_, &JobRunner::progressed, this, [this](const QString& stage, double fraction) {
    job_label_->setText(jobs_->title() + (stage.isEmpty() ? QString() : ": " + stage));
    if (fraction < 0) {
      progress_->setRange(0, 0);  // busy: a stage of unknown length
    } else {
      progress_->setRange(0, 1000);
      progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
    }
  });
  connect(jobs_, &JobRunner::idle, this, [this] {
    progress_->hide();
    cancel_->hide();
    job_label_->clear();
  });
  connect(jobs_, &JobRunner::succeeded, this, [this](const QString& title, double seconds) {
    QString text = QStringLiteral("%1: done in %2 s").arg(title).arg(seconds, 0, 'f', 2);
    const bool warned = !job_warnings_.isEmpty();
    if (warned) text += " (warning: " + job_warnings_ + ")";
    job_warnings_.clear();
    statusBar()->showMessage(text, warned ? 20000 : 8000);
  });
  connect(jobs_, &JobRunner::cancelled, this, [this](const QString& title) { statusBar()->showMessage(title + ": cancelled; the document is unchanged", 8000); });
  connect(jobs_, &JobRunner::failed, this, [this](const QString& title, const QString& why) { show_error(title, why); });
}

void MainWindow::restore_settings() {
  QSettings s;
  recent_ = s.value("recent").toStringList();
  last_dir_ = s.value("last_dir").toString();
  preferences_.hover_pick = s.value("hover_pick", true).toBool();
  preferences_.confirm_quit = s.value("confirm_quit", true).toBool();
  preferences_.eyedropper_tolerance = s.value("eyedropper_tolerance", 2.0).toDouble();
  image_panel_->eyedropper_tolerance = preferences_.eyedropper_tolerance;
  image::ImageMeshParams& d = ops_->image_defaults;
  d.threshold_percent = s.value("image/threshold", d.threshold_percent).toDouble();
  d.thinning_iterations = s.value("image/thinning", d.thinning_iterations).toInt();
  if (s.value("image/mode").toString() == "holes") d.remesh.mode = image::FillMode::Holes;
  if (s.contains("geometry")) restoreGeometry(s.value("geometry").toByteArray());
  if (s.contains("state")) restoreState(s.value("state").toByteArray());
  clip_bar_->setVisible(false);  // shown with View > Clipping Plane only
  update_recent_menu();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  const auto unsaved = ops_->unsaved_items();
  if (preferences_.confirm_quit && !unsaved.empty()) {
    QStringList names;
    for (ItemId id : unsaved) names << doc_.find(id)->name;
    const auto answer = QMessageBox::question(this, "Quit", QStringLiteral("%1 result(s) made in this session were not exported:\n%2\n\nQuit anyway?")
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
  s.setValue("recent", recent_);
  s.setValue("last_dir", last_dir_);
  if (const Item* item = doc_.find(image_panel_->item())) {
    s.setValue("image/threshold", item->params.threshold_percent);
    s.setValue("image/thinning", item->params.thinning_iterations);
    s.setValue("image/mode", q(image::fill_mode_name(item->params.remesh.mode)));
  }
  if (usage_) usage_->close();  // the last window: the application quits with this one
  jobs_->cancel();
  jobs_->wait();
  event->accept();
}

void MainWindow::add_recent(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  recent_.removeAll(absolute);
  recent_.prepend(absolute);
  while (recent_.size() > 10) recent_.removeLast();
  last_dir_ = QFileInfo(absolute).absolutePath();
  QSettings().setValue("recent", recent_);
  update_recent_menu();
}

void MainWindow::update_recent_menu() {
  recent_menu_->clear();
  for (const QString& path : recent_) connect(recent_menu_->addAction(path), &QAction::triggered, this, [this, path] { ops_->open_file(path); });
  recent_menu_->setEnabled(!recent_.isEmpty());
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
  if (index.isValid()) tree_->selectionModel()->setCurrentIndex(index, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

void MainWindow::show_panel(Panel panel) { panels_->setCurrentIndex(static_cast<int>(panel)); }
Panel MainWindow::current_panel() const { return static_cast<Panel>(panels_->currentIndex()); }

// Every panel, chart and action follows the selection; the panel in front is one that applies to it.
void MainWindow::on_selection_changed() {
  const ItemId id = selected_item();
  const Item* item = doc_.find(id);
  image_panel_->set_item(id);
  quality_panel_->set_item(item && item->kind == ItemKind::Mesh ? id : 0);
  hull_panel_->set_item(id);
  refine_panel_->set_item(id);
  scene_->set_active(id);
  if (item) {
    const bool image_applies = image_panel_->item() != 0;
    const bool quality_applies = quality_panel_->item() != 0;
    const bool hull_applies = hull_panel_->item() != 0;
    const Panel now = current_panel();
    const bool current_applies = (now == Panel::Image && image_applies) || (now == Panel::Quality && quality_applies) || (now == Panel::Hull && hull_applies) ||
                                 (now == Panel::Refine && refine_panel_->item() != 0);
    if (!current_applies) {
      if (item->kind == ItemKind::Image) show_panel(Panel::Image);
      else if (quality_applies) show_panel(Panel::Quality);
      else if (hull_applies) show_panel(Panel::Hull);
    }
    if (item->mesh && item->mesh->find_vertex_attribute("color") && scene_->colouring() == views::Colouring::Solid) action("colour_image")->setChecked(true);
  }
  update_actions();
}

void MainWindow::update_actions() {
  const Item* item = doc_.find(selected_item());
  const bool mesh = item && item->mesh;
  for (const char* name : {"export_mesh", "quality", "classify", "place"}) action(name)->setEnabled(name[0] == 'p' ? item != nullptr : mesh);
  action("worst")->setEnabled(quality_panel_->item() != 0);
  action("hull")->setEnabled(hull_panel_->item() != 0);
  action("refine")->setEnabled(refine_panel_->item() != 0);
  action("remesh")->setEnabled(mesh && item->mesh->dimension == 3 && item->mesh->cell_dimension >= 2);
  for (const char* name : {"rename", "duplicate", "delete"}) action(name)->setEnabled(item != nullptr);
  int meshes = 0;
  for (ItemId id : selected_items())
    if (const Item* i = doc_.find(id); i && i->mesh) ++meshes;
  action("compare")->setEnabled(meshes == 2);
  action("collide")->setEnabled(meshes == 2);
  action("end_compare")->setEnabled(scene_->comparing());
}

void MainWindow::on_clicked(int x, int y) {
  if (image_panel_->eyedropper_armed()) {
    vtkRenderer* r = viewport_->renderer();
    r->SetDisplayPoint(x, y, 0);
    r->DisplayToWorld();
    double world[4];
    r->GetWorldPoint(world);
    if (world[3] != 0) image_panel_->pick_colour_at(world[0] / world[3], world[1] / world[3]);
    return;
  }
  if (auto p = scene_->pick(x, y)) {
    quality_panel_->cell_picked(p->item, p->cell);
    cell_label_->setText(quality_panel_->describe(p->item, p->cell));
  } else {
    quality_panel_->clear_highlight();
  }
}

void MainWindow::on_hovered(int x, int y) {
  vtkRenderer* r = viewport_->renderer();
  std::array<double, 3> position{};
  QString cell_text;
  if (auto p = preferences_.hover_pick ? scene_->pick(x, y) : std::nullopt) {
    position = p->position;
    cell_text = quality_panel_->describe(p->item, p->cell);
  } else {
    r->SetDisplayPoint(x, y, 0.5);
    r->DisplayToWorld();
    double world[4];
    r->GetWorldPoint(world);
    if (world[3] != 0)
      for (int k = 0; k < 3; ++k) position[static_cast<std::size_t>(k)] = world[k] / world[3];
  }
  position_label_->setText(QStringLiteral("x %1  y %2  z %3").arg(position[0], 0, 'g', 5).arg(position[1], 0, 'g', 5).arg(position[2], 0, 'g', 5));
  cell_label_->setText(cell_text);
}

}  // namespace amesh::app
