#include "app/image_curves.h"

#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/image_report.h"
#include "core/image/error_driven.h"

namespace amesh::app {
namespace {

const char* const kNoCurves = "Both strategies' PSNR over vertices for the selected image: press Compute curves.";

struct Curves {
  std::vector<views::RatePoint> threshold, error;
  double seconds = 0;
};

// Meshes `picture` with the threshold strategy at ten thresholds, then with the error-driven one
// at up to ten budgets spread (log scale) over the vertex counts seen.
Curves rate_distortion(const image::Image& picture, const image::ImageMeshParams& params, Progress& progress) {
  QElapsedTimer timer;
  timer.start();
  image::ImagePipeline local(picture);
  const std::vector<double> thresholds{1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
  const int budgets = 10, total = static_cast<int>(thresholds.size()) + budgets;
  int done = 0;
  auto next = [&](const std::string& what) {
    progress.stage(what);
    Progress part = progress.part(static_cast<double>(done) / total, static_cast<double>(done + 1) / total);
    ++done;
    return part;
  };
  Curves curves;
  image::ImageMeshParams t = params;
  t.strategy = image::Strategy::Threshold;
  double most = 0, fewest = 1e300;
  for (const double threshold : thresholds) {
    t.threshold_percent = threshold;
    Progress part = next("threshold " + std::to_string(static_cast<int>(threshold)) + " %");
    const image::ImageMeshResult r = local.run(t, nullptr, &part);
    curves.threshold.push_back({static_cast<double>(r.report.vertices), r.report.fidelity.psnr_db, threshold});
    most = std::max(most, static_cast<double>(r.report.vertices));
    fewest = std::min(fewest, static_cast<double>(r.report.vertices));
  }
  image::ImageMeshParams e = params;
  e.strategy = image::Strategy::Error;
  e.psnr_db = 0;
  // The sweep's rules are the CLI's (image::sweep_budgets, image::sweep_exhausted).
  const std::size_t smallest = local.smallest_budget(e);
  const double lo = std::max(static_cast<double>(smallest), fewest / 2), hi = std::max(lo * 16, most);
  std::vector<std::size_t> wanted;
  for (int k = 0; k < budgets; ++k)
    wanted.push_back(static_cast<std::size_t>(std::llround(lo * std::pow(hi / lo, k / (budgets - 1.0)))));
  for (const std::size_t n : image::sweep_budgets(wanted, smallest)) {
    e.vertices = n;
    Progress part = next("budget " + std::to_string(n));
    const image::ImageMeshResult r = local.run(e, nullptr, &part);
    curves.error.push_back({static_cast<double>(r.report.vertices), r.report.fidelity.psnr_db, static_cast<double>(n)});
    if (image::sweep_exhausted(r.report, n)) break;
  }
  curves.seconds = static_cast<double>(timer.elapsed()) / 1000.0;
  return curves;
}

}  // namespace

ImageCurves::ImageCurves(Document* document, QWidget* parent)
    : QWidget(parent), doc_(document), jobs_(new JobRunner(this)) {
  auto* rl = new QVBoxLayout(this);
  rl->setContentsMargins(0, 0, 0, 0);
  chart_ = new views::RateChart(this);
  chart_->setToolTip("PSNR over vertices for both strategies; click a point to use its setting");
  rl->addWidget(chart_, 1);
  auto* curve_row = new QHBoxLayout;
  button_ = new QPushButton("Compute curves", this);
  button_->setToolTip("Mesh the image at several thresholds and vertex budgets (in the background)");
  label_ = new QLabel(kNoCurves, this);
  label_->setWordWrap(true);
  curve_row->addWidget(button_);
  curve_row->addWidget(label_, 1);
  rl->addLayout(curve_row);
  connect(button_, &QPushButton::clicked, this, &ImageCurves::compute);
  connect(chart_, &views::RateChart::point_clicked, this, [this](int series, int index) {
    const Item* item = doc_->find(item_);
    if (!item || curves_item_ != item_) return;  // curves of another image
    emit point_chosen(series, chart_->curve(series)[static_cast<std::size_t>(index)].parameter);
  });
  connect(jobs_, &JobRunner::failed, this, [this](const QString&, const QString& why) {
    label_->setText("Curves failed: " + why);
    button_->setEnabled(true);
  });
}

ImageCurves::~ImageCurves() {
  jobs_->cancel();
  jobs_->wait();
}

void ImageCurves::set_item(ItemId id) {
  item_ = id;
  if (curves_item_ == item_) return;
  chart_->set_curves({}, {});
  chart_->set_current(0, 0);
  curves_item_ = 0;
  params_.reset();
  label_->setText(kNoCurves);
}

void ImageCurves::compute() {
  const Item* item = doc_->find(item_);
  if (!item || !item->image) return;
  const image::ImageMeshParams params = item->params;
  auto picture = item->image;
  const ItemId id = item_;
  if (jobs_->busy()) {
    label_->setText("Still computing the curves (of the image selected when they started).");
    return;
  }
  button_->setEnabled(false);
  label_->setText("Computing...");
  jobs_->start("rate-distortion curves", [this, picture, params, id](Progress& progress) -> JobRunner::Apply {
    auto curves = std::make_shared<const Curves>(rate_distortion(*picture, params, progress));
    return [this, curves, id, params] {
      button_->setEnabled(true);
      if (id != item_) {
        label_->setText("The curves were for another image: press Compute curves again.");
        return;
      }
      chart_->set_curves(curves->threshold, curves->error);
      curves_item_ = id;
      params_ = params;
      label_->setText(QStringLiteral("%1 meshes in %2 s, for these layers, mode and colours")
                          .arg(curves->threshold.size() + curves->error.size())
                          .arg(format_number(curves->seconds, 1)));
    };
  });
}

void ImageCurves::show_current(const image::ImageMeshReport& report) {
  chart_->set_current(static_cast<double>(report.vertices), report.fidelity.psnr_db);
  const Item* item = doc_->find(item_);
  if (!item || !params_) return;
  const image::ImageMeshParams& c = *params_;
  const bool same = c.layers == item->params.layers && c.remesh.mode == item->params.remesh.mode &&
                    c.remesh.min_angle == item->params.remesh.min_angle &&
                    c.remesh.colours == item->params.remesh.colours;
  if (!same) label_->setText("The curves are for other layers, mode, angle or colours: Compute curves again.");
}

}  // namespace amesh::app
