// The studio's main window: builds and wires the widgets (the viewport, the Document, Panels and
// Charts docks, menus, the status bar with the pointer readout and the running job), the panel
// that follows the selection, drag and drop, settings. The menus are built in window_menus.cpp,
// the dialogs behind them in window_actions.cpp. What the user does is in Operations (app/operations.h); what is drawn
// follows the document through Scene.
#pragma once

#include <QMainWindow>
#include <QPointer>
#include <QStringList>

#include "app/dialogs.h"
#include "app/document.h"
#include "app/cell_table.h"
#include "app/clip_bar.h"
#include "app/display_bar.h"
#include "app/collision_panel.h"
#include "app/job_status.h"
#include "app/pointer_readout.h"
#include "app/recent_files.h"
#include "app/refine_panel.h"
#include "app/volume_panel.h"
#include "app/hull_panel.h"
#include "app/image_panel.h"
#include "app/jobs.h"
#include "app/operations.h"
#include "app/quality_panel.h"
#include "app/scene.h"
#include "views/bar_chart.h"
#include "views/vtk_viewport.h"

class QAction;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QSlider;
class QTabWidget;
class QTimer;
class QToolBar;
class QTreeView;

namespace amesh::app {

enum class Panel { Image = 0, Quality = 1, Hull = 2, Refine = 3, Collision = 4, Volume = 5 };

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // The window as the screen shows it, as a PNG; throws amesh::FileError.
  void save_screenshot(const QString& path);
  ItemId selected_item() const;
  std::vector<ItemId> selected_items() const;
  void select_item(ItemId id);
  void show_panel(Panel panel);
  Panel current_panel() const;
  // Whether closing asks about results that were not exported (off for scripted runs).
  void set_confirm_quit(bool on) { preferences_.confirm_quit = on; }

  Document* document() { return &doc_; }
  Operations* operations() { return ops_; }
  Scene* scene() { return scene_; }
  JobRunner* jobs() { return jobs_; }
  const RecentFiles* recent() const { return recent_; }
  const PointerReadout* pointer() const { return pointer_; }
  ImagePanel* image_panel() { return image_panel_; }
  QualityPanel* quality_panel() { return quality_panel_; }
  HullPanel* hull_panel() { return hull_panel_; }
  CollisionPanel* collision_panel() { return collision_panel_; }
  RefinePanel* refine_panel() { return refine_panel_; }
  VolumePanel* volume_panel() { return volume_panel_; }
  views::VtkViewport* viewport() { return viewport_; }
  views::BarChart* histogram_chart() { return histogram_; }
  views::BarChart* angle_chart() { return angles_; }
  views::BarChart* class_chart() { return classes_; }
  QTreeView* tree() { return tree_; }
  DisplayBar* display_bar() { return display_bar_; }
  CellTable* cell_table() { return cell_table_; }
  QTabWidget* charts() { return charts_; }
  QAction* action(const QString& name) const;
  QPushButton* cancel_button() { return job_status_->cancel(); }
  QProgressBar* progress_bar() { return job_status_->progress(); }
  QLabel* job_label() { return job_status_->label(); }
  QString last_error() const { return last_error_; }
  QDialog* usage_window() const { return usage_; }

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  QDockWidget* add_dock(const QString& title, const char* name, QWidget* widget, Qt::DockWidgetArea area);
  // The menu bar: one part per menu (window_menus.cpp).
  void build_menus();
  void build_file_menu(QMenu* file);
  void build_edit_menu(QMenu* edit);
  void build_view_menu(QMenu* view);
  void build_colour_menu(QMenu* colour);
  void build_mesh_menu(QMenu* mesh);
  void build_help_menu(QMenu* help);
  void build_status_bar();
  void restore_settings();
  void update_actions();
  void show_error(const QString& title, const QString& message);
  void on_selection_changed();
  void open_dialog(bool images);
  void export_dialog();
  void export_chart(const QString& kind);
  void export_cell_table();
  void remesh_dialog();
  void compare_engines_dialog();
  void place_dialog();
  void compare_selected();
  QAction* add_action(QMenu* menu, const QString& name, const QString& text, const QKeySequence& shortcut = {});

  Document doc_;
  views::VtkViewport* viewport_;
  Scene* scene_;
  JobRunner* jobs_;
  Operations* ops_;
  QTreeView* tree_;
  QTabWidget* panels_;
  QTabWidget* charts_;
  ImagePanel* image_panel_;
  QualityPanel* quality_panel_;
  HullPanel* hull_panel_;
  CollisionPanel* collision_panel_;
  RefinePanel* refine_panel_;
  VolumePanel* volume_panel_;
  views::BarChart *histogram_, *angles_, *classes_;
  JobStatus* job_status_;
  PointerReadout* pointer_;
  RecentFiles* recent_;
  QMenu* docks_menu_;
  ClipBar* clip_bar_;
  DisplayBar* display_bar_ = nullptr;
  CellTable* cell_table_ = nullptr;
  std::vector<QAction*> colour_actions_;  // View > Colour By, in views::Colouring's order
  QPointer<QDialog> usage_;
  QString last_error_;
  std::map<QString, QAction*> actions_;
  Preferences preferences_;
};

}  // namespace amesh::app
