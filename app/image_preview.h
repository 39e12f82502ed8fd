// The Image Meshing panel's live results for the selected image item: the overlay of the
// important vertices, recomputed at once on the GUI thread (the pixel classification is cached in
// an ImagePipeline; a long greedy insertion goes on in slices between events), and the debounced
// preview of the remeshed result, made on a runner of its own and drawn in the scene.
#pragma once

#include <QObject>
#include <QString>

#include <cstddef>
#include <limits>
#include <memory>

#include "app/document.h"
#include "app/jobs.h"
#include "app/scene.h"
#include "core/image/image_mesher.h"

class QTimer;

namespace amesh::app {

class ImagePreview : public QObject {
  Q_OBJECT
 public:
  ImagePreview(Document* document, Scene* scene, QObject* parent = nullptr);
  ~ImagePreview() override;

  // The image item shown (0: none): the last preview is forgotten and the scene's preview hidden
  // (with no item, the overlay too).
  void set_item(ItemId id);
  // Makes the pipeline of the item's image unless it was made for this item; true when made.
  bool prepare_pipeline();
  // The smallest budget the form allows: a preview of a smaller budget is not started.
  void set_min_budget(std::size_t vertices) { min_budget_ = vertices; }
  // The live preview on (a preview is scheduled) or off (the shown one is hidden).
  void set_live(bool on);
  // The overlay shown or not (it is refreshed either way).
  void set_show_overlay(bool on);

  // The overlay of the item's parameters now, or after the events already queued (only the
  // latest value is computed during a drag).
  void refresh_overlay();
  void schedule_overlay();
  // A preview of the item's parameters after a pause (while the live preview is on), or now.
  void schedule_preview();
  void run_preview();

  // Counts of the current overlay.
  std::size_t important_count() const { return important_; }
  std::size_t thinned_count() const { return thinned_; }
  const image::ImageMeshReport* preview_report() const { return has_preview_ ? &preview_ : nullptr; }
  JobRunner* jobs() const { return jobs_; }
  // Milliseconds the last overlay update took (mask and dots).
  double last_overlay_ms() const { return overlay_ms_; }
  // The threshold the overlay shows (NaN before the first), and whether an update is queued.
  double overlay_threshold() const { return overlay_threshold_; }
  bool overlay_pending() const { return overlay_pending_; }

 signals:
  void message(const QString& text);
  // The overlay's counts, or what is wrong with the parameters.
  void status(const QString& text);
  // The error strategy's smallest budget for the item's parameters (the boundary's vertices, under
  // quality bounds its quality mesh's), known once the inserter is made.
  void smallest_budget(std::size_t vertices);
  // A preview arrived (its report), or none could be started (the parameters are wrong).
  void previewed(const image::ImageMeshReport& report);
  void preview_unavailable();

 private:
  // The overlay's label when the error strategy runs under quality bounds (no dots until the
  // preview's vertices arrive).
  QString quality_bounds_status(const image::ImageMeshParams& params) const;
  // The overlay's counts and timing (during a long insertion, how far it got).
  QString overlay_status(const image::ImageMeshParams& params, std::size_t vertices, std::size_t boundary,
                         double running);
  // The preview job of the item's parameters now (empty when there is nothing to preview).
  JobRunner::Work make_preview();
  JobRunner::Work preview_work(const Item& item, const image::ImageMeshParams& params,
                               std::shared_ptr<image::PixelDomain> domain,
                               std::shared_ptr<std::vector<std::uint8_t>> mask);

  Document* doc_;
  Scene* scene_;
  JobRunner* jobs_;
  QTimer* debounce_;
  ItemId item_ = 0;
  std::unique_ptr<image::ImagePipeline> pipeline_;
  ItemId pipeline_item_ = 0;
  bool live_ = true, show_overlay_ = true;
  bool overlay_pending_ = false;
  double overlay_ms_ = 0;
  double overlay_threshold_ = std::numeric_limits<double>::quiet_NaN();
  std::size_t important_ = 0, thinned_ = 0;
  std::size_t min_budget_ = 3;
  image::ImageMeshReport preview_;
  bool has_preview_ = false;
};

}  // namespace amesh::app
