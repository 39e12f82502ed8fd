// The rate-distortion chart of the Image Meshing panel, for the chart dock: both strategies' PSNR
// over vertices for the selected image (the threshold method at several thresholds, the
// error-driven one at several budgets), computed in the background with its button and status;
// the current mesh is marked, and a click on a point hands its setting to the panel.
#pragma once

#include <QWidget>

#include <optional>

#include "app/document.h"
#include "app/jobs.h"
#include "core/image/image_mesher.h"
#include "views/rate_chart.h"

class QLabel;
class QPushButton;

namespace amesh::app {

class ImageCurves : public QWidget {
  Q_OBJECT
 public:
  ImageCurves(Document* document, QWidget* parent = nullptr);
  ~ImageCurves() override;

  // The image item the curves are for (0: none); curves of another image are dropped.
  void set_item(ItemId id);
  // Both strategies' curves for the item's layers and mode, in the background.
  void compute();
  // Marks the report's mesh on the chart; says so when the curves were computed for other
  // layers, mode, angle or colours.
  void show_current(const image::ImageMeshReport& report);

  views::RateChart* chart() const { return chart_; }
  QPushButton* button() const { return button_; }
  JobRunner* jobs() const { return jobs_; }

 signals:
  // A point of the item's curves was clicked: series 0 the threshold strategy (parameter: the
  // threshold in percent), 1 the error-driven one (parameter: the vertex budget).
  void point_chosen(int series, double parameter);

 private:
  Document* doc_;
  JobRunner* jobs_;
  views::RateChart* chart_;
  QPushButton* button_;
  QLabel* label_;
  ItemId item_ = 0;
  std::optional<image::ImageMeshParams> params_;  // what the shown curves were computed for
  ItemId curves_item_ = 0;                        // and for which image
};

}  // namespace amesh::app
