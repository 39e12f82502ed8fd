// Helpers of the refinement tests: worst cells, boundary and region keys, and the invariants every
// refinement keeps (checked by check_invariants).
#pragma once

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/quality.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"
#include "test_support.h"

namespace amesh::test {

using namespace amesh::refine;

// Timing bounds stretch under the sanitizers (several times slower).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSlowdown = 4.0;
#else
inline constexpr double kSlowdown = 1.0;
#endif

inline double worst(const Mesh& m, QualityMeasure measure = QualityMeasure::Shape) {
  return quality_summary(cell_quality(m, measure), measure).worst;
}

// The boundary and interface faces as sets of coordinates (independent of vertex numbering).
std::multiset<std::vector<double>> boundary_key(const Mesh& m) {
  HullOptions h;
  h.interfaces = m.has_regions();
  const Mesh faces = hull(m, h);
  std::multiset<std::vector<double>> key;
  const auto k = static_cast<std::size_t>(faces.vertices_per_cell());
  for (std::size_t f = 0; f < faces.cell_count(); ++f) {
    std::vector<std::vector<double>> corners;
    for (std::size_t i = 0; i < k; ++i) {
      const auto v = static_cast<std::size_t>(faces.cells[f * k + i]);
      corners.emplace_back(faces.points.begin() + static_cast<std::ptrdiff_t>(v * faces.dimension),
                           faces.points.begin() + static_cast<std::ptrdiff_t>((v + 1) * faces.dimension));
    }
    std::sort(corners.begin(), corners.end());
    std::vector<double> flat;
    for (const auto& c : corners) flat.insert(flat.end(), c.begin(), c.end());
    key.insert(flat);
  }
  return key;
}

std::map<Index, double> region_volumes(const Mesh& m) {
  std::map<Index, double> out;
  for (std::size_t c = 0; c < m.cell_count(); ++c) out[m.has_regions() ? m.regions[c] : 0] += cell_measure(m, c);
  return out;
}

inline double hull_measure(const Mesh& m) {
  const Mesh faces = hull(m);
  double sum = 0;
  const int d = faces.dimension;
  auto at = [&](std::size_t f, int i, int k) {
    return faces.points[static_cast<std::size_t>(faces.cells[f * (faces.cell_dimension + 1) + i]) * d + k];
  };
  for (std::size_t f = 0; f < faces.cell_count(); ++f) {
    if (faces.cell_dimension == 1) {
      sum += std::hypot(at(f, 1, 0) - at(f, 0, 0), at(f, 1, 1) - at(f, 0, 1));
    } else {
      double u[3], w[3];
      for (int k = 0; k < 3; ++k) {
        u[k] = at(f, 1, k) - at(f, 0, k);
        w[k] = at(f, 2, k) - at(f, 0, k);
      }
      sum += 0.5 * std::sqrt(std::pow(u[1] * w[2] - u[2] * w[1], 2) + std::pow(u[2] * w[0] - u[0] * w[2], 2) +
                             std::pow(u[0] * w[1] - u[1] * w[0], 2));
    }
  }
  return sum;
}

// The lowest value relative to the target's threshold and its further bounds (1: all met),
// computed here from the cells' values.
inline double worst_relative(const Mesh& m, const refine::Target& t) {
  std::vector<refine::Bound> all{{t.measure, t.threshold >= 0 ? t.threshold : default_threshold(t.measure)}};
  all.insert(all.end(), t.also.begin(), t.also.end());
  double lowest = HUGE_VAL;
  for (const refine::Bound& b : all)
    for (double v : cell_quality(m, b.measure)) lowest = std::min(lowest, relative_to_bound(b.measure, v, b.threshold));
  return lowest;
}

// Checks every invariant of refine() for one input and its parameters.
inline RefineResult check_invariants(const Mesh& input, const RefineParams& params, const std::string& what) {
  const BoundaryPolicy policy = params.boundary;
  const QualityMeasure measure = params.target.measure;
  const RefineResult r = refine::refine(input, params, nullptr, what);
  const std::string label =
      what + " (" + std::string(boundary_policy_name(policy)) + ", " + std::string(measure_name(measure)) + ")";
  const double before = worst(input, measure), after = worst(r.mesh, measure);
  if (!params.target.also.empty()) {
    // With further bounds the objective is the lowest relative value: it never gets worse.
    const double rb = worst_relative(input, params.target), ra = worst_relative(r.mesh, params.target);
    if (!(ra >= rb)) qFatal("%s: the worst relative value got worse: %g -> %g", label.c_str(), rb, ra);
  } else if (lower_is_worse(measure)) {
    if (!(after >= before)) qFatal("%s: the worst cell got worse: %g -> %g", label.c_str(), before, after);
  } else if (!(after <= before)) {
    qFatal("%s: the worst cell got worse: %g -> %g", label.c_str(), before, after);
  }
  const OrientationCount o = count_orientations(r.mesh);
  if (o.negative != 0 || o.degenerate > count_orientations(input).degenerate)
    qFatal("%s: %zu inverted and %zu degenerate cells", label.c_str(), o.negative, o.degenerate);
  validate(r.mesh, label);
  // Every vertex is in a cell, as in the input (a vertex an operation removed, by an edge
  // contraction or inside an insertion's cavity, is left out).
  const auto unused = [](const Mesh& m) {
    std::vector<char> used(m.vertex_count(), 0);
    for (const Index v : m.cells) used[static_cast<std::size_t>(v)] = 1;
    return static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  };
  if (unused(r.mesh) > unused(input))
    qFatal("%s: %zu vertices in no cell (the input has %zu)", label.c_str(), unused(r.mesh), unused(input));
  if (policy != BoundaryPolicy::Free) {
    const auto vb = region_volumes(input), va = region_volumes(r.mesh);
    if (vb.size() != va.size()) qFatal("%s: regions changed", label.c_str());
    for (const auto& [region, volume] : vb) {
      const double tolerance = (policy == BoundaryPolicy::Keep ? 1e-11 : 1e-9) * std::abs(volume);
      if (!(std::abs(va.at(region) - volume) <= tolerance))
        qFatal("%s: region %d volume %.17g -> %.17g", label.c_str(), region, volume, va.at(region));
    }
  }
  if (policy == BoundaryPolicy::Keep && boundary_key(input) != boundary_key(r.mesh))
    qFatal("%s: the boundary or an interface changed", label.c_str());
  if (policy == BoundaryPolicy::Shape) {
    const double hb = hull_measure(input), ha = hull_measure(r.mesh);
    if (!(std::abs(hb - ha) <= 1e-9 * hb)) qFatal("%s: the boundary's measure changed %g -> %g", label.c_str(), hb, ha);
  }
  if (!r.changed && r.mesh.points != input.points) qFatal("%s: unchanged, yet the mesh differs", label.c_str());
  if (r.history.empty() || r.history.front().iteration != 0) qFatal("%s: no history", label.c_str());
  // The result is the best row of the history, and says whether that meets the target.
  if (r.best_iteration >= r.history.size())
    qFatal("%s: best iteration %zu of %zu", label.c_str(), r.best_iteration, r.history.size());
  const Iteration& best = r.history[r.best_iteration];
  if (r.changed && params.target.classes.empty() && !(std::abs(best.worst - after) <= 1e-9 * (1.0 + std::abs(after))))
    qFatal("%s: the result's worst %.17g is not its best row's %.17g", label.c_str(), after, best.worst);
  if (r.target_met != (best.below == 0) || (r.stop == refine::StopReason::TargetMet && !r.target_met))
    qFatal("%s: target met %d, the best row misses it in %zu cells, stop %s", label.c_str(), int(r.target_met),
           best.below, std::string(refine::stop_reason_name(r.stop)).c_str());
  return r;
}

inline RefineResult check_invariants(const Mesh& input, BoundaryPolicy policy, const std::string& what,
                                     int iterations = 30, QualityMeasure measure = QualityMeasure::Shape,
                                     Strategy strategy = Strategy::Auto, double growth = 3.0) {
  RefineParams params;
  params.max_growth = growth;
  params.strategy = strategy;
  params.boundary = policy;
  params.max_iterations = iterations;
  params.target.measure = measure;
  return check_invariants(input, params, what);
}

inline Mesh box(int n, double bad, std::uint64_t seed = 3, double jitter = 0.15) {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = n;
  p.bad_fraction = bad;
  p.seed = seed;
  p.jitter = jitter;
  return box_tetrahedra(p);
}

inline Mesh square(int n, double bad, std::uint64_t seed = 3) {
  SquareSampleParams p;
  p.nx = p.ny = n;
  p.bad_fraction = bad;
  p.seed = seed;
  return square_triangles(p);
}

inline Mesh mesh_poly(const std::string& file) {
  engines::MeshRequest request;
  request.input = io::read_poly(file);
  return engines::make_engine("cgal2d")->mesh(request).mesh;
}

}  // namespace amesh::test
