// The image meshing pipeline: the strategies' dispatch (threshold: stages 3-4 here, error-driven:
// error_driven.cpp) and the cache of the stages (ImagePipeline).
#include "core/image/image_mesher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/progress.h"
#include "core/image/error_driven.h"
#include "core/image/stage_support.h"

namespace amesh::image {

using namespace detail;

std::string_view strategy_name(Strategy strategy) { return strategy == Strategy::Threshold ? "threshold" : "error"; }

Strategy parse_strategy(std::string_view name) {
  if (name == "threshold") return Strategy::Threshold;
  if (name == "error") return Strategy::Error;
  throw InvalidArgumentError("unknown strategy '" + std::string(name) + "' (expected threshold or error)");
}

std::string_view vertex_colours_name(VertexColours colours) {
  return colours == VertexColours::Auto ? "auto" : colours == VertexColours::Sampled ? "sampled" : "fitted";
}

VertexColours parse_vertex_colours(std::string_view name) {
  if (name == "auto") return VertexColours::Auto;
  if (name == "sampled") return VertexColours::Sampled;
  if (name == "fitted") return VertexColours::Fitted;
  throw InvalidArgumentError("unknown vertex colours '" + std::string(name) + "' (expected auto, sampled or fitted)");
}

std::string_view fill_mode_name(FillMode mode) { return mode == FillMode::Fill ? "fill" : "holes"; }

FillMode parse_fill_mode(std::string_view name) {
  if (name == "fill") return FillMode::Fill;
  if (name == "holes") return FillMode::Holes;
  throw InvalidArgumentError("unknown mode '" + std::string(name) + "' (expected fill or holes)");
}

namespace {

// Stages 3 and 4 with their times, shared by mesh_image and ImagePipeline.
MaskStage mask_stage(const PixelDomain& domain, const ImageMeshParams& params) {
  if (params.thinning_iterations < 0) throw InvalidArgumentError("thinning iterations must be >= 0");
  MaskStage m;
  auto start = Clock::now();
  m.mask = important_vertices(domain, params.threshold_percent);
  m.before = count_important(m.mask);
  m.importance = seconds_since(start);
  start = Clock::now();
  const int effective = thin(m.mask, domain.width, domain.height, params.thinning_iterations);
  m.after = effective > 0 ? count_important(m.mask) : m.before;
  m.thinning = seconds_since(start);
  return m;
}

// Stages 5-8 on the results of the earlier stages, with their counts and times in the report.
ImageMeshResult finish(const Image& image, const PixelDomain& domain, const MaskStage& m, double classify,
                       const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress) {
  Progress rest = progress_part(progress, 0.25, 1.0);
  ImageMeshResult result = remesh_image(image, domain, m.mask, params, cancel, progress ? &rest : nullptr);
  result.report.important_before = m.before;
  result.report.times.classify = classify;
  result.report.times.importance = m.importance;
  result.report.times.thinning = m.thinning;
  return result;
}

}  // namespace

ImageMeshResult mesh_image(const Image& image, const ImageMeshParams& params, const engines::CancelFlag* cancel,
                           Progress* progress) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  const auto start = Clock::now();
  progress_stage(progress, "classifying pixels");
  const PixelDomain domain = classify_pixels(image, params.layers);
  const double classify = seconds_since(start);
  engines::check_cancel(cancel);
  progress_set(progress, 0.15);
  if (params.strategy == Strategy::Error) {
    progress_stage(progress, "greedy insertion");
    GreedyInserter greedy(image, domain, params);
    Progress rest = progress_part(progress, 0.15, 1.0);
    ImageMeshResult result = mesh_error_driven(image, domain, greedy, params, cancel, progress ? &rest : nullptr);
    result.report.times.classify = classify;
    return result;
  }
  progress_stage(progress, "important vertices and thinning");
  const MaskStage mask = mask_stage(domain, params);
  engines::check_cancel(cancel);
  progress_set(progress, 0.25);
  return finish(image, domain, mask, classify, params, cancel, progress);
}

ImagePipeline::ImagePipeline(Image image) : image_(std::move(image)) {}
ImagePipeline::~ImagePipeline() = default;

const PixelDomain& ImagePipeline::domain(const LayerOptions& layers) {
  if (!layers_ || !(*layers_ == layers)) {
    greedy_.reset();  // it refers to the domain
    layers_.reset();
    const auto start = Clock::now();
    domain_ = classify_pixels(image_, layers);
    layers_ = layers;
    mask_key_.reset();
    classify_seconds_ = seconds_since(start);
  }
  return domain_;
}

GreedyInserter& ImagePipeline::greedy(const ImageMeshParams& params) {
  domain(params.layers);
  if (!greedy_ || greedy_mode_ != params.remesh.mode) {
    greedy_.reset();
    greedy_ = std::make_unique<GreedyInserter>(image_, domain_, params);
    greedy_mode_ = params.remesh.mode;
    ++greedy_made_;
  }
  return *greedy_;
}

