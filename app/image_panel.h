// The Image Meshing panel: the parameters of the selected image item (threshold, thinning,
// ignored layers with an eyedropper, fill/holes, quality bounds, engine), a live overlay of the
// important vertices (recomputed at once: the pixel classification is cached), a debounced
// preview of the remeshed result, the report table and "Create mesh".
#pragma once

#include <QWidget>

#include <limits>
#include <memory>
#include <optional>

#include "app/document.h"
#include "app/jobs.h"
#include "app/operations.h"
#include "app/scene.h"
#include "core/image/image_mesher.h"
#include "views/rate_chart.h"

class QCheckBox;
class QFormLayout;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSlider;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace amesh::app {

class ImagePanel : public QWidget {
  Q_OBJECT
 public:
  // Changes go through `operations` (undoable); the live preview runs on a runner of its own.
  ImagePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent = nullptr);
  ~ImagePanel() override;

  // The image item the panel edits (0: none). Mesh items made from an image select their image.
  void set_item(ItemId id);
  ItemId item() const { return item_; }
  // The eyedropper is armed: the next click in the viewport at (x, y) in mesh coordinates picks
  // the colour of that pixel as a new ignored layer.
  bool eyedropper_armed() const;
  void pick_colour_at(double x, double y);
  double eyedropper_tolerance = 2.0;

  // Counts of the current overlay (what the panel shows).
  std::size_t important_count() const { return important_; }
  std::size_t thinned_count() const { return thinned_; }
  const image::ImageMeshReport* preview_report() const { return has_preview_ ? &preview_ : nullptr; }

  QSlider* threshold_slider() const { return threshold_slider_; }
  QDoubleSpinBox* threshold_spin() const { return threshold_spin_; }
  QSpinBox* thinning_spin() const { return thinning_; }
  QPushButton* create_button() const { return create_; }
  QLabel* important_label() const { return important_label_; }
  QCheckBox* live_preview() const { return live_; }
  QComboBox* mode_combo() const { return mode_; }
  QDoubleSpinBox* layer_tolerance_spin() const { return layer_tolerance_; }
  QComboBox* strategy_combo() const { return strategy_; }
  QComboBox* target_combo() const { return target_; }
  QSlider* budget_slider() const { return budget_slider_; }
  QSpinBox* budget_spin() const { return budget_spin_; }
  QDoubleSpinBox* psnr_spin() const { return psnr_spin_; }
  QDoubleSpinBox* min_angle_spin() const { return min_angle_; }
  QComboBox* colours_combo() const { return colours_; }
  views::RateChart* rate_chart() const { return rate_chart_; }
  QPushButton* curves_button() const { return curves_; }
  // The rate-distortion chart with its button and status, for the chart dock.
  QWidget* charts() const { return charts_; }
  JobRunner* curve_jobs() const { return curve_jobs_; }
  // The budget slider's log scale: slider position <-> vertices (3 .. the image's pixels).
  std::size_t budget_at(int position) const;
  int position_of_budget(std::size_t vertices) const;
  // The preview runner (tests wait for it).
  JobRunner* preview_jobs() const { return preview_jobs_; }
  // Milliseconds the last overlay update took (mask and dots), for the status line.
  double last_overlay_ms() const { return overlay_ms_; }
  // The threshold the overlay shows (NaN before the first), and whether an update is queued.
  double overlay_threshold() const { return overlay_threshold_; }
  bool overlay_pending() const { return overlay_pending_; }

 signals:
  void message(const QString& text);
  // The rate-distortion curves were asked for: the chart dock should show charts().
  void charts_wanted();

 private:
  void build();
  void load_from_item();
  image::ImageMeshParams params_from_widgets() const;
  void widgets_from_params(const image::ImageMeshParams& p);
  // Writes the widgets' parameters to the document: one undo step, or part of the running slider
  // drag's step.
  void push_params();
  void refresh_overlay();
  // Coalesces overlay updates: events queued behind a drag are skipped, only the latest value is
  // computed.
  void schedule_overlay();
  void schedule_preview();
  void run_preview();
  void create_mesh();
  void show_report(const image::ImageMeshReport& r);
  void update_layers_list(const image::ImageMeshParams& p);
  // Shows the rows of the chosen strategy and target.
  void update_strategy_rows();
  // The smallest budget (the boundary's vertices): the spin box's minimum and the slider's start.
  void set_min_budget(std::size_t vertices);
  // Both strategies' rate-distortion curves for the item's layers and mode, in the background.
  void compute_curves();

  Document* doc_;
  Operations* ops_;
  Scene* scene_;
  JobRunner* preview_jobs_;
  JobRunner* curve_jobs_;
  ItemId item_ = 0;
  std::unique_ptr<image::ImagePipeline> pipeline_;
  ItemId pipeline_item_ = 0;
  bool loading_ = false;
  bool preview_pending_ = false;
  bool overlay_pending_ = false;
  double overlay_ms_ = 0;
  double overlay_threshold_ = std::numeric_limits<double>::quiet_NaN();
  int gesture_ = 0, gestures_ = 0;  // the running slider drag (0: none) and the drags so far
  QWidget* tolerance_row_ = nullptr;
  std::size_t important_ = 0, thinned_ = 0;
  std::size_t min_budget_ = 3;
  image::ImageMeshReport preview_;
  bool has_preview_ = false;

  QLabel* title_;
  QFormLayout* importance_form_;
  QComboBox *strategy_, *target_, *colours_;
  QSlider* budget_slider_;
  QSpinBox* budget_spin_;
  QDoubleSpinBox* psnr_spin_;
  QWidget* charts_;
  views::RateChart* rate_chart_;
  QPushButton* curves_;
  QLabel* curves_label_;
  std::optional<image::ImageMeshParams> curves_params_;  // what the shown curves were computed for
  ItemId curves_item_ = 0;                               // and for which image
  QSlider* threshold_slider_;
  QDoubleSpinBox* threshold_spin_;
  QSpinBox* thinning_;
  QListWidget* layers_;
  QPushButton *add_layer_, *eyedropper_, *remove_layer_;
  QDoubleSpinBox* layer_tolerance_;
  QCheckBox *transparent_, *auto_background_, *live_, *show_overlay_;
  QComboBox *mode_, *engine_;
  QDoubleSpinBox *min_angle_, *max_area_;
  QSpinBox* classes_;
  QPushButton* create_;
  QLabel* important_label_;
  QTableWidget* report_;
  QTimer* debounce_;
};

}  // namespace amesh::app
