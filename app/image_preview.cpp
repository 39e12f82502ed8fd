#include "app/image_preview.h"

#include <QElapsedTimer>
#include <QTimer>

#include <algorithm>
#include <cmath>

#include "app/image_report.h"
#include "core/errors.h"
#include "core/image/error_driven.h"

namespace amesh::app {

ImagePreview::ImagePreview(Document* document, Scene* scene, QObject* parent)
    : QObject(parent), doc_(document), scene_(scene), jobs_(new JobRunner(this)), debounce_(new QTimer(this)) {
  debounce_->setSingleShot(true);
  debounce_->setInterval(250);
  connect(debounce_, &QTimer::timeout, this, &ImagePreview::run_preview);
  connect(jobs_, &JobRunner::failed, this,
          [this](const QString&, const QString& why) { emit message("preview: " + why); });
}

ImagePreview::~ImagePreview() {
  jobs_->cancel();
  jobs_->wait();
}

void ImagePreview::set_item(ItemId id) {
  item_ = id;
  has_preview_ = false;
  scene_->set_preview(0, nullptr);
  if (!item_) scene_->clear_overlay();
}

bool ImagePreview::prepare_pipeline() {
  const Item* item = doc_->find(item_);
  if (!item || !item->image || pipeline_item_ == item_) return false;
  pipeline_ = std::make_unique<image::ImagePipeline>(*item->image);
  pipeline_->set_insertion_time_limit(0.1);  // the overlay's greedy insertion, in slices
  pipeline_item_ = item_;
  return true;
}

void ImagePreview::set_live(bool on) {
  live_ = on;
  if (on) {
    schedule_preview();
  } else {
    scene_->set_preview(0, nullptr);
  }
}

void ImagePreview::set_show_overlay(bool on) {
  show_overlay_ = on;
  refresh_overlay();
}

void ImagePreview::schedule_overlay() {
  if (overlay_pending_) return;
  overlay_pending_ = true;
  // After the events already queued (the rest of a drag): only the latest value is computed.
  QTimer::singleShot(0, this, [this] {
    overlay_pending_ = false;
    refresh_overlay();
  });
}

QString ImagePreview::quality_bounds_status(const image::ImageMeshParams& params) const {
  QString text = params.vertices
                     ? QStringLiteral("at most %1 vertices with Steiner points, ").arg(format_count(params.vertices))
                     : QString();
  text += live_ ? QStringLiteral("pixels chosen on the quality mesh (the dots: the preview's vertices)")
                : QStringLiteral("pixels chosen on the quality mesh (turn on the live preview to see them)");
  return text;
}

QString ImagePreview::overlay_status(const image::ImageMeshParams& params, std::size_t vertices, std::size_t boundary,
                                     double running) {
  const bool error = params.strategy == image::Strategy::Error;
  if (error && pipeline_->insertion_pending())
    return QStringLiteral("inserting... %1 vertices so far (%2 boundary)")
        .arg(format_count(pipeline_->greedy(params).vertex_count()), format_count(boundary));
  if (error)
    return QStringLiteral("%1 vertices (%2 boundary), %3 sampled (%4 ms)")
        .arg(format_count(vertices), format_count(boundary),
             std::isfinite(running) ? format_number(running, 2) + " dB" : QStringLiteral("exact"),
             format_number(overlay_ms_, 1));
  return QStringLiteral("%1 important, %2 after thinning (%3 ms)")
      .arg(format_count(important_), format_count(thinned_), format_number(overlay_ms_, 1));
}

void ImagePreview::refresh_overlay() {
  const Item* item = doc_->find(item_);
  if (!item || !pipeline_) return;
  QElapsedTimer timer;
  timer.start();
  try {
    const image::ImageMeshParams& params = item->params;
    const bool error = params.strategy == image::Strategy::Error;
    // The slider starts at the boundary's vertices (known once the inserter is made; under quality
    // bounds its quality mesh's, Steiner points included).
    if (error) emit smallest_budget(pipeline_->smallest_budget(params));
    // Under quality bounds the error strategy chooses its pixels on the quality mesh, which only
    // the preview makes: the overlay shows the preview's vertices when it arrives (none until then).
    if (error && (params.remesh.min_angle > 0 || params.remesh.max_area > 0)) {
      scene_->clear_overlay();
      emit status(quality_bounds_status(params));
      return;
    }
    const auto& mask = pipeline_->important(params);
    std::size_t vertices = 0, boundary = 0;
    double running = 0;
    if (error) {
      image::GreedyInserter& greedy = pipeline_->greedy(params);
      vertices =
          params.vertices ? std::min(params.vertices, greedy.vertex_count()) : greedy.prefix_reaching(params.psnr_db);
      boundary = greedy.initial_count();
      running = greedy.running_psnr(vertices);
      important_ = thinned_ = vertices;
    } else {
      important_ = pipeline_->important_before();
      thinned_ = pipeline_->important_after();
    }
    if (show_overlay_) {
      scene_->set_overlay(item_, mask, item->image->width, item->image->height);
    } else {
      scene_->clear_overlay();
    }
    overlay_ms_ = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    overlay_threshold_ = params.threshold_percent;
    // A long insertion goes on in slices between events: the overlay grows, the window stays live.
    if (pipeline_->insertion_pending()) schedule_overlay();
    emit status(overlay_status(params, vertices, boundary, running));
  } catch (const std::exception& e) {
    emit status(QString::fromUtf8(e.what()));
    scene_->clear_overlay();
  }
}

void ImagePreview::schedule_preview() {
  if (!live_ || !item_) return;
  debounce_->start();
}

void ImagePreview::run_preview() {
  const Item* item = doc_->find(item_);
  if (!item || !pipeline_ || !live_) return;
  jobs_->request_latest("preview", [this] { return make_preview(); });
}

JobRunner::Work ImagePreview::make_preview() {
  const Item* item = doc_->find(item_);
  if (!item || !pipeline_ || !live_) return {};
  const image::ImageMeshParams params = item->params;
  std::shared_ptr<image::PixelDomain> domain;
  std::shared_ptr<std::vector<std::uint8_t>> mask;
  try {
    if (params.strategy == image::Strategy::Threshold) {  // (the error strategy's job makes its own)
      domain = std::make_shared<image::PixelDomain>(pipeline_->domain(params.layers));
      mask = std::make_shared<std::vector<std::uint8_t>>(pipeline_->important(params));
    } else if (params.vertices > 0 && params.vertices < min_budget_) {
      throw InvalidArgumentError("the budget is below the boundary's vertices");
    }
  } catch (const std::exception&) {
    scene_->set_preview(0, nullptr);  // the overlay's label says what is wrong
    has_preview_ = false;
    emit preview_unavailable();
    return {};
  }
  return preview_work(*item, params, std::move(domain), std::move(mask));
}

JobRunner::Work ImagePreview::preview_work(const Item& item, const image::ImageMeshParams& params,
                                           std::shared_ptr<image::PixelDomain> domain,
                                           std::shared_ptr<std::vector<std::uint8_t>> mask) {
  const bool error = params.strategy == image::Strategy::Error;
  const std::size_t before = pipeline_->important_before();
  auto picture = item.image;
  const ItemId id = item_;
  return [this, picture, domain, mask, params, id, before, error](Progress& progress) -> JobRunner::Apply {
    std::shared_ptr<image::ImageMeshResult> result;
    bool quality = false;  // under quality bounds the overlay shows the preview's vertices
    if (error) {
      // The error strategy's mesh is its own triangulation (flips) or the PSNR search's: a greedy
      // run of its own here (the pipeline of the overlay serves the GUI thread), so the preview is
      // exactly what Create mesh makes.
      image::ImagePipeline own(*picture);
      result = std::make_shared<image::ImageMeshResult>(own.run(params, nullptr, &progress));
      quality = result->report.quality_insertion;
    } else {
      result = std::make_shared<image::ImageMeshResult>(
          image::remesh_image(*picture, *domain, *mask, params, nullptr, &progress));
      result->report.important_before = before;
    }
    return [this, result, id, quality] {
      if (id != item_) return;
      preview_ = result->report;
      has_preview_ = true;
      emit previewed(preview_);
      // (The polish moves vertices off the chosen pixels, and Steiner points are vertices too.)
      if (quality && show_overlay_) scene_->set_overlay_points(id, result->mesh.points);
      if (live_) scene_->set_preview(id, std::make_shared<const Mesh>(std::move(result->mesh)));
    };
  };
}

}  // namespace amesh::app
