#include "core/measures.h"

#include <cstdio>

#include "core/errors.h"

namespace amesh {
namespace {

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// The table. Order: QualityMeasure's.
const std::array<MeasureInfo, 5> kMeasures{{
    {QualityMeasure::Shape,
     "shape",
     {"area-length", "volume-length"},
     true,
     false,
     true,
     1.0,
     true,
     0.3,
     NaturalRange::Unit,
     "area / l_rms^2 (normalised, 1 = equilateral)",
     "volume / l_rms^3 (normalised, 1 = regular)"},
    {QualityMeasure::RadiusRatio,
     "radius-ratio",
     {"", ""},
     true,
     false,
     true,
     1.0,
     true,
     0.3,
     NaturalRange::Unit,
     "2 r_in / r_circ",
     "3 r_in / r_circ"},
    {QualityMeasure::MinAngle,
     "min-angle",
     {"min-dihedral", ""},
     true,
     true,
     false,
     180.0,
     true,
     30.0,
     NaturalRange::Degrees,
     "minimum angle (degrees)",
     "minimum dihedral angle (degrees)"},
    {QualityMeasure::MaxAngle,
     "max-angle",
     {"max-dihedral", ""},
     false,
     true,
     false,
     180.0,
     false,
     140.0,
     NaturalRange::Degrees,
     "maximum angle (degrees)",
     "maximum dihedral angle (degrees)"},
    {QualityMeasure::RadiusEdgeRatio,
     "radius-edge",
     {"", ""},
     false,
     false,
     false,
     kNoLimit,
     false,
     2.0,
     NaturalRange::Data,
     "circumradius / shortest edge",
     "circumradius / shortest edge"},
}};

}  // namespace

const std::vector<QualityMeasure>& all_quality_measures() {
  static const std::vector<QualityMeasure> all = [] {
    std::vector<QualityMeasure> out;
    for (const MeasureInfo& m : kMeasures) out.push_back(m.measure);
    return out;
  }();
  return all;
}

const MeasureInfo& measure_info(QualityMeasure measure) {
  const auto i = static_cast<std::size_t>(measure);
  if (i >= kMeasures.size()) throw InvalidArgumentError("unknown quality measure " + std::to_string(i));
  return kMeasures[i];
}

std::string_view measure_name(QualityMeasure measure) { return measure_info(measure).name; }

QualityMeasure parse_measure(std::string_view name) {
  for (const MeasureInfo& m : kMeasures) {
    if (m.name == name) return m.measure;
    for (std::string_view alias : m.aliases)
      if (!alias.empty() && alias == name) return m.measure;
  }
  std::string valid;
  for (const MeasureInfo& m : kMeasures) valid += (valid.empty() ? "" : ", ") + std::string(m.name);
  for (const MeasureInfo& m : kMeasures)
    for (std::string_view alias : m.aliases)
      if (!alias.empty() && m.angle) valid += ", " + std::string(alias);
  throw InvalidArgumentError("unknown quality measure '" + std::string(name) + "' (valid: " + valid + ")");
}

std::string measure_description(QualityMeasure measure, int cell_dimension) {
  const MeasureInfo& m = measure_info(measure);
  return std::string(cell_dimension == 3 ? m.tetrahedron_description : m.triangle_description);
}

bool lower_is_worse(QualityMeasure measure) { return measure_info(measure).lower_is_worse; }

double default_threshold(QualityMeasure measure) { return measure_info(measure).default_threshold; }

bool valid_bound(QualityMeasure measure, double threshold) {
  const MeasureInfo& m = measure_info(measure);
  if (!std::isfinite(threshold) || !(threshold > 0.0)) return false;
  return m.bound_limit_inclusive ? threshold <= m.bound_limit : threshold < m.bound_limit;
}

std::string valid_bound_text(QualityMeasure measure) {
  const MeasureInfo& m = measure_info(measure);
  if (!std::isfinite(m.bound_limit)) return "a number above 0";
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", m.bound_limit);
  return std::string("above 0 and ") + (m.bound_limit_inclusive ? "at most " : "below ") + limit +
         (m.angle ? " degrees" : "");
}

double relative_to_bound(QualityMeasure measure, double value, double threshold) {
  if (std::isnan(value)) return -HUGE_VAL;  // (an undefined value is the worst)
  switch (measure) {
    case QualityMeasure::MaxAngle:
      return (180.0 - value) / (180.0 - threshold);
    case QualityMeasure::RadiusEdgeRatio:
      return value > 0.0 ? threshold / value : 0.0;
    default:
      return value / threshold;
  }
}

}  // namespace amesh
