#include "app/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTextBrowser>
#include <QTimer>
#include <QToolBar>
#include <QTreeView>
#include <QVBoxLayout>
#include <QCheckBox>

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <vtkVersion.h>

#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/hull.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/engines/versions.h"

namespace amesh::app {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }
QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

// Adds OK and Cancel to a form dialog and runs it; true when accepted.
bool run_dialog(QDialog& dialog, QFormLayout* form) {
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  return dialog.exec() == QDialog::Accepted;
}

bool is_mesh_path(const QString& path) {
  try {
    io::format_for_path(path.toStdString());
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("Adaptive Mesh Studio");
  setAcceptDrops(true);
  viewport_ = new views::VtkViewport(this);
  setCentralWidget(viewport_);
  scene_ = new Scene(&doc_, viewport_, this);
  jobs_ = new JobRunner(this);
  histogram_ = new views::BarChart(this);
  angles_ = new views::BarChart(this);
  classes_ = new views::BarChart(this);
  image_panel_ = new ImagePanel(&doc_, scene_, jobs_, this);
  quality_panel_ = new QualityPanel(&doc_, scene_, histogram_, angles_, classes_, this);
  hover_timer_ = new QTimer(this);
  hover_timer_->setSingleShot(true);
  hover_timer_->setInterval(60);
  build_docks();
  build_menus();
  build_status_bar();
  restore_settings();

  connect(viewport_, &views::VtkViewport::clicked, this, &MainWindow::on_clicked);
  connect(viewport_, &views::VtkViewport::hovered, this, [this](int x, int y) {
    hover_x_ = x;
    hover_y_ = y;
    hover_timer_->start();
  });
  connect(hover_timer_, &QTimer::timeout, this, [this] { on_hovered(hover_x_, hover_y_); });
  connect(image_panel_, &ImagePanel::message, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(quality_panel_, &QualityPanel::message, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(&doc_, &Document::item_added, this, [this](ItemId id) {
    select_item(id);
    tree_->expandAll();
  });
  connect(&doc_, &Document::item_removed, this, [this] { on_selection_changed(); });
  connect(jobs_, &JobRunner::started, this, [this](const QString& title) {
    job_label_->setText(title + "...");
    progress_->setRange(0, 0);
    progress_->show();
    cancel_->show();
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
  connect(jobs_, &JobRunner::cancelled, this, [this](const QString& title) {
    statusBar()->showMessage(title + ": cancelled; the document is unchanged", 8000);
  });
  connect(jobs_, &JobRunner::failed, this, [this](const QString& title, const QString& why) { show_error(title, why); });
}

MainWindow::~MainWindow() {
  jobs_->cancel();
  jobs_->wait();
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

void MainWindow::build_docks() {
  tree_ = new QTreeView(this);
  tree_->setModel(&doc_);
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->setEditTriggers(QAbstractItemView::EditKeyPressed | QAbstractItemView::DoubleClicked);
  tree_->header()->setStretchLastSection(true);
  tree_->setColumnWidth(0, 190);
  tree_->setColumnWidth(1, 80);
  connect(tree_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] { on_selection_changed(); });
  auto* doc_dock = new QDockWidget("Document", this);
  doc_dock->setObjectName("DocumentDock");
  doc_dock->setWidget(tree_);
  addDockWidget(Qt::LeftDockWidgetArea, doc_dock);

  panels_ = new QTabWidget(this);
  auto wrap = [this](QWidget* w) {
    auto* scroll = new QScrollArea(this);
    scroll->setWidget(w);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    return scroll;
  };
  panels_->addTab(wrap(image_panel_), "Image Meshing");
  panels_->addTab(wrap(quality_panel_), "Quality");
  auto* panel_dock = new QDockWidget("Panels", this);
  panel_dock->setObjectName("PanelDock");
  panel_dock->setWidget(panels_);
  addDockWidget(Qt::LeftDockWidgetArea, panel_dock);
  splitDockWidget(doc_dock, panel_dock, Qt::Vertical);
  resizeDocks({doc_dock, panel_dock}, {200, 600}, Qt::Vertical);
  resizeDocks({doc_dock}, {440}, Qt::Horizontal);

  charts_ = new QTabWidget(this);
  charts_->addTab(histogram_, "Quality");
  charts_->addTab(angles_, "Angles");
  charts_->addTab(classes_, "Classes");
  auto* chart_dock = new QDockWidget("Charts", this);
  chart_dock->setObjectName("ChartDock");
  chart_dock->setWidget(charts_);
  addDockWidget(Qt::BottomDockWidgetArea, chart_dock);
  resizeDocks({chart_dock}, {300}, Qt::Vertical);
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
  QAction* undo = doc_.undo_stack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  undo->setObjectName("undo");
  actions_["undo"] = undo;
  edit->addAction(undo);
  QAction* redo = doc_.undo_stack()->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  redo->setObjectName("redo");
  actions_["redo"] = redo;
  edit->addAction(redo);
  edit->addSeparator();
  connect(add_action(edit, "rename", "Re&name Item", QKeySequence("F2")), &QAction::triggered, this, [this] {
    const ItemId id = selected_item();
    if (const Item* item = doc_.find(id)) {
      bool ok = false;
      const QString name = QInputDialog::getText(this, "Rename", "Name", QLineEdit::Normal, item->name, &ok);
      if (ok) doc_.rename_item(id, name);
    }
  });
  connect(add_action(edit, "duplicate", "&Duplicate Item", QKeySequence("Ctrl+D")), &QAction::triggered, this, [this] {
    if (selected_item()) doc_.duplicate_item(selected_item());
  });
  connect(add_action(edit, "delete", "De&lete Item", QKeySequence::Delete), &QAction::triggered, this, [this] {
    if (selected_item()) doc_.remove_item(selected_item());
  });
  edit->addSeparator();
  connect(add_action(edit, "preferences", "&Preferences..."), &QAction::triggered, this, &MainWindow::preferences);

  QMenu* view = menuBar()->addMenu("&View");
  connect(add_action(view, "reset_camera", "&Reset Camera", QKeySequence("Home")), &QAction::triggered, this, [this] { scene_->reset_camera(); });
  const char* axes[] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      const QString name = QStringLiteral("view_%1%2").arg(sign > 0 ? "p" : "m").arg(axes[axis]);
      const QString text = QStringLiteral("View from %1%2").arg(sign > 0 ? "+" : "-").arg(axes[axis]);
      const int key = axis * 2 + (sign > 0 ? 1 : 2);
      connect(add_action(view, name, text, QKeySequence(QStringLiteral("Ctrl+Alt+%1").arg(key))), &QAction::triggered, this,
              [this, axis, sign] { scene_->view_along(axis, sign); });
    }
  }
  QAction* parallel = add_action(view, "parallel", "&Parallel Projection", QKeySequence("Ctrl+P"));
  parallel->setCheckable(true);
  connect(parallel, &QAction::toggled, this, [this](bool on) { scene_->set_parallel(on); });
  connect(scene_, &Scene::layers_changed, this, [this, parallel] {
    const QSignalBlocker block(parallel);
    parallel->setChecked(scene_->parallel());
  });
  QAction* edges = add_action(view, "edges", "Show &Edges", QKeySequence("Ctrl+Shift+E"));
  edges->setCheckable(true);
  edges->setChecked(true);
  connect(edges, &QAction::toggled, this, [this](bool on) { scene_->set_edges(on); });
  QAction* wire = add_action(view, "wireframe", "&Wireframe", QKeySequence("Ctrl+Shift+W"));
  wire->setCheckable(true);
  connect(wire, &QAction::toggled, this, [this](bool on) { scene_->set_wireframe(on); });
  QAction* clip = add_action(view, "clip", "&Clipping Plane", QKeySequence("Ctrl+Shift+C"));
  clip->setCheckable(true);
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
    QAction* a = add_action(colour, name, QString(views::colouring_label(c)).replace(0, 1, QString(views::colouring_label(c))[0].toUpper()),
                            QKeySequence(QStringLiteral("Ctrl+%1").arg(k++)));
    a->setCheckable(true);
    a->setChecked(c == views::Colouring::Solid);
    group->addAction(a);
    connect(a, &QAction::triggered, this, [this, c = c] { scene_->set_colouring(c); });
  }
  view->addSeparator();
  connect(add_action(view, "compare", "Compare &Two Selected Items", QKeySequence("Ctrl+K")), &QAction::triggered, this, &MainWindow::compare_selected);
  connect(add_action(view, "end_compare", "End Comparison"), &QAction::triggered, this, [this] {
    scene_->end_compare();
    quality_panel_->set_compare(0);
  });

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
  auto apply_clip = [this, clip] { scene_->set_clip(clip->isChecked(), clip_axis_->currentIndex(), clip_slider_->value() / 100.0); };
  connect(clip, &QAction::toggled, this, [this, apply_clip](bool on) {
    clip_bar_->setVisible(on);
    apply_clip();
  });
  connect(clip_axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, apply_clip);
  connect(clip_slider_, &QSlider::valueChanged, this, apply_clip);

  QMenu* mesh = menuBar()->addMenu("&Mesh");
  connect(add_action(mesh, "quality", "&Quality", QKeySequence("Ctrl+Shift+Q")), &QAction::triggered, this, [this] {
    panels_->setCurrentIndex(1);
    scene_->set_colouring(views::Colouring::Quality);
    if (QAction* a = action("colour_quality")) a->setChecked(true);
  });
  connect(add_action(mesh, "classify", "&Classify", QKeySequence("Ctrl+Shift+K")), &QAction::triggered, this, [this] {
    panels_->setCurrentIndex(1);
    charts_->setCurrentIndex(2);
    scene_->set_colouring(views::Colouring::Class);
    if (QAction* a = action("colour_class")) a->setChecked(true);
  });
  connect(add_action(mesh, "worst", "Go to &Worst Cell", QKeySequence("Ctrl+G")), &QAction::triggered, this, [this] { quality_panel_->go_to_worst(); });
  connect(add_action(mesh, "hull", "Extract &Hull", QKeySequence("Ctrl+H")), &QAction::triggered, this, &MainWindow::extract_hull);
  connect(add_action(mesh, "remesh", "&Remesh with Engine...", QKeySequence("Ctrl+M")), &QAction::triggered, this, &MainWindow::remesh_dialog);

  QMenu* help = menuBar()->addMenu("&Help");
  connect(add_action(help, "usage", "&Usage", QKeySequence::HelpContents), &QAction::triggered, this, &MainWindow::usage);
  connect(add_action(help, "about", "&About Adaptive Mesh Studio"), &QAction::triggered, this, &MainWindow::about);
}

void MainWindow::build_status_bar() {
  position_label_ = new QLabel(this);
  position_label_->setMinimumWidth(200);
  cell_label_ = new QLabel(this);
  job_label_ = new QLabel(this);
  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(160);
  progress_->hide();
  cancel_ = new QPushButton("Cancel", this);
  cancel_->setObjectName("cancel_job");
  cancel_->hide();
  connect(cancel_, &QPushButton::clicked, this, [this] { jobs_->cancel(); });
  statusBar()->addWidget(position_label_);
  statusBar()->addWidget(cell_label_, 1);
  statusBar()->addPermanentWidget(job_label_);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
}

void MainWindow::restore_settings() {
  QSettings s;
  recent_ = s.value("recent").toStringList();
  last_dir_ = s.value("last_dir").toString();
  hover_pick_ = s.value("hover_pick", true).toBool();
  image_panel_->eyedropper_tolerance = s.value("eyedropper_tolerance", 2.0).toDouble();
  if (s.contains("geometry")) restoreGeometry(s.value("geometry").toByteArray());
  if (s.contains("state")) restoreState(s.value("state").toByteArray());
  clip_bar_->setVisible(false);  // shown with View > Clipping Plane only
  update_recent_menu();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings s;
  s.setValue("geometry", saveGeometry());
  s.setValue("state", saveState());
  s.setValue("recent", recent_);
  s.setValue("last_dir", last_dir_);
  if (const Item* item = doc_.find(image_panel_->item())) {
    s.setValue("image/threshold", item->params.threshold_percent);
    s.setValue("image/thinning", item->params.thinning_iterations);
    s.setValue("image/mode", QString::fromUtf8(std::string(image::fill_mode_name(item->params.remesh.mode)).c_str()));
  }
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
  for (const QString& path : recent_) connect(recent_menu_->addAction(path), &QAction::triggered, this, [this, path] { open_file(path); });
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

void MainWindow::open_file(const QString& path) {
  const bool mesh = is_mesh_path(path);
  const std::string file = path.toStdString();
  QSettings s;
  image::ImageMeshParams defaults;
  defaults.threshold_percent = s.value("image/threshold", defaults.threshold_percent).toDouble();
  defaults.thinning_iterations = s.value("image/thinning", defaults.thinning_iterations).toInt();
  if (s.value("image/mode").toString() == "holes") defaults.remesh.mode = image::FillMode::Holes;
  const bool started = jobs_->start("Opening " + QFileInfo(path).fileName(), [this, mesh, file, path, defaults](const engines::CancelFlag&) -> JobRunner::Apply {
    Item item;
    item.name = QFileInfo(path).fileName();
    item.source = QFileInfo(path).absoluteFilePath();
    if (mesh) {
      item.kind = ItemKind::Mesh;
      item.mesh = std::make_shared<const Mesh>(io::read_mesh(file));
    } else {
      item.kind = ItemKind::Image;
      item.image = std::make_shared<const image::Image>(io::read_image(file));
      item.params = defaults;
    }
    return [this, item, path] {
      doc_.add_item(item, "Open " + item.name);
      add_recent(path);
      if (item.kind == ItemKind::Image) panels_->setCurrentIndex(0);
    };
  });
  if (!started) show_error("Open", "Another job is running; cancel it or wait.");
}

void MainWindow::open_dialog(bool images) {
  QString filter;
  if (images) {
    QStringList patterns;
    for (const std::string& e : io::image_extensions()) patterns << "*" + q(e);
    filter = "Images (" + patterns.join(' ') + ");;All files (*)";
  } else {
    QStringList patterns;
    for (const auto& f : io::mesh_formats()) patterns << "*" + q(f.extension);
    patterns.removeDuplicates();
    filter = "Meshes (" + patterns.join(' ') + " *.ele *.face);;All files (*)";
  }
  const QString path = QFileDialog::getOpenFileName(this, images ? "Open image" : "Open mesh", last_dir_, filter);
  if (!path.isEmpty()) open_file(path);
}

void MainWindow::export_mesh(ItemId id, const QString& path, const QString& filter) {
  const Item* item = doc_.find(id);
  if (!item || !item->mesh) throw InvalidArgumentError("select a mesh item to export");
  std::optional<io::MeshFormat> format;
  for (const auto& f : io::mesh_formats())
    if (filter.startsWith(q(f.description))) format = f.format;
  Mesh copy = *item->mesh;
  // The quality and class of every cell travel with the mesh where the format holds attributes.
  if (const QualitySummary* s = quality_panel_->item() == id ? quality_panel_->summary() : nullptr) {
    const std::vector<double> values = cell_quality(copy, s->measure);
    copy.set_cell_attribute({std::string("quality_") + std::string(measure_name(s->measure)), 1, values});
  }
  io::write_mesh(copy, path.toStdString(), format);
}

void MainWindow::export_dialog() {
  const Item* item = selected_mesh("Export mesh", "Select a mesh item in the document first.");
  if (!item) return;
  const ItemId id = item->id;
  QStringList filters;
  for (const auto& f : io::mesh_formats()) filters << QStringLiteral("%1 (*%2)").arg(q(f.description), q(f.extension));
  QString selected = filters.front();
  QString path = QFileDialog::getSaveFileName(this, "Export mesh", last_dir_ + "/" + QFileInfo(item->name).completeBaseName() + ".vtu",
                                              filters.join(";;"), &selected);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) {
    const int star = selected.indexOf("*.");
    if (star >= 0) path += selected.mid(star + 1, selected.indexOf(')', star) - star - 1);
  }
  try {
    export_mesh(id, path, selected);
    add_recent(path);
    statusBar()->showMessage("Exported " + path, 8000);
  } catch (const std::exception& e) {
    show_error("Export mesh", QString::fromUtf8(e.what()));
  }
}

void MainWindow::export_chart(const QString& kind) {
  auto* chart = qobject_cast<views::BarChart*>(charts_->currentWidget());
  if (!chart || chart->categories().isEmpty()) {
    show_error("Export chart", "The chart is empty: select a mesh first.");
    return;
  }
  const QString filter = kind == "png" ? "PNG image (*.png)" : kind == "svg" ? "SVG drawing (*.svg)" : "CSV table (*.csv)";
  QString path = QFileDialog::getSaveFileName(this, "Export chart", last_dir_ + "/chart." + kind, filter);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += "." + kind;
  const bool ok = kind == "png" ? chart->save_png(path) : kind == "svg" ? chart->save_svg(path) : chart->save_csv(path);
  if (!ok) show_error("Export chart", "Cannot write " + path);
}

bool MainWindow::save_screenshot(const QString& path) {
  QApplication::processEvents();
  // The window, with the viewport's OpenGL framebuffer drawn in (QWidget::grab does not always
  // include it).
  QPixmap shot = grab();
  const QImage gl = viewport_->snapshot();
  QPainter painter(&shot);
  painter.drawImage(QRect(viewport_->mapTo(this, QPoint(0, 0)), viewport_->size()), gl);
  painter.end();
  return shot.save(path, "PNG");
}

const Item* MainWindow::selected_mesh(const QString& action, const QString& hint) {
  const Item* item = doc_.find(selected_item());
  if (!item || !item->mesh) {
    show_error(action, hint);
    return nullptr;
  }
  return item;
}

ItemId MainWindow::selected_item() const {
  const QModelIndex index = tree_->selectionModel()->currentIndex();
  if (index.isValid() && tree_->selectionModel()->isSelected(index.siblingAtColumn(0))) return doc_.id_of(index);
  const auto rows = tree_->selectionModel()->selectedRows();
  return rows.isEmpty() ? 0 : doc_.id_of(rows.front());
}

void MainWindow::select_item(ItemId id) {
  const QModelIndex index = doc_.index_of(id);
  if (!index.isValid()) return;
  tree_->selectionModel()->setCurrentIndex(index, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

void MainWindow::on_selection_changed() {
  const ItemId id = selected_item();
  image_panel_->set_item(id);
  const Item* item = doc_.find(id);
  if (item && item->kind == ItemKind::Mesh) {
    quality_panel_->set_item(id);
    if (item->mesh && item->mesh->find_vertex_attribute("color") && scene_->colouring() == views::Colouring::Solid) {
      scene_->set_colouring(views::Colouring::ImageColour);
      if (QAction* a = action("colour_image")) a->setChecked(true);
    }
  }
}

void MainWindow::on_clicked(int x, int y, Qt::KeyboardModifiers) {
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
  if (auto p = hover_pick_ ? scene_->pick(x, y) : std::nullopt) {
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

void MainWindow::extract_hull() {
  const Item* item = selected_mesh("Extract hull", "Select a mesh item first.");
  if (!item) return;
  const ItemId id = item->id;
  auto mesh = item->mesh;
  const QString name = item->name;
  jobs_->start("Extracting the hull of " + name, [this, mesh, id, name](const engines::CancelFlag&) -> JobRunner::Apply {
    auto faces = std::make_shared<const Mesh>(hull(*mesh));
    return [this, faces, id, name] {
      Item h;
      h.kind = ItemKind::Mesh;
      h.parent = doc_.find(id) ? id : 0;
      h.name = "hull of " + name;
      h.source = "boundary faces of " + name;
      h.mesh = faces;
      doc_.add_item(h, "Extract hull of " + name);
    };
  });
}

void MainWindow::remesh_dialog() {
  const Item* item = selected_mesh("Remesh", "Select a tetrahedral mesh or a closed surface first.");
  if (!item) return;
  const ItemId id = item->id;
  QDialog dialog(this);
  dialog.setWindowTitle("Remesh " + item->name);
  auto* form = new QFormLayout(&dialog);
  auto* engine = new QComboBox(&dialog);
  for (const std::string& name : engines::engine_names())
    if (engines::make_engine(name)->capabilities().dimension == 3) engine->addItem(q(name));
  form->addRow("Engine", engine);
  auto* radius_edge = new QDoubleSpinBox(&dialog);
  radius_edge->setRange(0, 100);
  radius_edge->setValue(2.0);
  radius_edge->setSpecialValueText("off");
  form->addRow("Radius-edge ratio", radius_edge);
  auto* max_volume = new QDoubleSpinBox(&dialog);
  max_volume->setDecimals(6);
  max_volume->setRange(0, 1e12);
  max_volume->setSpecialValueText("off");
  form->addRow("Maximum volume", max_volume);
  auto* min_dihedral = new QDoubleSpinBox(&dialog);
  min_dihedral->setRange(0, 70);
  min_dihedral->setSpecialValueText("off");
  form->addRow("Minimum dihedral angle", min_dihedral);
  auto* split = new QCheckBox("Steiner points on the boundary allowed", &dialog);
  split->setChecked(true);
  form->addRow(split);
  if (!run_dialog(dialog, form)) return;
  engines::MeshRequest request;
  request.radius_edge = radius_edge->value();
  request.max_size = max_volume->value();
  request.min_dihedral = min_dihedral->value();
  request.split_boundary = split->isChecked();
  remesh(id, engine->currentText().toStdString(), request);
}

void MainWindow::remesh(ItemId id, const std::string& engine_name, const engines::MeshRequest& request) {
  const Item* item = doc_.find(id);
  if (!item || !item->mesh) return;
  auto mesh = item->mesh;
  const QString name = item->name;
  jobs_->start(QStringLiteral("Remeshing %1 with %2").arg(name, q(engine_name)),
               [this, mesh, request, engine_name, id, name](const engines::CancelFlag& cancel) -> JobRunner::Apply {
                 auto result = std::make_shared<engines::MeshResult>(engines::remesh(*mesh, request, engine_name, name.toStdString(), &cancel));
                 return [this, result, id, name, engine_name] {
                   Item r;
                   r.kind = ItemKind::Mesh;
                   r.parent = doc_.find(id) ? id : 0;
                   r.name = QStringLiteral("%1 remeshed (%2)").arg(name, q(engine_name));
                   r.source = q(result->report.engine + ": " + result->report.options);
                   QStringList warnings;
                   for (const std::string& w : result->report.warnings) warnings << q(w);
                   if (!warnings.isEmpty()) r.source += "\nwarnings: " + warnings.join("; ");
                   job_warnings_ = warnings.join("; ");
                   r.mesh = std::make_shared<const Mesh>(std::move(result->mesh));
                   doc_.add_item(r, "Remesh " + name);
                 };
               });
}

void MainWindow::compare_selected() {
  const auto rows = tree_->selectionModel()->selectedRows();
  std::vector<ItemId> meshes;
  for (const QModelIndex& row : rows)
    if (const Item* item = doc_.find(doc_.id_of(row)); item && item->mesh) meshes.push_back(item->id);
  if (meshes.size() != 2) {
    show_error("Compare", "Select exactly two mesh items (Ctrl+click in the document).");
    return;
  }
  scene_->compare(meshes[0], meshes[1]);
  quality_panel_->set_item(meshes[0]);
  quality_panel_->set_compare(meshes[1]);
}

void MainWindow::preferences() {
  QDialog dialog(this);
  dialog.setWindowTitle("Preferences");
  auto* form = new QFormLayout(&dialog);
  auto* tolerance = new QDoubleSpinBox(&dialog);
  tolerance->setRange(0, 100);
  tolerance->setSuffix(" %");
  tolerance->setValue(image_panel_->eyedropper_tolerance);
  form->addRow("Eyedropper tolerance", tolerance);
  auto* hover = new QCheckBox("Describe the cell under the cursor", &dialog);
  hover->setChecked(hover_pick_);
  form->addRow(hover);
  if (!run_dialog(dialog, form)) return;
  image_panel_->eyedropper_tolerance = tolerance->value();
  hover_pick_ = hover->isChecked();
  QSettings s;
  s.setValue("eyedropper_tolerance", tolerance->value());
  s.setValue("hover_pick", hover_pick_);
}

void MainWindow::about() {
  const QString text = QStringLiteral(
                           "<h3>Adaptive Mesh Studio %1</h3><p>Image meshing, mesh quality, hull extraction and remeshing.</p>"
                           "<p>Qt %2<br>VTK %3<br>CGAL %4<br>TetGen %5<br>OpenImageIO %6</p><p>AGPL-3.0-or-later.</p>")
                           .arg(q(engines::amesh_version()), qVersion(), vtkVersion::GetVTKVersion(), q(engines::cgal_version()), q(engines::tetgen_version()),
                                q(io::image_library_version()));
  QMessageBox::about(this, "About Adaptive Mesh Studio", text);
}

void MainWindow::usage() {
  auto* browser = new QTextBrowser;
  browser->setAttribute(Qt::WA_DeleteOnClose);
  browser->setWindowTitle("Adaptive Mesh Studio: usage");
  browser->resize(640, 560);
  browser->setHtml(
      "<h2>Adaptive Mesh Studio</h2>"
      "<h3>Viewing</h3><ul><li>Left drag: rotate; middle drag or Shift+left drag: pan; wheel or right drag: zoom.</li>"
      "<li>Click a cell: select it; its quality, class and angles appear in the status bar and its bars light up in the charts.</li>"
      "<li>View menu: reset the camera (Home), look along an axis, parallel projection (automatic for 2D), edges, wireframe, "
      "a clipping plane that keeps whole cells (so the inside of a tetrahedral mesh shows), colouring, side-by-side comparison of "
      "two selected items with one camera.</li></ul>"
      "<h3>Image meshing</h3><ol><li>File &gt; Open Image (or drop an image on the window).</li>"
      "<li>Move the threshold: the red dots are the important vertices (pixels where a colour channel changes by more than the "
      "threshold, percent of 256). Thinning peels thick transitions symmetrically.</li>"
      "<li>Ignore colours: Add..., or Pick in view and click the image. Transparent pixels are ignored by default.</li>"
      "<li>With live preview on, the remeshed result is drawn in blue shortly after each change. Create mesh adds it to the "
      "document.</li></ol>"
      "<h3>Quality</h3><ul><li>Choose the measure; the histogram, the angle histogram and the class chart follow the selected "
      "mesh.</li><li>Click a bar or drag across bars to highlight those cells; click a class bar to highlight the class (with the "
      "minimum degree). Highlight cells under a threshold, or classes of a minimum degree (e.g. slivers of 90 % and above).</li>"
      "<li>Go to worst cell (Ctrl+G) flies to it.</li></ul>"
      "<h3>Meshes</h3><ul><li>Mesh &gt; Extract Hull and Remesh with Engine (TetGen or CGAL) add results under their input.</li>"
      "<li>Long jobs run in the background; Cancel in the status bar stops them and leaves the document as it was.</li>"
      "<li>Everything that changes the document can be undone (Ctrl+Z).</li></ul>");
  browser->show();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  // One job at a time: open the files one after another.
  auto queue = std::make_shared<QStringList>(paths);
  auto next = std::make_shared<std::function<void()>>();
  *next = [this, queue, next] {
    if (queue->isEmpty()) return;
    const QString path = queue->takeFirst();
    open_file(path);
    QMetaObject::Connection* c = new QMetaObject::Connection;
    *c = connect(jobs_, &JobRunner::idle, this, [this, c, next] {
      disconnect(*c);
      delete c;
      QTimer::singleShot(0, this, [next] { (*next)(); });
    });
  };
  (*next)();
  event->acceptProposedAction();
}

}  // namespace amesh::app