std::size_t ImagePipeline::smallest_budget(const ImageMeshParams& params) {
  GreedyInserter& g = greedy(params);
  if (!(params.remesh.min_angle > 0 || params.remesh.max_area > 0)) return g.initial_count();
  // (Cached: the studio asks on every change of the budget.)
  const SmallestKey key{greedy_made_, params.remesh.min_angle, params.remesh.max_area, params.remesh.engine};
  if (smallest_ && smallest_->first == key) return smallest_->second;
  ImageMeshParams p = params;
  p.strategy = Strategy::Error;
  p.remesh.colours = VertexColours::Sampled;  // (the count does not depend on the colours)
  const std::size_t n = remesh_image(image_, domain_, g.mask(g.initial_count()), p).report.vertices;
  smallest_ = std::make_pair(key, n);
  return n;
}

template <class F>
decltype(auto) ImagePipeline::guarded(F&& insert) {
  // An insertion that fails other than by cancellation (memory) leaves the inserter inconsistent.
  try {
    return insert();
  } catch (const Cancelled&) {
    throw;
  } catch (...) {
    greedy_.reset();
    throw;
  }
}

const std::vector<std::uint8_t>& ImagePipeline::important(const ImageMeshParams& params) {
  if (params.strategy == Strategy::Error) {
    if ((params.vertices > 0) == (params.psnr_db > 0))
      throw InvalidArgumentError("the error strategy needs a vertex budget or a PSNR target, one of the two");
    GreedyInserter& g = greedy(params);
    if (params.vertices > 0) {
      if (params.vertices < g.initial_count())
        throw InvalidArgumentError("a budget of " + std::to_string(params.vertices) + " vertices is below the " +
                                   std::to_string(g.initial_count()) + " the boundary needs");
      insertion_pending_ =
          !guarded([&] { return g.insert_until_count(params.vertices, nullptr, insertion_time_limit_); });
      error_mask_ = g.mask(std::min(params.vertices, g.vertex_count()));
    } else {
      // The overlay's estimate: the running PSNR of sampled colours (mesh_error_driven searches
      // with the fitted ones, which need fewer vertices).
      insertion_pending_ = !guarded([&] {
        return g.insert_until_psnr(params.psnr_db, std::numeric_limits<std::size_t>::max(), nullptr,
                                   insertion_time_limit_);
      });
      error_mask_ = g.mask(g.prefix_reaching(params.psnr_db));
    }
    return error_mask_;
  }
  insertion_pending_ = false;
  domain(params.layers);
  const std::pair<double, int> key{params.threshold_percent, params.thinning_iterations};
  if (!mask_key_ || *mask_key_ != key) {
    mask_ = mask_stage(domain_, params);
    mask_key_ = key;
  }
  return mask_.mask;
}

StageTimes ImagePipeline::last_times() const {
  StageTimes t = times_;
  t.classify = classify_seconds_;
  t.importance = mask_.importance;
  t.thinning = mask_.thinning;
  return t;
}

ImageMeshResult ImagePipeline::run(const ImageMeshParams& params, const engines::CancelFlag* cancel,
                                   Progress* progress) {
  check_size_bound(image_, params.remesh);  // (before the stages spend time and memory)
  if (params.strategy == Strategy::Error) {
    const bool classified = !layers_ || !(*layers_ == params.layers);
    progress_stage(progress, classified ? "classifying pixels" : "greedy insertion");
    const auto start = Clock::now();
    GreedyInserter& g = greedy(params);
    const double setup = seconds_since(start);
    ImageMeshResult result =
        guarded([&] { return mesh_error_driven(image_, domain_, g, params, cancel, progress, &error_mask_); });
    last_error_ = true;
    result.report.times.classify = classified ? classify_seconds_ : 0.0;
    result.report.times.importance += classified ? std::max(0.0, setup - classify_seconds_) : setup;
    times_ = result.report.times;
    return result;
  }
  // Stages served from the cache report no time.
  const bool classified = !layers_ || !(*layers_ == params.layers);
  const bool masked = classified || !mask_key_ ||
                      *mask_key_ != std::pair<double, int>{params.threshold_percent, params.thinning_iterations};
  progress_stage(progress, "classifying pixels and important vertices");
  important(params);
  last_error_ = false;
  ImageMeshResult result =
      finish(image_, domain_, mask_, classified ? classify_seconds_ : 0.0, params, cancel, progress);
  if (!masked) result.report.times.importance = result.report.times.thinning = 0.0;
  times_ = result.report.times;
  return result;
}

std::vector<std::size_t> sweep_budgets(const std::vector<std::size_t>& wanted, std::size_t smallest) {
  std::vector<std::size_t> out;
  for (std::size_t n : wanted) {
    n = std::max(n, smallest);
    if (out.empty() || out.back() != n) out.push_back(n);
  }
  return out;
}

bool sweep_exhausted(const ImageMeshReport& report, std::size_t budget) {
  return report.quality_insertion ? std::isinf(report.fidelity.psnr_db) : report.vertices < budget;
}

}  // namespace amesh::image
