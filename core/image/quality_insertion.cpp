// The error strategy under quality bounds (a minimum angle, a largest area). Greedy insertion on
// a plain triangulation chooses pixels for triangles the bounds do not allow: long thin ones along
// sharp colour edges. Refining such a set afterwards breaks what made it exact (circumcentres land
// inside the transitions and the Delaunay triangulation reconnects across them), and the PSNR it
// reaches stays far below the plain greedy's. Here the mesh that is judged is the quality mesh
// itself: rounds of (mesh the chosen pixels with the bounds through the engine; every triangle's
// worst pixel against the mesh's own vertex colours; the worst triangles' pixels added). The
// pixels chosen form one order, so the result is a prefix of it, found by bisection between the
// last two rounds: one whose mesh (Steiner points included) stays within the vertex budget and
// whose next prefix does not (the count is not quite monotone in the prefix), or the smallest
// (within kPsnrSearchTolerance) whose mesh reaches the PSNR target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "core/image/error_driven.h"
#include "core/image/image_mesher.h"
#include "core/image/quality_polish.h"
#include "core/image/stage_support.h"
#include "core/topology.h"

namespace amesh::image {
namespace {

using detail::constrained_edges;
using detail::quality_flips;
using detail::quality_smoothing;
using detail::to_raster;

// Smaller rounds choose better and cost more meshes (measured on the two Tux logos at 20 degrees:
// rounds of 1/8, 1/16, 1/32, 1/64 of the vertices gave 42.7, 43.0, 43.2, 43.2 dB on the small one
// and 49.4, 52.0, 53.2, 53.8 dB on the large one, in 0.6 to 6 s).
constexpr std::size_t kRoundGrowth = 32;
// Polish rounds of the chosen mesh (vertex positions, then flips, then the colours fitted again)
// and the position sweeps in each. Measured at 20 degrees on the two Tux logos (12,739 and 28,322
// vertices): none 43.53 / 54.16 dB (flips only); 1 round, 3 sweeps 44.76 / 55.24 dB; 3 rounds,
// 2 sweeps 45.39 / 57.85 dB (+1.2 / +5.5 s); 4 rounds, 3 sweeps 58.36 dB on the large one (+8 s).
constexpr int kPolishRounds = 3;
constexpr int kSmoothingSweeps = 2;
// A PSNR target: polished meshes tried below the plain search's answer (see polish's use).
constexpr int kPolishSearch = 4;
struct Worst {
  double error = 0.0;       // squared RGB error, channel units
  std::uint32_t pixel = 0;  // row * width + x
};

// Every triangle's worst kept pixel that is not chosen yet (`mask` 1 or kMaskBoundaryPoint),
// against the linear interpolation of the mesh's vertex colours (the ones its fidelity was
// computed with; fitted colours need not match the image at the vertices).
std::vector<Worst> worst_pixels(const Image& image, const PixelDomain& d, const Mesh& mesh,
                                const std::vector<std::uint8_t>& mask) {
  const Attribute* colour = mesh.find_vertex_attribute("color");
  std::vector<Worst> out(mesh.cell_count());
  if (!colour || colour->components != 4) return out;
  const int w = image.width, h = image.height;
  const std::vector<double>& vc = colour->values;
  image.for_pixels([&](const auto* px) {
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      const Index* v = mesh.cells.data() + 3 * c;
      const double* c0 = vc.data() + 4 * static_cast<std::size_t>(v[0]);
      const double* c1 = vc.data() + 4 * static_cast<std::size_t>(v[1]);
      const double* c2 = vc.data() + 4 * static_cast<std::size_t>(v[2]);
      Worst& worst = out[c];
      rasterize_triangle(to_raster(mesh, v[0], h), to_raster(mesh, v[1], h), to_raster(mesh, v[2], h), w, h,
                         [&](int x, int row, double l0, double l1, double l2) {
                           const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                                                 static_cast<std::size_t>(x);
                           if (!d.kept[i] || mask[i] == 1 || mask[i] == kMaskBoundaryPoint) return;
                           const auto* p = px + 4 * i;
                           double e = 0.0;
                           for (int k = 0; k < 3; ++k) {
                             const double diff = l0 * c0[k] + l1 * c1[k] + l2 * c2[k] - static_cast<double>(p[k]);
                             e += diff * diff;
                           }
                           if (e > worst.error) worst = {e, static_cast<std::uint32_t>(i)};
                         });
    }
  });
  return out;
}

// One search: the order of the chosen pixels (after the boundary's), the mask of a prefix of it,
// and the meshes made of prefixes.
class QualityInsertion {
 public:
  QualityInsertion(const Image& image, const PixelDomain& domain, const GreedyInserter& greedy,
                   const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress)
      : image_(image),
        domain_(domain),
        greedy_(greedy),
        params_(params),
        remesh_(params),
        cancel_(cancel),
        progress_(progress),
        budget_(params.vertices > 0),
        base_(greedy.mask(greedy.initial_count())),
        mask_(base_),
        chosen_(domain.kept.size(), 0) {
    remesh_.strategy = Strategy::Error;
  }

