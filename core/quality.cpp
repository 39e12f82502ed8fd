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
namespace {

constexpr double kDegreesPerRadian = 57.295779513082320877;

template <int P, int D>
double measure_value(QualityMeasure measure, const simplex::Vertices<P, D>& v) {
  if (measure == QualityMeasure::Shape) return simplex::shape_quality<P, D>(v);
  const auto a = simplex::analyse<P, D>(v);
  switch (measure) {
    case QualityMeasure::RadiusRatio: {
      const double rho = simplex::radius_ratio<P>(a);
      return a.measure < 0.0 ? -rho : rho;
    }
    case QualityMeasure::MinAngle:
    case QualityMeasure::MaxAngle: {
      const auto [lo, hi] = std::minmax_element(a.angle_cos.begin(), a.angle_cos.end());
      // The smallest angle has the largest cosine.
      return std::acos(measure == QualityMeasure::MinAngle ? *hi : *lo) * kDegreesPerRadian;
    }
    case QualityMeasure::RadiusEdgeRatio: {
      const double shortest = *std::min_element(a.edge_sq.begin(), a.edge_sq.end());
      const double r = simplex::circumradius<P>(a);
      if (!(shortest > 0.0) || !(r < HUGE_VAL)) return HUGE_VAL;
      return r / std::sqrt(shortest);
    }
    case QualityMeasure::Shape: break;
  }
  return 0.0;
}

}  // namespace

const std::vector<QualityMeasure>& all_quality_measures() {
  static const std::vector<QualityMeasure> all{QualityMeasure::Shape, QualityMeasure::RadiusRatio,
                                               QualityMeasure::MinAngle, QualityMeasure::MaxAngle,
                                               QualityMeasure::RadiusEdgeRatio};
  return all;
}

std::string_view measure_name(QualityMeasure measure) {
  switch (measure) {
    case QualityMeasure::Shape: return "shape";
    case QualityMeasure::RadiusRatio: return "radius-ratio";
    case QualityMeasure::MinAngle: return "min-angle";
    case QualityMeasure::MaxAngle: return "max-angle";
    case QualityMeasure::RadiusEdgeRatio: return "radius-edge";
  }
  return "?";
}

QualityMeasure parse_measure(std::string_view name) {
  for (QualityMeasure m : all_quality_measures()) {
    if (measure_name(m) == name) return m;
  }
  if (name == "min-dihedral") return QualityMeasure::MinAngle;
  if (name == "max-dihedral") return QualityMeasure::MaxAngle;
  if (name == "area-length" || name == "volume-length") return QualityMeasure::Shape;
  std::string valid;
  for (QualityMeasure m : all_quality_measures()) valid += (valid.empty() ? "" : ", ") + std::string(measure_name(m));
  throw InvalidArgumentError("unknown quality measure '" + std::string(name) + "' (valid: " + valid +
                             ", min-dihedral, max-dihedral)");
}

std::string measure_description(QualityMeasure measure, int cell_dimension) {
  const bool tet = cell_dimension == 3;
  switch (measure) {
    case QualityMeasure::Shape:
      return tet ? "volume / l_rms^3 (normalised, 1 = regular)" : "area / l_rms^2 (normalised, 1 = equilateral)";
    case QualityMeasure::RadiusRatio: return tet ? "3 r_in / r_circ" : "2 r_in / r_circ";
    case QualityMeasure::MinAngle: return tet ? "minimum dihedral angle (degrees)" : "minimum angle (degrees)";
    case QualityMeasure::MaxAngle: return tet ? "maximum dihedral angle (degrees)" : "maximum angle (degrees)";
    case QualityMeasure::RadiusEdgeRatio: return "circumradius / shortest edge";
  }
  return {};
}

bool lower_is_worse(QualityMeasure measure) {
  return measure != QualityMeasure::MaxAngle && measure != QualityMeasure::RadiusEdgeRatio;
}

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
          for (; c + detail::kTetBatch <= e; c += detail::kTetBatch) detail::shape_tet_batch(pts, cells, c, out.data() + c);
        }
        for (; c < e; ++c)
          out[c] = simplex::shape_quality<P, D>(simplex::load<P, D>(pts, cells + c * (P + 1)));
      } else {
        for (std::size_t c = b; c < e; ++c)
          out[c] = measure_value<P, D>(measure, simplex::load<P, D>(pts, cells + c * (P + 1)));
      }
    });
  });
  if (mesh.cell_dimension == mesh.dimension && (measure == QualityMeasure::Shape || measure == QualityMeasure::RadiusRatio))
    mirror_if_flipped(out);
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
  if (bins < 1 || bins > 10000) throw InvalidArgumentError("histogram bins must be between 1 and 10000, not " + std::to_string(bins));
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
    if (v < s.min) { s.min = v; s.min_cell = i; }
    if (v > s.max) { s.max = v; s.max_cell = i; }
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
  switch (measure) {
    case QualityMeasure::Shape:
    case QualityMeasure::RadiusRatio:
      lower = finite > 0 ? std::min(0.0, min_finite) : 0.0;
      upper = 1.0;
      break;
    case QualityMeasure::MinAngle:
    case QualityMeasure::MaxAngle:
      lower = 0.0;
      upper = 180.0;
      break;
    case QualityMeasure::RadiusEdgeRatio:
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
          const double deg = std::acos(cs) * kDegreesPerRadian;
          const auto i = std::min<std::size_t>(static_cast<std::size_t>(deg / bin_width_degrees), static_cast<std::size_t>(bins - 1));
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
    for (double cs : a.angle_cos) out.push_back(std::acos(std::clamp(cs, -1.0, 1.0)) * kDegreesPerRadian);
  });
  return out;
}

}  // namespace amesh
