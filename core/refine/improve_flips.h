// Topological changes: face flips (2D edge flip, 3D 2-3 flip) and edge removal (3-2, 4-4 and
// larger rings, the best retriangulation by dynamic programming).
// Part of core/refine/improve.cpp's translation unit (see improver.h).
#pragma once

#include "core/refine/improver.h"

namespace amesh::refine::detail {

template <int D>
double ImproverD<D>::flip_cells(Index id, int i, double floor, std::array<Cell, D>& created, Index* other) const {
  const Index n = neighbour(id, i);
  if (n < 0 || reg_[n] != reg_[id]) return kInvalid;
  const Cell& t = c_[id];
  Index apex = -1;
  for (Index w : c_[n])
    if (!has(t, w)) apex = w;
  if (apex < 0 || edge_exists(t[i], apex)) return kInvalid;
  if (live_ + D - 2 > max_cells_) return kInvalid;
  double after = HUGE_VAL;
  int m = 0;
  for (int j = 0; j <= D; ++j) {
    if (j == i) continue;
    Cell c = t;
    c[j] = apex;
    after = std::min(after, evaluate(c));
    if (!(after > floor)) return kInvalid;
    created[m++] = c;
  }
  if (other) *other = n;
  return after;
}

template <int D>
void ImproverD<D>::replace_pair(Index id, Index n, const std::array<Cell, D>& created) {
  const Index region = reg_[id], parent = parent_[id];
  kill(id);
  kill(n);
  for (const Cell& c : created) add(c, region, parent);
}

template <int D>
bool ImproverD<D>::flip_face(Index id, int i) {
  const Index n = neighbour(id, i);
  if (n < 0) return false;
  const double before = std::min(q_[id], q_[n]);
  std::array<Cell, D> created{};
  const double after = flip_cells(id, i, before, created, nullptr);
  if (!(after > before + improvement_margin(before))) return false;
  replace_pair(id, n, created);
  return true;
}

template <int D>
bool ImproverD<D>::edge_ring(Index a, Index b, std::vector<Index>& ring_cells, std::vector<Index>& u) const {
  for (Index s : star_[a])
    if (has(c_[s], b)) ring_cells.push_back(s);
  const std::size_t n = ring_cells.size();
  if (n < 3 || n > kMaxRing) return false;
  const Index region = reg_[ring_cells[0]];
  std::vector<std::array<Index, 2>> others;
  for (Index s : ring_cells) {
    if (reg_[s] != region) return false;
    std::array<Index, 2> o{};
    int k = 0;
    for (Index w : c_[s])
      if (w != a && w != b) o[k++] = w;
    others.push_back(o);
  }
  // Order the ring: a closed cycle in which every vertex appears twice.
  u = {others[0][0], others[0][1]};
  std::vector<std::uint8_t> used(n, 0);
  used[0] = 1;
  while (u.size() < n + 1) {
    const Index last = u.back();
    bool found = false;
    for (std::size_t s = 0; s < n; ++s) {
      if (used[s]) continue;
      if (others[s][0] == last || others[s][1] == last) {
        used[s] = 1;
        u.push_back(others[s][0] == last ? others[s][1] : others[s][0]);
        found = true;
        break;
      }
    }
    if (!found) return false;  // an open ring: (a, b) is on the boundary
  }
  if (u.back() != u.front()) return false;
  u.pop_back();
  if (predicates::orient3d(p_[a].data(), p_[b].data(), p_[u[0]].data(), p_[u[1]].data()) < 0)
    std::reverse(u.begin(), u.end());
  return true;
}

// Edge removal (3D): the ring of cells around the interior edge (a, b) is retriangulated by the
// triangulation of its ring polygon that maximises the worst new cell (3-2, 4-4, ... flips).
template <int D>
bool ImproverD<D>::remove_edge(Index a, Index b) {
  static_assert(D == 3 || D == 2);
  if constexpr (D == 2) {
    return false;
  } else {
    std::vector<Index> ring_cells, u;
    if (!edge_ring(a, b, ring_cells, u)) return false;
    const std::size_t n = ring_cells.size();
    const Index region = reg_[ring_cells[0]];
    double before = HUGE_VAL;
    for (Index s : ring_cells) before = std::min(before, q_[s]);
    // Triangle (i, k, j), i < k < j, of the ring polygon gives the cells (a, ui, uk, uj) and
    // (b, uj, uk, ui).
    const auto N = static_cast<int>(n);
    auto diagonal_ok = [&](int i, int j) { return j == i + 1 || (i == 0 && j == N - 1) || !edge_exists(u[i], u[j]); };
    std::vector<double> best(n * n, HUGE_VAL);
    std::vector<int> choice(n * n, -1);
    for (int length = 2; length < N; ++length) {
      for (int i = 0; i + length < N; ++i) {
        const int j = i + length;
        double value = kInvalid;
        if (diagonal_ok(i, j)) {
          for (int k = i + 1; k < j; ++k) {
            const double sub = std::min(best[i * n + k], best[k * n + j]);
            if (!(sub > value) || !(sub > before)) continue;
            const double t = std::min(evaluate(Cell{a, u[i], u[k], u[j]}), evaluate(Cell{b, u[j], u[k], u[i]}));
            const double m = std::min(sub, t);
            if (m > value) {
              value = m;
              choice[i * n + j] = k;
            }
          }
        }
        best[i * n + j] = value;
      }
    }
    if (live_ + 2 * (n - 2) - n > max_cells_) return false;
    const double after = best[n - 1];
    if (!(after > before + improvement_margin(before))) return false;
    std::vector<std::array<int, 2>> stack{{0, N - 1}};
    std::vector<Cell> created;
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (j - i < 2) continue;
      const int k = choice[i * n + j];
      if (k < 0) return false;
      created.push_back(Cell{a, u[i], u[k], u[j]});
      created.push_back(Cell{b, u[j], u[k], u[i]});
      stack.push_back({i, k});
      stack.push_back({k, j});
    }
    const Index parent = parent_[ring_cells[0]];
    for (Index s : ring_cells) kill(s);
    for (const Cell& c : created) add(c, region, parent);
    return true;
  }
}

