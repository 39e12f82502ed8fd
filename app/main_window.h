// The studio's main window: the viewport in the centre, the Document, Panels and Charts docks,
// menus, the status bar (cursor position, the cell under the cursor, the running job with
// Cancel), drag and drop, settings.
#pragma once

#include <QMainWindow>
#include <QStringList>

#include "app/document.h"
#include "app/image_panel.h"
#include "app/jobs.h"
#include "app/quality_panel.h"
#include "app/scene.h"
#include "views/bar_chart.h"
#include "views/vtk_viewport.h"

class QAction;
class QActionGroup;
class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QSlider;
class QComboBox;
class QTabWidget;
class QTimer;
class QToolBar;
class QTreeView;

namespace amesh::app {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a mesh or an image (by extension) on the worker thread; errors go to a message box.
  void open_file(const QString& path);
  // Writes the selected mesh item; throws amesh::Error.
  void export_mesh(ItemId id, const QString& path, const QString& filter);
  bool save_screenshot(const QString& path);
  ItemId selected_item() const;
  void select_item(ItemId id);
  // Remeshes the mesh item `id` with `engine_name` as a job (what Mesh > Remesh with Engine runs).
  void remesh(ItemId id, const std::string& engine_name, const amesh::engines::MeshRequest& request);

  Document* document() { return &doc_; }
  Scene* scene() { return scene_; }
  JobRunner* jobs() { return jobs_; }
  ImagePanel* image_panel() { return image_panel_; }
  QualityPanel* quality_panel() { return quality_panel_; }
  views::VtkViewport* viewport() { return viewport_; }
  views::BarChart* histogram_chart() { return histogram_; }
  views::BarChart* angle_chart() { return angles_; }
  views::BarChart* class_chart() { return classes_; }
  QTreeView* tree() { return tree_; }
  QAction* action(const QString& name) const;
  QPushButton* cancel_button() { return cancel_; }
  QString last_error() const { return last_error_; }

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void build_menus();
  void build_docks();
  void build_status_bar();
  void restore_settings();
  void add_recent(const QString& path);
  void update_recent_menu();
  void show_error(const QString& title, const QString& message);
  // The selected item if it is a mesh; otherwise shows `hint` under `action` and returns null.
  const Item* selected_mesh(const QString& action, const QString& hint);
  void on_selection_changed();
  void on_clicked(int x, int y, Qt::KeyboardModifiers modifiers);
  void on_hovered(int x, int y);
  void open_dialog(bool images);
  void export_dialog();
  void export_chart(const QString& kind);
  void extract_hull();
  void remesh_dialog();
  void compare_selected();
  void preferences();
  void about();
  void usage();
  QAction* add_action(QMenu* menu, const QString& name, const QString& text, const QKeySequence& shortcut = {});

  Document doc_;
  views::VtkViewport* viewport_;
  Scene* scene_;
  JobRunner* jobs_;
  QString job_warnings_;  // what the last finished job's engine warned about, shown with its "done"
  QTreeView* tree_;
  QTabWidget* panels_;
  QTabWidget* charts_;
  ImagePanel* image_panel_;
  QualityPanel* quality_panel_;
  views::BarChart *histogram_, *angles_, *classes_;
  QLabel *position_label_, *cell_label_, *job_label_;
  QProgressBar* progress_;
  QPushButton* cancel_;
  QMenu* recent_menu_;
  QToolBar* clip_bar_;
  QComboBox* clip_axis_;
  QSlider* clip_slider_;
  QTimer* hover_timer_;
  int hover_x_ = 0, hover_y_ = 0;
  QStringList recent_;
  QString last_dir_, last_error_;
  std::map<QString, QAction*> actions_;
  bool hover_pick_ = true;
};

}  // namespace amesh::app
