// The Collision Preview panel: two meshes of the document, A (tested) and B (moving); a path for B
// (move, rotation about B's centre, steps) set in fields or by dragging B in the view; a timeline
// with Play / Pause / Loop and a speed; the colliding cells of A in red and the cells of B holding
// them outlined, removed cells as ghosts or hidden; a chart of the colliding cells per step (a
// click shows that step); "Create collision-free mesh" adds the result at the shown step under A
// (undoable); the frames as PNG files and an animated GIF, the counts as CSV.
//
// The animation never edits the document: B is placed by the scene's collision view. The tree
// over B is built and the steps are counted in a background job (progress, Cancel); a shown step
// is computed at once from the previous step's answers.
#pragma once

#include <QWidget>

#include <memory>
#include <optional>

#include "app/document.h"
#include "app/jobs.h"
#include "app/operations.h"
#include "core/collision/collision.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QTimer;
class QVBoxLayout;

namespace amesh::views {
class BarChart;
class VtkViewport;
}  // namespace amesh::views

namespace amesh::app {

class Scene;

class CollisionPanel : public QWidget {
  Q_OBJECT
 public:
  CollisionPanel(Document* document, Operations* operations, Scene* scene, views::VtkViewport* viewport,
                 QWidget* parent = nullptr);
  ~CollisionPanel() override;

  // The pair (0: none); starts counting the steps when both are set.
  void set_pair(ItemId a, ItemId b);
  ItemId a() const { return a_; }
  ItemId b() const { return b_; }
  void set_mode(collision::Mode mode, bool contact);
  // The path relative to B's placement in the document: move, angle about the axis through B's
  // centre, steps.
  void set_path(const std::array<double, 3>& move, double degrees, int axis, int steps);
  collision::Path path() const;
  // Shows step k (computes it when the tree is ready).
  void show_step(int k);
  int step() const;
  void set_playing(bool on);
  bool playing() const;
  void set_hide_removed(bool on);
  // The shown step's result, and the colliding cells per step (empty until counted).
  const std::optional<collision::StepResult>& result() const { return result_; }
  const std::vector<std::size_t>& counts() const { return counts_; }
  bool ready() const { return collider_ != nullptr; }
  // Starts the job that adds A without the colliding cells of the shown step (with B merged)
  // under A; false when nothing is shown or another job runs.
  bool create_collision_free(bool merge);
  // Every step as dir/frame_000.png ... and dir/animation.gif (the viewport's pictures); throws.
  void export_frames(const QString& directory);
  // step,t,tagged,involved,vertices_inside,vertex_rule
  QString csv() const;

  JobRunner* jobs() const { return jobs_; }
  QSlider* timeline() const { return timeline_; }
  QPushButton* play_button() const { return play_; }
  QPushButton* drag_button() const { return drag_; }
  QPushButton* create_button() const { return create_; }
  QComboBox* a_combo() const { return a_box_; }
  QComboBox* b_combo() const { return b_box_; }
  views::BarChart* chart() const { return chart_; }
  QLabel* status() const { return status_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void hideEvent(QHideEvent* event) override;

 private:
  // The constructor's parts.
  void build_mesh_rows(QFormLayout* form);
  void build_path_rows(QFormLayout* form);
  void build_playback(QVBoxLayout* layout);
  void build_results(QVBoxLayout* layout);
  void build_exports(QVBoxLayout* layout);
  void connect_inputs();
  void connect_playback();
  void connect_actions();
  void connect_jobs();
  void connect_document();
  void refill_combos();
  void rebuild();  // new collider (pair, mode or contact changed), then recount
  void recount();  // the path changed: count every step again
  void start_job(bool new_tree);
  // The counting job of the pair, path and options now (empty without a pair).
  JobRunner::Work count_work();
  void draw();  // the shown step into the scene
  void clear_view();
  void update_chart();
  Transform b_start() const;
  Transform a_placement() const;
  std::array<double, 3> b_centre() const;  // world centre of B's box at its start
  std::array<double, 3> world_at(int x, int y, const std::array<double, 3>& reference) const;

  Document* doc_;
  Operations* ops_;
  Scene* scene_;
  views::VtkViewport* viewport_;
  JobRunner* jobs_;
  ItemId a_ = 0, b_ = 0;
  std::shared_ptr<const Mesh> mesh_a_, mesh_b_;
  std::shared_ptr<collision::Collider> collider_;
  std::optional<collision::StepResult> result_;
  std::vector<std::size_t> counts_;
  int shown_step_ = 0;
  bool needs_tree_ = false, filling_ = false;
  // Dragging B: the path's move when the drag began and the world point under the press.
  bool dragging_ = false;
  std::array<double, 3> drag_move_{}, drag_from_{};

  QComboBox *a_box_, *b_box_, *mode_, *axis_, *removed_;
  QCheckBox *contact_, *loop_, *merge_;
  QDoubleSpinBox *dx_, *dy_, *dz_, *degrees_, *speed_;
  QSpinBox* steps_;
  QSlider* timeline_;
  QPushButton *play_, *drag_, *create_, *frames_, *csv_;
  QLabel *status_, *summary_;
  views::BarChart* chart_;
  QTimer* timer_;
};

}  // namespace amesh::app
