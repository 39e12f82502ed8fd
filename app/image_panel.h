// The Image Meshing panel: the parameters of the selected image item (threshold, thinning,
// ignored layers with an eyedropper, fill/holes, quality bounds, engine), a live overlay of the
// important vertices (recomputed at once: the pixel classification is cached), a debounced
// preview of the remeshed result, the report table and "Create mesh".
#pragma once

#include <QWidget>

#include <memory>

#include "app/document.h"
#include "app/jobs.h"
#include "app/scene.h"
#include "core/image/image_mesher.h"

class QCheckBox;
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
  ImagePanel(Document* document, Scene* scene, JobRunner* jobs, QWidget* parent = nullptr);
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

 signals:
  void message(const QString& text);

 private:
  void build();
  void load_from_item();
  image::ImageMeshParams params_from_widgets() const;
  void widgets_from_params(const image::ImageMeshParams& p);
  void push_params(int merge_key);
  void refresh_overlay();
  void schedule_preview();
  void run_preview();
  void create_mesh();
  void show_report(const image::ImageMeshReport& r);
  void update_layers_list(const image::ImageMeshParams& p);

  Document* doc_;
  Scene* scene_;
  JobRunner* jobs_;
  JobRunner* preview_jobs_;
  ItemId item_ = 0;
  std::unique_ptr<image::ImagePipeline> pipeline_;
  ItemId pipeline_item_ = 0;
  bool loading_ = false;
  bool preview_pending_ = false;
  std::size_t important_ = 0, thinned_ = 0;
  image::ImageMeshReport preview_;
  bool has_preview_ = false;

  QLabel* title_;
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
