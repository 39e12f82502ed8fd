// The Image Meshing panel: the parameters of the selected image item (threshold, thinning,
// ignored layers with an eyedropper, fill/holes, quality bounds, engine), a live overlay of the
// important vertices (recomputed at once: the pixel classification is cached), a debounced
// preview of the remeshed result, the report table and "Create mesh". The form and its wiring
// live here; the overlay and the preview in ImagePreview, the rate-distortion chart in ImageCurves.
#pragma once

#include <QWidget>

#include <cstddef>

#include "app/document.h"
#include "app/image_curves.h"
#include "app/image_preview.h"
#include "app/jobs.h"
#include "app/operations.h"
#include "app/scene.h"
#include "app/slider_spin.h"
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
class QVBoxLayout;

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
  std::size_t important_count() const { return preview_->important_count(); }
  std::size_t thinned_count() const { return preview_->thinned_count(); }
  const image::ImageMeshReport* preview_report() const { return preview_->preview_report(); }

  QSlider* threshold_slider() const { return threshold_->slider(); }
  QDoubleSpinBox* threshold_spin() const { return threshold_->double_spin_box(); }
  QSpinBox* thinning_spin() const { return thinning_; }
  QPushButton* create_button() const { return create_; }
  QLabel* important_label() const { return important_label_; }
  QCheckBox* live_preview() const { return live_; }
  QComboBox* mode_combo() const { return mode_; }
  QDoubleSpinBox* layer_tolerance_spin() const { return layer_tolerance_; }
  QListWidget* layers_list() const { return layers_; }
  QComboBox* strategy_combo() const { return strategy_; }
  QComboBox* target_combo() const { return target_; }
  QSlider* budget_slider() const { return budget_->slider(); }
  QSpinBox* budget_spin() const { return budget_->spin_box(); }
  QDoubleSpinBox* psnr_spin() const { return psnr_spin_; }
  QDoubleSpinBox* min_angle_spin() const { return min_angle_; }
  QComboBox* colours_combo() const { return colours_; }
  views::RateChart* rate_chart() const { return curves_->chart(); }
  QPushButton* curves_button() const { return curves_->button(); }
  // The rate-distortion chart with its button and status, for the chart dock.
  QWidget* charts() const { return curves_; }
  JobRunner* curve_jobs() const { return curves_->jobs(); }
  // The budget slider's log scale: slider position <-> vertices (3 .. the image's pixels).
  std::size_t budget_at(int position) const;
  int position_of_budget(std::size_t vertices) const;
  // The preview runner (tests wait for it).
  JobRunner* preview_jobs() const { return preview_->jobs(); }
  // Milliseconds the last overlay update took (mask and dots), for the status line.
  double last_overlay_ms() const { return preview_->last_overlay_ms(); }
  // The threshold the overlay shows (NaN before the first), and whether an update is queued.
  double overlay_threshold() const { return preview_->overlay_threshold(); }
  bool overlay_pending() const { return preview_->overlay_pending(); }

 signals:
  void message(const QString& text);
  // The rate-distortion curves were asked for: the chart dock should show charts().
  void charts_wanted();

 private:
  // The form, group by group, and its wiring.
  void build();
  void build_vertices(QVBoxLayout* layout);
  void build_layers(QVBoxLayout* layout);
  void build_remeshing(QVBoxLayout* layout);
  void build_results(QVBoxLayout* layout);
  void connect_vertices();
  void connect_layers();
  void connect_remeshing();
  void connect_preview();
  void load_from_item();
  image::ImageMeshParams params_from_widgets() const;
  void widgets_from_params(const image::ImageMeshParams& p);
  // Writes the widgets' parameters to the document: one undo step, or part of the running slider
  // drag's step.
  void push_params();
  void create_mesh();
  void show_report(const image::ImageMeshReport& r);
  void update_layers_list(const image::ImageMeshParams& p);
  // Shows the rows of the chosen strategy and target.
  void update_strategy_rows();
  // The smallest budget (the boundary's vertices): the spin box's minimum and the slider's start.
  void set_min_budget(std::size_t vertices);
  // The budget slider's log scale for the smallest budget and the image's pixels.
  void update_budget_scale();
  // A point of the rate-distortion chart: its strategy with its threshold or budget.
  void use_chart_point(int series, double parameter);

  Document* doc_;
  Operations* ops_;
  ImagePreview* preview_;
  ItemId item_ = 0;
  bool loading_ = false;
  int gesture_ = 0, gestures_ = 0;  // the running slider drag (0: none) and the drags so far
  QWidget* tolerance_row_ = nullptr;
  std::size_t min_budget_ = 3;

  QLabel* title_;
  QFormLayout* importance_form_;
  QComboBox *strategy_, *target_, *colours_;
  SliderSpin* budget_;
  QDoubleSpinBox* psnr_spin_;
  ImageCurves* curves_;
  SliderSpin* threshold_;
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
};

}  // namespace amesh::app
