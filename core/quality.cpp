#include "core/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "core/dispatch.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/simplex.h"
#include "core/tet_batch_kernel.h"

namespace amesh {

std::vector<double> cell_quality(const Mesh& mesh, QualityMeasure measure) {
  std::vector<double> out(mesh.cell_count());
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    const double* pts = mesh.points.data();
    const Index* cells = mesh.cells.data();
    parallel_for_chunks(out.size(), [&](std::size_t b, std::size_t e) {
      if (measure == QualityMeasure::Shape) {  // the hot path: no analysis beyond the measure
        std::size_t c = b;
        if constexpr (P == 3 && D == 3) {
          for (; c + detail::kTetBatch <= e; c += detail::kTetBatch)
            detail::shape_tet_batch(pts, cells, c, out.data() + c);
        }
        for (; c < e; ++c) out[c] = simplex::shape_quality<P, D>(simplex::load<P, D>(pts, cells + c * (P + 1)));
      } else {
        for (std::size_t c = b; c < e; ++c)
          out[c] = measure_value<P, D>(measure, simplex::load<P, D>(pts, cells + c * (P + 1)));
      }
    });
  });
  if (mesh.cell_dimension == mesh.dimension && measure_info(measure).signed_value) mirror_if_flipped(out);
  return out;
}

bool mirror_if_flipped(std::vector<double>& values) {
  bool negative = false;
  for (double v : values) {
    if (v > 0.0) return false;
    negative = negative || v < 0.0;
  }
  if (!negative) return false;
  for (double& v : values) v = -v;
  return true;
}

std::ptrdiff_t Histogram::bin_of(double value) const {
  const auto n = static_cast<std::ptrdiff_t>(counts.size());
  if (std::isnan(value)) return n;
  if (value < lower) return -1;
  if (value > upper) return n;
  const double w = bin_width();
  auto i = static_cast<std::ptrdiff_t>((value - lower) / w);
  return std::clamp<std::ptrdiff_t>(i, 0, n - 1);
}

Histogram make_histogram(const std::vector<double>& values, double lower, double upper, int bins) {
  if (bins < 1 || bins > 10000)
    throw InvalidArgumentError("histogram bins must be between 1 and 10000, not " + std::to_string(bins));
  if (!(lower < upper) || !std::isfinite(lower) || !std::isfinite(upper)) {
    // A constant distribution gets a unit-wide range around its value.
    if (std::isfinite(lower) && lower == upper) {
      upper = lower + 0.5;
      lower -= 0.5;
    } else {
      throw InvalidArgumentError("histogram range must be finite with lower < upper");
    }
  }
  Histogram h;
  h.lower = lower;
  h.upper = upper;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double v : values) {
    const std::ptrdiff_t i = h.bin_of(v);
    if (i < 0) {
      ++h.below;
    } else if (i >= bins) {
      if (!std::isnan(v)) ++h.above;
    } else {
      ++h.counts[static_cast<std::size_t>(i)];
    }
  }
  return h;
}

QualitySummary quality_summary(const std::vector<double>& values, QualityMeasure measure,
                               const HistogramOptions& options) {
  QualitySummary s;
  s.measure = measure;
  s.count = values.size();
  double sum = 0.0;
  std::size_t finite = 0;
  double min_finite = std::numeric_limits<double>::infinity();
  double max_finite = -std::numeric_limits<double>::infinity();
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isnan(v)) {
      ++s.non_finite;
      continue;
    }
    if (v < s.min) {
      s.min = v;
      s.min_cell = i;
    }
    if (v > s.max) {
      s.max = v;
      s.max_cell = i;
    }
    if (std::isfinite(v)) {
      sum += v;
      ++finite;
      min_finite = std::min(min_finite, v);
      max_finite = std::max(max_finite, v);
    } else {
      ++s.non_finite;
    }
  }
  if (values.empty()) {
    s.min = s.max = 0.0;
  }
  s.mean = finite > 0 ? sum / static_cast<double>(finite) : 0.0;
  const bool low_bad = lower_is_worse(measure);
  s.worst_cell = low_bad ? s.min_cell : s.max_cell;
  s.worst = low_bad ? s.min : s.max;

  double lower = 0.0;
  double upper = 1.0;
  switch (measure_info(measure).range) {
    case NaturalRange::Unit:
      lower = finite > 0 ? std::min(0.0, min_finite) : 0.0;
      upper = 1.0;
      break;
    case NaturalRange::Degrees: {
      lower = 0.0;
      upper = 180.0;
      // The equilateral cell's angle bounds the smallest angle from above, the largest from below.
      const double regular = options.cell_dimension == 2   ? 60.0
                             : options.cell_dimension == 3 ? to_degrees(std::acos(1.0 / 3.0))
                                                           : 0.0;
      if (regular > 0 && measure == QualityMeasure::MinAngle) upper = std::ceil(regular);
      if (regular > 0 && measure == QualityMeasure::MaxAngle) lower = std::floor(regular);
      break;
    }
    case NaturalRange::Data:
      lower = finite > 0 ? min_finite : 0.0;
      upper = finite > 0 ? max_finite : 1.0;
      break;
  }
  lower = options.lower.value_or(lower);
  upper = options.upper.value_or(upper);
  s.histogram = make_histogram(values, lower, upper, options.bins);
  return s;
}

Histogram angle_histogram(const Mesh& mesh, double bin_width_degrees) {
  if (!(bin_width_degrees > 0.0) || bin_width_degrees > 180.0) {
    throw InvalidArgumentError("angle bin width must be in (0, 180] degrees");
  }
  const int bins = static_cast<int>(std::ceil(180.0 / bin_width_degrees - 1e-9));
  Histogram h;
  h.lower = 0.0;
  h.upper = bins * bin_width_degrees;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    const std::size_t n = mesh.cell_count();
    std::vector<std::vector<std::int64_t>> partial;
    std::mutex guard;
    parallel_for_chunks(n, [&](std::size_t b, std::size_t e) {
      std::vector<std::int64_t> local(static_cast<std::size_t>(bins), 0);
      for (std::size_t c = b; c < e; ++c) {
        const auto a = simplex::analyse<P, D>(simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + c * (P + 1)));
        for (double cs : a.angle_cos) {
          const double deg = to_degrees(std::acos(cs));
          const auto i = std::min<std::size_t>(static_cast<std::size_t>(deg / bin_width_degrees),
                                               static_cast<std::size_t>(bins - 1));
          ++local[i];
        }
      }
      std::lock_guard<std::mutex> lock(guard);
      partial.push_back(std::move(local));
    });
    for (const auto& local : partial)
      for (std::size_t i = 0; i < local.size(); ++i) h.counts[i] += local[i];
  });
  return h;
}

std::vector<double> cell_angles(const Mesh& mesh, std::size_t cell) {
  if (cell >= mesh.cell_count()) throw InvalidArgumentError("cell " + std::to_string(cell) + " does not exist");
  std::vector<double> out;
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    const auto a = simplex::analyse<P, D>(simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + cell * (P + 1)));
    for (double cs : a.angle_cos) out.push_back(to_degrees(std::acos(std::clamp(cs, -1.0, 1.0))));
  });
  return out;
}

}  // namespace amesh