  ImageMeshResult run(std::vector<std::uint8_t>* mask_out);

 private:
  void set_prefix(std::size_t n);
  ImageMeshResult make(std::size_t n);
  bool reached(const ImageMeshResult& r) const {
    return budget_ ? r.report.vertices >= params_.vertices : r.report.fidelity.psnr_db >= params_.psnr_db;
  }
  ImageMeshResult insert_rounds();
  std::size_t round_size(std::size_t vertices, std::size_t first_vertices) const;
  ImageMeshResult choose_prefix(ImageMeshResult current);
  void polish(ImageMeshResult& r, std::size_t prefix);
  void search_polished(ImageMeshResult& result, double plain);
  void finish(ImageMeshResult& result, double insertion_seconds, std::vector<std::uint8_t>* mask_out);

  const Image& image_;
  const PixelDomain& domain_;
  const GreedyInserter& greedy_;
  const ImageMeshParams& params_;
  ImageMeshParams remesh_;
  const engines::CancelFlag* cancel_;
  Progress* progress_;
  const bool budget_;
  const std::vector<std::uint8_t> base_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint8_t> mask_;
  std::size_t in_mask_ = 0;  // how much of `order_` is set in `mask_`
  std::vector<std::uint8_t> chosen_;
  std::size_t meshes_ = 0;
  std::size_t before_ = 0;       // the prefix of the round before the last (its mesh does not reach)
  bool exhausted_ = false;       // no pixel left to choose
  std::size_t lo_ = 0, hi_ = 0;  // the prefix chosen (lo_, at first a bracket [lo_, hi_])
};

void QualityInsertion::set_prefix(std::size_t n) {
  for (; in_mask_ < n; ++in_mask_) {
    const std::uint32_t p = order_[in_mask_];
    mask_[p] = domain_.boundary[p] ? kMaskBoundaryPoint : 1;
  }
  for (; in_mask_ > n; --in_mask_) {
    const std::uint32_t p = order_[in_mask_ - 1];
    mask_[p] = base_[p];
  }
}

ImageMeshResult QualityInsertion::make(std::size_t n) {
  check_cancel(cancel_);
  set_prefix(n);
  ++meshes_;
  return remesh_image(image_, domain_, mask_, remesh_, cancel_, nullptr);
}

// How many pixels the next round adds: 1/kRoundGrowth more vertices, fewer as the budget nears
// (the Steiner points an added pixel brings are estimated from the rounds before).
std::size_t QualityInsertion::round_size(std::size_t vertices, std::size_t first_vertices) const {
  std::size_t count = std::max<std::size_t>(16, vertices / kRoundGrowth);
  if (budget_) {
    const double grown = std::max(0.0, static_cast<double>(vertices) - static_cast<double>(first_vertices));
    const double per_pixel = order_.empty() ? 1.0 : std::max(1.0, grown / static_cast<double>(order_.size()));
    count =
        std::min(count, std::max<std::size_t>(
                            1, static_cast<std::size_t>(static_cast<double>(params_.vertices - vertices) / per_pixel)));
  }
  return count;
}

// Rounds: each adds the worst pixels of the worst triangles, until the mesh reaches the budget or
// the target or no pixel is left. Returns the last round's mesh.
ImageMeshResult QualityInsertion::insert_rounds() {
  progress_stage(progress_, budget_
                                ? "insertion on the quality mesh to " + std::to_string(params_.vertices) + " vertices"
                                : "insertion on the quality mesh to " + detail::fixed_text(params_.psnr_db) + " dB");
  ImageMeshResult current = make(0);
  if (budget_ && current.report.vertices > params_.vertices)
    throw InvalidArgumentError("a budget of " + std::to_string(params_.vertices) + " vertices is below the " +
                               std::to_string(current.report.vertices) + " that the boundary's quality mesh needs");
  const std::size_t first_vertices = current.report.vertices;
  while (!reached(current)) {
    std::vector<Worst> worst = worst_pixels(image_, domain_, current.mesh, mask_);
    std::erase_if(worst, [&](const Worst& x) { return !(x.error > kExactMse); });
    std::sort(worst.begin(), worst.end(), [](const Worst& a, const Worst& b) {
      return a.error > b.error || (a.error == b.error && a.pixel < b.pixel);
    });
    const std::size_t count = round_size(current.report.vertices, first_vertices);
    const std::size_t n_before = order_.size();
    for (const Worst& x : worst) {
      if (order_.size() - n_before >= count) break;
      if (chosen_[x.pixel]) continue;  // (two triangles share a worst pixel on their edge)
      chosen_[x.pixel] = 1;
      order_.push_back(x.pixel);
    }
    if (order_.size() == n_before) {
      exhausted_ = true;
      break;
    }
    before_ = n_before;
    current = make(order_.size());
    progress_set(progress_, budget_ ? 0.8 * std::min(1.0, static_cast<double>(current.report.vertices) /
                                                              static_cast<double>(params_.vertices))
                                    : 0.8 * std::min(1.0, current.report.fidelity.psnr_db / params_.psnr_db));
  }
  return current;
}

// The prefix between the last two rounds: for a budget the largest whose mesh has at most the
// budget's vertices, for a target the smallest (within kPsnrSearchTolerance) whose mesh reaches it.
ImageMeshResult QualityInsertion::choose_prefix(ImageMeshResult current) {
  lo_ = before_, hi_ = order_.size();
  auto make = [this](std::size_t n) { return this->make(n); };
  if (budget_) {
    if (current.report.vertices <= params_.vertices) {
      lo_ = hi_;
      return current;
    }
    ImageMeshResult result = make(lo_);
    while (hi_ > lo_ + 1) {
      const std::size_t mid = lo_ + (hi_ - lo_) / 2;
      ImageMeshResult m = make(mid);
      if (m.report.vertices <= params_.vertices) {
        lo_ = mid;
        result = std::move(m);
      } else {
        hi_ = mid;
      }
    }
    return result;
  }
  if (!reached(current)) {
    lo_ = hi_;
    current.report.warnings.push_back(
        "the target of " + detail::fixed_text(params_.psnr_db) +
        " dB is not reachable under the quality bounds: every pixel is a vertex or reproduced, at " +
        detail::fixed_text(current.report.fidelity.psnr_db) + " dB");
    return current;
  }
  ImageMeshResult result = std::move(current);
  lo_ = hi_ = detail::fewest_reaching(lo_, hi_, params_.psnr_db, kPsnrSearchTolerance, make, result);
  return result;
}

// Vertex positions and flips of the mesh of `prefix`, keeping the bounds, then its colours fitted
// again; again from there while that gains (at most kPolishRounds times).
void QualityInsertion::polish(ImageMeshResult& r, std::size_t prefix) {
  const auto polish_start = std::chrono::steady_clock::now();
  set_prefix(prefix);
  const std::unordered_set<std::uint64_t> constrained =
      constrained_edges(r.mesh, remesh_request(image_, domain_, mask_, remesh_));
  std::size_t total_moves = 0, total_flips = 0;
  const engines::MeshReport engine = r.report.engine;
  const double min_angle = params_.remesh.min_angle, max_area = params_.remesh.max_area;
  for (int round = 0; round < kPolishRounds; ++round) {
    Mesh mesh = r.mesh;
    const std::size_t moves =
        quality_smoothing(image_, domain_, mesh, min_angle, max_area, constrained, kSmoothingSweeps, cancel_);
    const std::size_t flips = quality_flips(image_, domain_, mesh, min_angle, max_area, constrained, cancel_);
    if (moves == 0 && flips == 0) break;
    mesh.vertex_attributes.clear();
    mesh.cell_attributes.clear();
    ImageMeshResult next =
        colour_image_mesh(image_, domain_, mask_, remesh_, std::move(mesh), engine, cancel_, nullptr);
    // (Fitting the colours again to the new triangles can lose what the round gained.)
    if (!(next.report.fidelity.psnr_db > r.report.fidelity.psnr_db)) break;
    next.report.input_points = r.report.input_points;
    next.report.constraints = r.report.constraints;
    next.report.warnings = r.report.warnings;
    r = std::move(next);
    total_moves += moves;
    total_flips += flips;
  }
  if (total_moves + total_flips > 0)
    r.report.engine.options += "; vertex positions optimised and data-dependent edge flips, keeping the bounds (" +
                               std::to_string(total_moves) + " moves, " + std::to_string(total_flips) + " flips)";
  r.report.engine.seconds =
      engine.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - polish_start).count();
  r.report.times.remesh = r.report.engine.seconds;
}

