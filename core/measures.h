// The quality measures (DOMAIN.md section 3) and everything the program knows about each: its
// name and aliases, which way is better, its unit, the thresholds a target may use, its default
// threshold, its natural histogram range, and the per-cell value itself. One table, read by the
// quality summaries, refinement, the CLI, Python and the studio's panels.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/simplex.h"

namespace amesh {

// Degrees per radian: the one conversion constant.
inline constexpr double kDegreesPerRadian = 57.295779513082320877;
inline double to_degrees(double radians) { return radians * kDegreesPerRadian; }

enum class QualityMeasure {
  Shape,            // area/l_rms^2 or volume/l_rms^3, normalised; higher is better, 1 at best
  RadiusRatio,      // p * r_in / r_circ; higher is better, 1 at best (signed like shape)
  MinAngle,         // smallest angle (triangles) or dihedral angle (tetrahedra), degrees
  MaxAngle,         // largest angle or dihedral angle, degrees; lower is better
  RadiusEdgeRatio,  // circumradius / shortest edge; lower is better (+inf when degenerate)
};

// The histogram range a summary uses when none is given.
enum class NaturalRange {
  Unit,     // [min(0, smallest value), 1]
  Degrees,  // [0, 180]
  Data,     // [smallest, largest finite value]
};

struct MeasureInfo {
  QualityMeasure measure;
  std::string_view name;                    // "min-angle"; parse_measure accepts it
  std::array<std::string_view, 2> aliases;  // further names parse_measure accepts ("" = none)
  bool lower_is_worse;                      // the worst cell is the minimum
  bool angle;                               // a value in degrees
  bool signed_value;                        // negative for an inverted cell (shape, radius ratio)
  // A bound (target threshold) t must satisfy 0 < t < bound_limit, or t <= bound_limit when
  // bound_limit_inclusive; +inf: no upper limit.
  double bound_limit;
  bool bound_limit_inclusive;
  double default_threshold;  // refinement's target and the studio's highlight default
  NaturalRange range;
  std::string_view triangle_description;  // what the value is for triangles
  std::string_view tetrahedron_description;
};

// All measures, in the order the CLI lists them.
const std::vector<QualityMeasure>& all_quality_measures();
const MeasureInfo& measure_info(QualityMeasure measure);
// "shape", "radius-ratio", "min-angle", "max-angle", "radius-edge".
std::string_view measure_name(QualityMeasure measure);
// Accepts every name and alias of the table ("min-dihedral", "max-dihedral", "area-length",
// "volume-length"); throws InvalidArgumentError listing the valid names otherwise.
QualityMeasure parse_measure(std::string_view name);
// What the measure means for cells of dimension p ("volume / l_rms^3 (normalised)").
std::string measure_description(QualityMeasure measure, int cell_dimension);
// True when small values are bad (the worst cell is the minimum).
bool lower_is_worse(QualityMeasure measure);
// The table's default threshold: shape 0.3, radius ratio 0.3, min angle 30 degrees, max angle
// 140 degrees, radius-edge 2.
double default_threshold(QualityMeasure measure);
// Whether `threshold` is a bound a target may use for the measure (see MeasureInfo).
bool valid_bound(QualityMeasure measure, double threshold);
// The valid bounds in words: "above 0 and at most 1", "above 0 and below 180 degrees", ...
std::string valid_bound_text(QualityMeasure measure);
// A value of `measure` relative to the bound `threshold`: 1 at the bound, above 1 when better
// (max angle: (180 - value) / (180 - bound); radius-edge: bound / value); -inf for NaN.
double relative_to_bound(QualityMeasure measure, double value, double threshold);

// The per-cell value of a measure, once for every caller. `a` is the cell's analysis; shape is
// computed from the vertices alone (its hot path needs no analysis). Radius ratio carries the
// sign of the cell's measure; radius-edge is +inf for a degenerate cell.
template <int P, int D>
double measure_value(QualityMeasure measure, const simplex::Vertices<P, D>& v, const simplex::Analysis<P>& a) {
  switch (measure) {
    case QualityMeasure::Shape:
      return simplex::shape_quality<P, D>(v);
    case QualityMeasure::RadiusRatio: {
      const double rho = simplex::radius_ratio<P>(a);
      return a.measure < 0.0 ? -rho : rho;
    }
    case QualityMeasure::MinAngle:  // the smallest angle has the largest cosine
      return to_degrees(std::acos(*std::max_element(a.angle_cos.begin(), a.angle_cos.end())));
    case QualityMeasure::MaxAngle:
      return to_degrees(std::acos(*std::min_element(a.angle_cos.begin(), a.angle_cos.end())));
    case QualityMeasure::RadiusEdgeRatio: {
      const double shortest = *std::min_element(a.edge_sq.begin(), a.edge_sq.end());
      const double r = simplex::circumradius<P>(a);
      if (!(shortest > 0.0) || !(r < HUGE_VAL)) return HUGE_VAL;
      return r / std::sqrt(shortest);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

template <int P, int D>
double measure_value(QualityMeasure measure, const simplex::Vertices<P, D>& v) {
  if (measure == QualityMeasure::Shape) return simplex::shape_quality<P, D>(v);
  return measure_value<P, D>(measure, v, simplex::analyse<P, D>(v));
}

}  // namespace amesh
