// The Quality Refinement panel: the target (a measure below a threshold, or classes at a degree
// and above), the boundary policy, the strategy and its limits; Step (one iteration), Run (until
// the target is met, nothing improves or a limit), Stop; the iteration and its figures as the job
// runs; a history chart (worst quality and cells missing the target per iteration) where a click
// shows that iteration's mesh in the view in place of the input; before/after charts (quality,
// angles, classes) of the input and the best mesh, overlaid; the worst cell before and after.
//
// Run adds the best mesh under its input (one undo step; the input is hidden with it). Steps build
// a session from the input; "Add best" adds its best mesh. Stop cancels the running job: the
// document is unchanged and the iterations done so far stay in the history. The settings are a
// form of their own (app/refine_form.h).
#pragma once

#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include "app/document.h"
#include "app/operations.h"
#include "app/refine_form.h"
#include "app/refine_session.h"
#include "core/refine/refine.h"
#include "core/refine/refine_report.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QVBoxLayout;

namespace amesh::views {
class BarChart;
class HistoryChart;
}  // namespace amesh::views

namespace amesh::app {

class JobRunner;
class Scene;

class RefinePanel : public QWidget {
  Q_OBJECT
 public:
  RefinePanel(Document* document, Operations* operations, JobRunner* jobs, Scene* scene, QWidget* parent = nullptr);

  // The mesh to refine (0: none); a new item ends the session.
  void set_item(ItemId id);
  ItemId item() const { return item_; }
  refine::RefineParams params() const;
  void set_params(const refine::RefineParams& params);
  // Starts a job: one iteration from the session's best mesh, or a full run from it.
  bool step();
  bool run();
  void stop();
  // Adds the session's best mesh under the input (0: nothing better than the input).
  ItemId add_best();
  // Shows iteration k of the history in the view in place of the input (k = 0: the input).
  void show_iteration(int k);
  int shown_iteration() const { return shown_; }
  // The session: rows (iteration 0 = the input) and the index of the best.
  const std::vector<refine::Iteration>& history() const { return session_.rows(); }
  int best_iteration() const { return session_.best(); }
  const RefineSession& session() const { return session_; }
  std::shared_ptr<const Mesh> iteration_mesh(int k) const;
  // iteration,worst,below,cells,vertices,seconds,operations,note (with further bounds: relative
  // after worst)
  QString history_csv() const;

  QPushButton* step_button() const { return step_; }
  QPushButton* run_button() const { return run_; }
  QPushButton* stop_button() const { return stop_; }
  QPushButton* add_button() const { return add_; }
  QPushButton* worst_after_button() const { return worst_after_; }
  // The history and before/after charts, for the window to place (e.g. as a tab of its charts).
  QWidget* charts() const { return charts_; }
  views::HistoryChart* history_chart() const { return history_; }
  views::BarChart* compare_chart() const { return compare_; }
  QComboBox* compare_kind() const { return compare_kind_; }
  QLabel* status() const { return status_; }
  QDoubleSpinBox* threshold_spin() const { return form_->threshold_spin(); }
  // The further bounds' rows (k = 0, 1): on, measure, threshold.
  QCheckBox* also_check(int k) const { return form_->also_check(k); }
  QComboBox* also_measure(int k) const { return form_->also_measure(k); }
  QDoubleSpinBox* also_threshold(int k) const { return form_->also_threshold(k); }
  QLabel* summary() const { return summary_; }
  QProgressBar* progress() const { return progress_; }

 signals:
  void message(const QString& text);
  // A job started: its charts are worth showing.
  void charts_wanted();

 private:
  // The constructor's parts.
  void build_actions(QVBoxLayout* layout);
  void build_charts();
  void build_end_rows(QVBoxLayout* layout);
  void connect_target_widgets();
  void connect_actions();
  void connect_jobs();
  // A new target (params() against the session's) starts a new session, unless a best not in the
  // document would be lost (then the status says so).
  void restart_if_target_changed();
  void update_buttons();
  void update_history();
  void update_summary();
  void update_compare();
  bool start(bool whole_run);
  void on_iteration(ItemId id, const refine::Iteration& row, std::shared_ptr<const Mesh> mesh);
  void on_refined(ItemId id, std::shared_ptr<const refine::RefineResult> result, ItemId added);
  std::shared_ptr<const MeshEvaluation> evaluation(int k);
  Index worst_cell(int k);
  QString measure_label() const;

  Document* doc_;
  Operations* ops_;
  JobRunner* jobs_;
  Scene* scene_;
  ItemId item_ = 0;
  // The session: rows, meshes, the best (the widget-free model the panel shows).
  RefineSession session_;
  int shown_ = 0;
  bool running_ = false, whole_run_ = false;
  bool adding_ = false;
  ItemId added_item_ = 0;  // the result this session added (selecting it keeps the session)
  // Whether the session's best is in the document now (an Undo takes it out, a Redo back).
  bool best_in_document() const;
  // The session of the item last left (e.g. when an Undo of the result leaves nothing selected for
  // a moment): selecting that item again, with the same mesh, brings its history back.
  struct Parked {
    ItemId item = 0;
    std::shared_ptr<const Mesh> mesh;
    RefineSession session;
    ItemId added = 0;
  };
  std::optional<Parked> parked_;

  // The settings; while it fills its widgets itself (set_params: form_->restoring()) their changes
  // do not restart the session.
  RefineForm* form_;
  QWidget* charts_;
  QLabel *status_, *summary_;
  QComboBox* compare_kind_;
  QPushButton *step_, *run_, *stop_, *add_, *worst_before_, *worst_after_, *csv_;
  QProgressBar* progress_;
  views::HistoryChart* history_;
  views::BarChart* compare_;
};

}  // namespace amesh::app