// For a target: the polish gained some dB at the chosen prefix, so a smaller prefix may reach the
// target once polished. Polished meshes are tried (at most kPolishSearch, stopping within
// kPsnrSearchTolerance): while none below falls short, the plain meshes' search for the target
// less the gain of the smallest reaching one; then interpolation of the PSNR against the prefix
// between the polished meshes that bracket the target. `plain`: the chosen mesh's PSNR unpolished.
void QualityInsertion::search_polished(ImageMeshResult& result, double plain) {
  auto make = [this](std::size_t n) { return this->make(n); };
  std::size_t high_n = lo_, low_n = 0;
  double high_db = result.report.fidelity.psnr_db, low_db = 0.0, high_gain = high_db - plain;
  bool low_known = false;
  for (int step = 0; step < kPolishSearch; ++step) {
    const std::size_t gap = high_n - low_n;
    if (gap <= std::max<std::size_t>(8, static_cast<std::size_t>(kPsnrSearchTolerance * static_cast<double>(high_n))))
      break;
    std::size_t n = 0;
    ImageMeshResult m;
    if (!low_known) {
      const double easier = params_.psnr_db - high_gain;
      m = make(low_n);
      n = low_n;
      if (m.report.fidelity.psnr_db < easier) {
        m = make(high_n);
        n = detail::fewest_reaching(low_n, high_n, easier, kPsnrSearchTolerance, make, m);
      }
    } else {
      const double t =
          high_db > low_db ? std::clamp((params_.psnr_db - low_db) / (high_db - low_db), 0.125, 0.875) : 0.5;
      n = low_n + std::clamp<std::size_t>(static_cast<std::size_t>(t * static_cast<double>(gap)), 1, gap - 1);
      m = make(n);
    }
    if (n >= high_n) break;
    const double m_plain = m.report.fidelity.psnr_db;
    polish(m, n);
    if (reached(m)) {
      // (A smaller prefix can have more vertices, Steiner points counted: the search ends with
      // the mesh it has.)
      if (m.report.vertices > result.report.vertices) break;
      high_n = n, high_db = m.report.fidelity.psnr_db, high_gain = high_db - m_plain;
      result = std::move(m);
    } else {
      low_n = n, low_db = m.report.fidelity.psnr_db, low_known = true;
    }
  }
  lo_ = hi_ = high_n;
}