template <int D>
double ImproverD<D>::contraction(Index a, Index b, bool better, std::vector<std::pair<Cell, Index>>* created) const {
  if (kind_[a] != kInterior) return kInvalid;
  double before = HUGE_VAL, old_volume = 0, new_volume = 0, after = HUGE_VAL;
  bool joined = false;
  for (Index s : star_[a]) {
    before = std::min(before, q_[s]);
    old_volume += volume(c_[s]);
    joined = joined || has(c_[s], b);
  }
  if (!joined) return kInvalid;  // (not an edge)
  for (Index s : star_[a]) {
    if (has(c_[s], b)) continue;
    Cell c = c_[s];
    for (Index& v : c)
      if (v == a) v = b;
    after = std::min(after, evaluate(c));
    if (!(after > (better ? before + improvement_margin(before) : kInvalid))) return kInvalid;
    new_volume += volume(c);
    if (created) created->push_back({c, s});
  }
  if (!(std::abs(new_volume - old_volume) <= 1e-9 * old_volume)) return kInvalid;
  return after;
}

template <int D>
void ImproverD<D>::contract(Index a, const std::vector<std::pair<Cell, Index>>& created) {
  std::vector<std::pair<Index, Index>> origin;  // region, parent of each new cell
  for (const auto& [c, s] : created) origin.push_back({reg_[s], parent_[s]});
  const std::vector<Index> old = star_[a];
  for (Index s : old) kill(s);
  for (std::size_t k = 0; k < created.size(); ++k) add(created[k].first, origin[k].first, origin[k].second);
}

template <int D>
bool ImproverD<D>::contract_cell_edge(const Cell& cell, PassStats& stats, bool composite) {
  if (!contracts_) return false;
  // The cell's edges either way, by the worst cell each contraction makes.
  std::vector<std::pair<double, std::pair<Index, Index>>> options;
  for (int i = 0; i <= D; ++i)
    for (int j = 0; j <= D; ++j)
      if (i != j)
        if (const double value = contraction(cell[i], cell[j], false, nullptr); value > kInvalid)
          options.push_back({value, {cell[i], cell[j]}});
  std::sort(options.begin(), options.end(), std::greater<>());
  constexpr std::size_t kTried = 3;
  constexpr int kRepairRounds = 8;
  for (std::size_t k = 0; k < options.size() && k < kTried; ++k) {
    const auto [a, b] = options[k].second;
    std::vector<std::pair<Cell, Index>> created;
    if (contraction(a, b, true, &created) > kInvalid) {  // better at once
      contract(a, created);
      ++stats.contractions;
      return true;
    }
    if (!composite) continue;
    // Else as a composite (see insert_and_repair): the contraction, then the worst of the cells
    // it made repaired by edge removal, flips and smoothing; kept only if all of it beats the
    // cells it replaced.
    created.clear();
    if (!(contraction(a, b, false, &created) > kInvalid)) continue;
    begin_journal();
    contract(a, created);
    PassStats local;
    if (!repair_composite(kRepairRounds, local)) {
      rollback();
      continue;
    }
    journal_.on = false;
    stats.flips += local.flips;
    stats.removals += local.removals;
    stats.smoothed += local.smoothed;
    ++stats.contractions;
    return true;
  }
  return false;
}

