// MainWindow's menus: every action with its object name (the tests and the scripted options
// trigger them by name), shortcut and the operation or panel it calls.
#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenuBar>
#include <QSettings>
#include <QTabWidget>

#include "app/main_window.h"

namespace amesh::app {

void MainWindow::build_menus() {
  build_file_menu(menuBar()->addMenu("&File"));
  build_edit_menu(menuBar()->addMenu("&Edit"));
  build_view_menu(menuBar()->addMenu("&View"));
  build_mesh_menu(menuBar()->addMenu("&Mesh"));
  build_help_menu(menuBar()->addMenu("&Help"));
}

void MainWindow::build_file_menu(QMenu* file) {
  connect(add_action(file, "open_image", "Open &Image...", QKeySequence("Ctrl+I")), &QAction::triggered, this,
          [this] { open_dialog(true); });
  connect(add_action(file, "open_mesh", "&Open Mesh...", QKeySequence::Open), &QAction::triggered, this,
          [this] { open_dialog(false); });
  recent_ = new RecentFiles(
      file->addMenu("Open &Recent"), [this](const QString& path) { ops_->open_file(path); }, this);
  file->addSeparator();
  connect(add_action(file, "export_mesh", "&Export Mesh As...", QKeySequence("Ctrl+E")), &QAction::triggered, this,
          &MainWindow::export_dialog);
  QMenu* chart = file->addMenu("Export &Chart");
  connect(add_action(chart, "export_chart_png", "as PNG..."), &QAction::triggered, this,
          [this] { export_chart("png"); });
  connect(add_action(chart, "export_chart_svg", "as SVG..."), &QAction::triggered, this,
          [this] { export_chart("svg"); });
  connect(add_action(chart, "export_chart_csv", "bin counts as CSV..."), &QAction::triggered, this,
          [this] { export_chart("csv"); });
  connect(add_action(file, "export_cells", "Export Cell &Table as CSV..."), &QAction::triggered, this,
          &MainWindow::export_cell_table);
  connect(add_action(file, "screenshot", "Save &Screenshot...", QKeySequence("Ctrl+Shift+S")), &QAction::triggered,
          this, [this] {
            QString path = QFileDialog::getSaveFileName(this, "Save screenshot",
                                                        recent_->last_dir() + "/screenshot.png", "PNG image (*.png)");
            if (path.isEmpty()) return;
            if (QFileInfo(path).suffix().isEmpty()) path += ".png";  // (a PNG is what is written)
            try {
              save_screenshot(path);
            } catch (const Error& e) {
              show_error("Save screenshot", QString::fromStdString(e.what()));
            }
          });
  file->addSeparator();
  connect(add_action(file, "quit", "&Quit", QKeySequence::Quit), &QAction::triggered, this, &QWidget::close);
}

void MainWindow::build_edit_menu(QMenu* edit) {
  for (const char* name : {"undo", "redo"}) {
    const bool undo = name[0] == 'u';
    QAction* a =
        undo ? doc_.undo_stack()->createUndoAction(this, "&Undo") : doc_.undo_stack()->createRedoAction(this, "&Redo");
    a->setShortcut(undo ? QKeySequence::Undo : QKeySequence::Redo);
    a->setObjectName(name);
    actions_[name] = a;
    edit->addAction(a);
  }
  edit->addSeparator();
  connect(add_action(edit, "rename", "Re&name Item", QKeySequence("F2")), &QAction::triggered, this, [this] {
    const Item* item = doc_.find(selected_item());
    bool ok = false;
    const QString name =
        item ? QInputDialog::getText(this, "Rename", "Name", QLineEdit::Normal, item->name, &ok) : QString();
    if (ok) ops_->rename(item->id, name);
  });
  connect(add_action(edit, "duplicate", "&Duplicate Item", QKeySequence("Ctrl+D")), &QAction::triggered, this,
          [this] { ops_->duplicate(selected_item()); });
  connect(add_action(edit, "delete", "De&lete Item", QKeySequence::Delete), &QAction::triggered, this,
          [this] { ops_->remove(selected_item()); });
  connect(add_action(edit, "place", "&Place Item...", QKeySequence("Ctrl+T")), &QAction::triggered, this,
          &MainWindow::place_dialog);
  edit->addSeparator();
  connect(add_action(edit, "preferences", "&Preferences..."), &QAction::triggered, this, [this] {
    if (auto p = ask_preferences(this, preferences_)) {
      preferences_ = *p;
      image_panel_->eyedropper_tolerance = p->eyedropper_tolerance;
      QSettings s;
      s.setValue("eyedropper_tolerance", p->eyedropper_tolerance);
      s.setValue("hover_pick", p->hover_pick);
      pointer_->set_hover_pick(p->hover_pick);
      s.setValue("confirm_quit", p->confirm_quit);
    }
  });
}

void MainWindow::build_mesh_menu(QMenu* mesh) {
  connect(add_action(mesh, "quality", "&Quality", QKeySequence("Ctrl+Shift+Q")), &QAction::triggered, this, [this] {
    show_panel(Panel::Quality);
    action("colour_quality")->trigger();
  });
  connect(add_action(mesh, "classify", "&Classify", QKeySequence("Ctrl+Shift+K")), &QAction::triggered, this, [this] {
    show_panel(Panel::Quality);
    charts_->setCurrentIndex(2);
    action("colour_class")->trigger();
  });
  connect(add_action(mesh, "worst", "Go to &Worst Cell", QKeySequence("Ctrl+G")), &QAction::triggered, quality_panel_,
          &QualityPanel::go_to_worst);
  connect(add_action(mesh, "hull", "Extract &Hull", QKeySequence("Ctrl+H")), &QAction::triggered, this, [this] {
    show_panel(Panel::Hull);
    hull_panel_->create();
  });
  connect(add_action(mesh, "remesh", "&Remesh with Engine...", QKeySequence("Ctrl+M")), &QAction::triggered, this,
          &MainWindow::remesh_dialog);
  connect(add_action(mesh, "compare_engines", "Compare &Engines...", QKeySequence("Ctrl+Shift+G")), &QAction::triggered,
          this, &MainWindow::compare_engines_dialog);
  connect(add_action(mesh, "refine", "Re&fine Quality...", QKeySequence("Ctrl+Shift+R")), &QAction::triggered, this,
          [this] { show_panel(Panel::Refine); });
  connect(add_action(mesh, "collide", "Collision &Preview of Two Selected Meshes", QKeySequence("Ctrl+Shift+L")),
          &QAction::triggered, this, [this] {
            std::vector<ItemId> meshes;
            for (ItemId id : selected_items())
              if (const Item* i = doc_.find(id); i && i->mesh) meshes.push_back(id);
            show_panel(Panel::Collision);
            if (meshes.size() == 2) collision_panel_->set_pair(meshes[0], meshes[1]);
          });
}

void MainWindow::build_help_menu(QMenu* help) {
  connect(add_action(help, "usage", "&Usage", QKeySequence::HelpContents), &QAction::triggered, this, [this] {
    if (!usage_) usage_ = make_usage_window(this);
    usage_->show();
    usage_->raise();
  });
  connect(add_action(help, "about", "&About Adaptive Mesh Studio"), &QAction::triggered, this,
          [this] { show_about(this); });
}

void MainWindow::build_view_menu(QMenu* view) {
  connect(add_action(view, "reset_camera", "&Reset Camera", QKeySequence("Home")), &QAction::triggered, scene_,
          &Scene::reset_camera);
  const char* axes[] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      const QString name = QStringLiteral("view_%1%2").arg(sign > 0 ? "p" : "m").arg(axes[axis]);
      const QString text = QStringLiteral("View from %1%2").arg(sign > 0 ? "+" : "-").arg(axes[axis]);
      connect(
          add_action(view, name, text, QKeySequence(QStringLiteral("Ctrl+Alt+%1").arg(axis * 2 + (sign > 0 ? 1 : 2)))),
          &QAction::triggered, this, [this, axis, sign] { scene_->view_along(axis, sign); });
    }
  }
  auto toggle = [this, view](const char* name, const QString& text, const char* keys, bool on, auto apply) {
    QAction* a = add_action(view, name, text, QKeySequence(keys));
    a->setCheckable(true);
    a->setChecked(on);
    connect(a, &QAction::toggled, this, apply);
    return a;
  };
  QAction* parallel =
      toggle("parallel", "&Parallel Projection", "Ctrl+P", false, [this](bool on) { scene_->set_parallel(on); });
  connect(scene_, &Scene::layers_changed, this, [this, parallel] {
    const QSignalBlocker block(parallel);
    parallel->setChecked(scene_->parallel());
  });
  // The display properties apply to the selected items (app/display_bar.h).
  toggle("edges", "Show &Edges", "Ctrl+Shift+E", true,
         [this](bool on) { display_bar_->edit([on](Display& d) { d.edges = on; }); });
  toggle("wireframe", "&Wireframe", "Ctrl+Shift+W", false,
         [this](bool on) { display_bar_->edit([on](Display& d) { d.wireframe = on; }); });
  clip_bar_ = new ClipBar(scene_, this);
  addToolBar(clip_bar_);
  toggle("clip", "&Clipping Plane", "Ctrl+Shift+C", false, [this](bool on) { clip_bar_->set_clipping(on); });
  view->addSeparator();
  build_colour_menu(view->addMenu("C&olour By"));
  view->addSeparator();
  connect(add_action(view, "compare", "Compare &Two Selected Items", QKeySequence("Ctrl+K")), &QAction::triggered, this,
          &MainWindow::compare_selected);
  connect(add_action(view, "end_compare", "End Comparison"), &QAction::triggered, this, [this] {
    scene_->end_compare();
    quality_panel_->set_compare(0);
  });
  view->addSeparator();
  docks_menu_ = view->addMenu("&Docks and Toolbars");
  for (QDockWidget* dock : findChildren<QDockWidget*>()) docks_menu_->addAction(dock->toggleViewAction());
}

// One checkable action per colouring, exclusive; Solid to begin with.
void MainWindow::build_colour_menu(QMenu* colour) {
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
    colour_actions_.push_back(a);
    // triggered, not toggled: choosing the checked colouring again applies it to the selection.
    connect(a, &QAction::triggered, this, [this, c = c] { display_bar_->edit([c](Display& d) { d.colouring = c; }); });
  }
}

}  // namespace amesh::app