// The budget's warning when it was not used up, the report's search fields and the chosen mask.
void QualityInsertion::finish(ImageMeshResult& result, double insertion_seconds, std::vector<std::uint8_t>* mask_out) {
  if (budget_ && exhausted_ && result.report.vertices < params_.vertices)
    result.report.warnings.push_back(std::isinf(result.report.fidelity.psnr_db)
                                         ? "the image is reproduced exactly with " +
                                               std::to_string(result.report.vertices) +
                                               " vertices under the quality bounds; the budget of " +
                                               std::to_string(params_.vertices) + " is not needed"
                                         : "every pixel that the quality mesh reproduces worst is a vertex already (" +
                                               detail::fixed_text(result.report.fidelity.psnr_db) + " dB with " +
                                               std::to_string(result.report.vertices) + " vertices); the budget of " +
                                               std::to_string(params_.vertices) + " is not used up");
  set_prefix(lo_);
  ImageMeshReport& rep = result.report;
  rep.strategy = Strategy::Error;
  rep.budget = params_.vertices;
  rep.psnr_target = params_.psnr_db;
  rep.greedy_initial = greedy_.initial_count();
  rep.greedy_psnr = std::numeric_limits<double>::quiet_NaN();
  rep.search_meshes = meshes_;
  rep.quality_insertion = true;
  rep.important_before = greedy_.initial_count() + lo_;
  rep.times.importance = insertion_seconds;
  if (mask_out) *mask_out = mask_;
  progress_set(progress_, 1.0);
}

ImageMeshResult QualityInsertion::run(std::vector<std::uint8_t>* mask_out) {
  const auto start = std::chrono::steady_clock::now();
  ImageMeshResult current = insert_rounds();
  const double insertion = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ImageMeshResult result = choose_prefix(std::move(current));
  if (params_.flips) {
    const double plain = result.report.fidelity.psnr_db;
    polish(result, lo_);
    if (!budget_ && reached(result) && result.report.fidelity.psnr_db > plain &&
        std::isfinite(result.report.fidelity.psnr_db) && lo_ > 0)
      search_polished(result, plain);
  }
  finish(result, insertion, mask_out);
  return result;
}

}  // namespace

ImageMeshResult mesh_error_driven_quality(const Image& image, const PixelDomain& domain, const GreedyInserter& greedy,
                                          const ImageMeshParams& params, const engines::CancelFlag* cancel,
                                          Progress* progress, std::vector<std::uint8_t>* mask_out) {
  return QualityInsertion(image, domain, greedy, params, cancel, progress).run(mask_out);
}

}  // namespace amesh::image
