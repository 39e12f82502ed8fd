// Vertex smoothing: the position of a vertex that maximises the worst cell of its star, within
// its constraint, accepted only when that worst cell gets strictly better.
// Part of core/refine/improve.cpp's translation unit (see improver.h).
#pragma once

#include "core/refine/improver.h"

namespace amesh::refine::detail {

// Whether moving v to `candidate` folds one of its constrained faces or takes it out of its
// plane (3D).
template <int D>
bool ImproverD<D>::folds_at(Index v, const Pt<D>& candidate,
                            const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const {
  for (const auto& [face, before] : faces) {
    Pt<D> after;
    if constexpr (D == 3) {
      auto at = [&](Index w) { return w == v ? candidate : p_[w]; };
      after = cross(simplex::sub<3>(at(face[1]), at(face[0])), simplex::sub<3>(at(face[2]), at(face[0])));
    } else {
      const Pt<2> a = face[0] == v ? candidate : p_[face[0]];
      const Pt<2> b = face[1] == v ? candidate : p_[face[1]];
      after = simplex::sub<2>(b, a);
    }
    if (!(simplex::dot<D>(after, before) > 0.0)) return true;
    if constexpr (D == 3) {
      // Stay in the face's plane: no more than round-off out of it.
      const double nb = std::sqrt(simplex::dot<3>(before, before));
      const double na = std::sqrt(simplex::dot<3>(after, after));
      if (simplex::dot<3>(after, before) < (1.0 - 1e-9) * na * nb) return true;
    }
  }
  return false;
}

template <int D>
double ImproverD<D>::star_worst(Index v, const std::vector<Cell>& cells, const Pt<D>& candidate, double floor,
                                std::vector<double>& fc) const {
  const std::size_t n = cells.size();
  fc.assign(n, 0.0);
  double worst = HUGE_VAL;
  for (std::size_t s = 0; s < n && worst > floor; ++s) {
    fc[s] = evaluate_moved(cells[s], v, candidate);
    worst = std::min(worst, fc[s]);
  }
  return worst;
}

template <int D>
void ImproverD<D>::try_centroid(Index v, StarState& s, const Pt<D>& centroid, Kind kind, const Pt<D>& dir,
                                const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const {
  Pt<D> candidate = s.position;
  const Pt<D> offset = project(simplex::sub<D>(centroid, s.position), kind, dir);
  for (int k = 0; k < D; ++k) candidate[k] += offset[k];
  if (!faces.empty() && folds_at(v, candidate, faces)) return;
  std::vector<double> fc;
  const double w = star_worst(v, s.cells, candidate, s.current, fc);
  if (w > s.current) {
    s.position = candidate;
    s.f = std::move(fc);
    s.current = w;
  }
}

template <int D>
void ImproverD<D>::star_gradients(Index v, const StarState& s, double h, std::vector<Pt<D>>& g) const {
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    for (int k = 0; k < D; ++k) {
      Pt<D> a = s.position, b = s.position;
      a[k] += h;
      b[k] -= h;
      const double fa = evaluate_moved(s.cells[c], v, a);
      const double fb = evaluate_moved(s.cells[c], v, b);
      if (fa > kInvalid && fb > kInvalid) {
        g[c][k] = (fa - fb) / (2 * h);
      } else if (fa > kInvalid) {
        g[c][k] = (fa - s.f[c]) / h;
      } else if (fb > kInvalid) {
        g[c][k] = (s.f[c] - fb) / h;
      } else {
        g[c][k] = 0.0;
      }
    }
  }
}

template <int D>
Pt<D> ImproverD<D>::ascent_direction(const StarState& s, const std::vector<Pt<D>>& g, double tolerance, Kind kind,
                                     const Pt<D>& dir) const {
  std::vector<std::size_t> active;
  for (std::size_t c = 0; c < s.cells.size(); ++c)
    if (s.f[c] <= s.current + tolerance) active.push_back(c);
  Pt<D> d = project(g[active[0]], kind, dir);
  for (int round = 0; round < 30 && active.size() > 1; ++round) {
    std::size_t best = active[0];
    double lowest = HUGE_VAL;
    for (std::size_t c : active) {
      const double x = simplex::dot<D>(project(g[c], kind, dir), d);
      if (x < lowest) {
        lowest = x;
        best = c;
      }
    }
    const Pt<D> e = project(g[best], kind, dir);
    const Pt<D> diff = simplex::sub<D>(e, d);
    const double dd = simplex::dot<D>(diff, diff);
    if (!(dd > 0.0)) break;
    const double t = std::clamp(-simplex::dot<D>(d, diff) / dd, 0.0, 1.0);
    if (t <= 0.0) break;
    for (int k = 0; k < D; ++k) d[k] += t * diff[k];
  }
  return d;
}

template <int D>
bool ImproverD<D>::line_search(Index v, StarState& s, const std::vector<Pt<D>>& g, const Pt<D>& d, double tolerance,
                               double length, const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const {
  const double dnorm2 = simplex::dot<D>(d, d);
  const double dnorm = std::sqrt(dnorm2);
  // Step to where the first inactive cell's linear model meets the active minimum.
  double alpha = 0.25 * length / dnorm;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    if (s.f[c] <= s.current + tolerance) continue;
    const double slope = simplex::dot<D>(g[c], d);
    if (slope < dnorm2) {
      const double a = (s.f[c] - s.current) / (dnorm2 - slope);
      if (a > 0.0 && a < alpha) alpha = a;
    }
  }
  for (int halving = 0; halving < 12; ++halving, alpha *= 0.5) {
    Pt<D> candidate = s.position;
    for (int k = 0; k < D; ++k) candidate[k] += alpha * d[k];
    if (!faces.empty() && folds_at(v, candidate, faces)) continue;
    std::vector<double> fc;
    const double worst = star_worst(v, s.cells, candidate, s.current, fc);
    if (worst > s.current + improvement_margin(s.current) * 1e-2) {
      s.position = candidate;
      s.f = std::move(fc);
      s.current = worst;
      return true;
    }
  }
  return false;
}

// Maximises the worst objective of `cells` over the position of `v` (Freitag & Ollivier-Gooch:
// steepest ascent of the active set's minimum-norm gradient, a step to the next crossing), after a
// smart Laplacian step. Returns the best worst value found; `position` holds the best position.
template <int D>
double ImproverD<D>::optimise(Index v, const std::vector<Cell>& cells, Pt<D>& position, Kind kind, const Pt<D>& dir,
                              const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const {
  StarState s{cells, position, std::vector<double>(cells.size()), HUGE_VAL};
  for (std::size_t c = 0; c < cells.size(); ++c) {
    s.f[c] = evaluate_moved(cells[c], v, position);
    s.current = std::min(s.current, s.f[c]);
  }
  // Length scale: the mean distance to the star's vertices.
  double length = 0.0;
  std::size_t count = 0;
  for (const Cell& cell : cells)
    for (Index w : cell)
      if (w != v) {
        const auto d = simplex::sub<D>(p_[w], position);
        length += std::sqrt(simplex::dot<D>(d, d));
        ++count;
      }
  if (count == 0 || !(length > 0.0)) return s.current;
  length /= static_cast<double>(count);
  if (kind != kFixed) {
    Pt<D> centroid{};
    for (const Cell& cell : cells)
      for (Index w : cell)
        if (w != v)
          for (int k = 0; k < D; ++k) centroid[k] += p_[w][k] / static_cast<double>(count);
    try_centroid(v, s, centroid, kind, dir, faces);
  }
  const double h = 1e-6 * length;
  std::vector<Pt<D>> g(cells.size());
  for (int iteration = 0; iteration < 16; ++iteration) {
    if (s.current <= kInvalid) return s.current;
    star_gradients(v, s, h, g);
    const double tolerance = 1e-5 * (1.0 + std::abs(s.current));
    const Pt<D> d = ascent_direction(s, g, tolerance, kind, dir);
    if (!(simplex::dot<D>(d, d) > 1e-30)) break;
    if (!line_search(v, s, g, d, tolerance, length, faces)) break;
  }
  return s.current;
}

template <int D>
bool ImproverD<D>::smooth(Index v) {
  const Kind kind = static_cast<Kind>(kind_[v]);
  if (kind == kFixed || star_[v].empty()) return false;
  std::vector<Cell> cells;
  double before = HUGE_VAL;
  for (Index s : star_[v]) {
    cells.push_back(c_[s]);
    before = std::min(before, q_[s]);
  }
  const auto faces = kind == kPlane || kind == kLine ? constrained_faces_at(v) : decltype(constrained_faces_at(v)){};
  const Pt<D> old = p_[v];
  Pt<D> position = old;
  const double after = optimise(v, cells, position, kind, dir_[v], faces);
  if (!(after > before + improvement_margin(before))) return false;
  if (kind == kPlane || kind == kLine) snap_to_constraint(v, position);
  // (The cells' values before the move, for the journal and for the undo below.)
  std::vector<double> old_values;
  for (Index s : star_[v]) old_values.push_back(q_[s]);
  p_[v] = position;
  for (Index s : star_[v]) q_[s] = evaluate(c_[s]);
  // The snap may cost round-off: undo the move if anything got worse than before.
  double check = HUGE_VAL;
  for (Index s : star_[v]) check = std::min(check, q_[s]);
  if (!(check > before)) {
    p_[v] = old;
    for (std::size_t k = 0; k < star_[v].size(); ++k) q_[star_[v][k]] = old_values[k];
    return false;
  }
  if (journal_.on) {
    journal_.moved.emplace_back(v, old);
    for (std::size_t k = 0; k < star_[v].size(); ++k) note_original(star_[v][k], old_values[k]);
  }
  for (Index s : star_[v])
    for (Index w : c_[s]) stamp(w);
  // Their values changed: the pass looks at them again where they still miss the target.
  added_.insert(added_.end(), star_[v].begin(), star_[v].end());
  return true;
}

// Smooths each vertex of `cell`: true when one moved.
template <int D>
bool ImproverD<D>::smooth_vertices(const Cell& cell, PassStats& stats) {
  bool any = false;
  for (Index v : cell)
    if (smooth(v)) {
      ++stats.smoothed;
      any = true;
    }
  return any;
}

}  // namespace amesh::refine::detail
