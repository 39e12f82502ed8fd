// Cell quality (DOMAIN.md section 3): per-cell measures, summaries with the worst cell, and
// angle / dihedral-angle histograms.
//
// shape: q = (4/sqrt 3) A / l_rms^2 for triangles, 6 sqrt(2) V / l_rms^3 for tetrahedra; 1 for the
// regular simplex, 0 for a degenerate one, negative for an inverted one (signed where p = d).
// Verdict's triangle "shape" equals q; its tetrahedron "shape" equals q^(2/3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/measures.h"
#include "core/mesh.h"

namespace amesh {

// The measures themselves (names, directions, ranges, the per-cell value): core/measures.h.

// One value per cell. Needs triangles (in R^2 or R^3) or tetrahedra; uses all cores.
// A consistently flipped mesh (every cell negatively oriented, as some tools store them) is
// scored as its mirror: the signed measures come out positive, not as all inverted.
std::vector<double> cell_quality(const Mesh& mesh, QualityMeasure measure = QualityMeasure::Shape);
// Negates signed per-cell values (shape, radius ratio) when none is positive and some are
// negative: the scores of the mirror of a consistently flipped mesh. Returns whether it did.
bool mirror_if_flipped(std::vector<double>& signed_values);

struct Histogram {
  double lower = 0.0;                // left edge of the first bin
  double upper = 1.0;                // right edge of the last bin
  std::vector<std::int64_t> counts;  // one count per bin; bins are [lo, hi) except the last
  std::int64_t below = 0;            // values < lower (not in any bin)
  std::int64_t above = 0;            // values > upper, including +inf
  double bin_width() const { return counts.empty() ? 0.0 : (upper - lower) / static_cast<double>(counts.size()); }
  // Bin of a value in [lower, upper]; -1 below, counts.size() above or for NaN.
  std::ptrdiff_t bin_of(double value) const;
};

// Histogram of `values` over [lower, upper] with `bins` equal bins (bins >= 1, lower < upper).
Histogram make_histogram(const std::vector<double>& values, double lower, double upper, int bins);

struct HistogramOptions {
  int bins = 10;                // number of equal bins, 1..10000
  std::optional<double> lower;  // default: the measure's natural range (see quality_summary)
  std::optional<double> upper;
  // The cells' dimension (2 triangles, 3 tetrahedra; 0 unknown): the angle measures' natural range
  // then spans what such cells can have (a triangle's smallest angle is at most 60 degrees, its
  // largest at least 60; a tetrahedron's dihedral angles the same about arccos(1/3)).
  int cell_dimension = 0;
};

struct QualitySummary {
  QualityMeasure measure = QualityMeasure::Shape;
  std::size_t count = 0;
  double min = 0.0;
  std::size_t min_cell = 0;
  double max = 0.0;
  std::size_t max_cell = 0;
  double mean = 0.0;           // over finite values
  std::size_t worst_cell = 0;  // min_cell or max_cell, whichever is worse for this measure
  double worst = 0.0;
  std::size_t non_finite = 0;  // cells whose value is +-inf or NaN (degenerate)
  Histogram histogram;
};

// Summary of per-cell values of `measure`. Default ranges: shape and radius ratio [min(0, min), 1],
// angles [0, 180] (min angle [0, 60] and max angle [60, 180] for triangles, 70.53 for tetrahedra:
// see HistogramOptions::cell_dimension), radius-edge ratio [min, max of the finite values].
QualitySummary quality_summary(const std::vector<double>& values, QualityMeasure measure,
                               const HistogramOptions& options = {});

// All angles of all triangles (3 per cell) or all dihedral angles of all tetrahedra (6 per cell),
// in degrees, in bins of `bin_width_degrees` over [0, 180].
Histogram angle_histogram(const Mesh& mesh, double bin_width_degrees = 5.0);

// The angles of one cell in degrees: the 3 angles of a triangle or the 6 dihedral angles of a
// tetrahedron (the values angle_histogram counts for it).
std::vector<double> cell_angles(const Mesh& mesh, std::size_t cell);

}  // namespace amesh