template <int D>
bool ImproverD<D>::force_operation(std::size_t skip, std::string* what) {
  if (D != 3 || !contracts_) return false;
  double worst = HUGE_VAL;
  for (std::size_t id = 0; id < c_.size(); ++id)
    if (alive_[id]) worst = std::min(worst, q_[id]);
  if (!(worst < HUGE_VAL)) return false;
  // At the worst cells (ties count: the optimiser leaves several cells at one value): every
  // contraction of an interior vertex into a vertex of its star, and every flip of a face, best
  // first by the worst cell each makes. (Contraction: {a, b}; flip: {cell, -1 - face}.)
  std::vector<std::pair<double, std::pair<Index, Index>>> options;
  std::vector<Index> seen;
  std::vector<std::array<Index, D>> faces;  // (a face two of the worst cells share is one option)
  for (std::size_t id = 0; id < c_.size(); ++id) {
    if (!alive_[id] || q_[id] > worst + 1e-6 * (1.0 + std::abs(worst))) continue;
    std::array<Cell, D> created{};
    for (int i = 0; i <= D; ++i) {
      std::array<Index, D> face{};
      for (int k = 0, m = 0; k <= D; ++k)
        if (k != i) face[m++] = c_[id][k];
      std::sort(face.begin(), face.end());
      if (std::find(faces.begin(), faces.end(), face) != faces.end()) continue;
      faces.push_back(face);
      if (const double value = flip_cells(static_cast<Index>(id), i, kInvalid, created, nullptr); value > kInvalid)
        options.push_back({value, {static_cast<Index>(id), -1 - i}});
    }
    for (Index a : c_[id]) {
      if (kind_[a] != kInterior || std::find(seen.begin(), seen.end(), a) != seen.end()) continue;
      seen.push_back(a);
      std::vector<Index> around;
      for (Index s : star_[a])
        for (Index b : c_[s])
          if (b != a && std::find(around.begin(), around.end(), b) == around.end()) around.push_back(b);
      for (Index b : around)
        if (const double value = contraction(a, b, false, nullptr); value > kInvalid)
          options.push_back({value, {a, b}});
    }
  }
  if (skip >= options.size()) return false;
  std::stable_sort(options.begin(), options.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const auto [a, b] = options[skip].second;
  if (b < 0) {
    std::array<Cell, D> created{};
    Index n = -1;
    if (!(flip_cells(a, -1 - b, kInvalid, created, &n) > kInvalid)) return false;
    const Cell t = c_[a];
    replace_pair(a, n, created);
    if (what) {
      std::ostringstream s;
      s << "face";
      for (int k = 0; k <= D; ++k)
        if (k != -1 - b) s << ' ' << t[k];
      s << " flipped";
      *what = s.str();
    }
    return true;
  }
  std::vector<std::pair<Cell, Index>> created;
  if (!(contraction(a, b, false, &created) > kInvalid)) return false;
  contract(a, created);
  if (what) *what = "vertex " + std::to_string(a) + " contracted into " + std::to_string(b);
  return true;
}

// Edge removal, flips, then smoothing of the cell's vertices: true when one of them did something.
template <int D>
bool ImproverD<D>::improve_topology_or_smooth(Index id, PassStats& stats) {
  if (change_topology(id, stats)) return true;
  return smooth_vertices(c_[id], stats);
}

// The cell's edges removed, or its faces flipped (the first that improves): true when one was.
template <int D>
bool ImproverD<D>::change_topology(Index id, PassStats& stats) {
  const Cell cell = c_[id];
  if constexpr (D == 3) {
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (remove_edge(cell[i], cell[j])) {
          ++stats.removals;
          return true;
        }
  }
  for (int i = 0; i <= D; ++i)
    if (flip_face(id, i)) {
      ++stats.flips;
      return true;
    }
  return false;
}

}  // namespace amesh::refine::detail
