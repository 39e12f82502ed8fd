// Vertex insertion: star-shaped cavities around a new vertex (among them the ring of cells around
// each edge of a cell), face splits on the boundary under shape, and the composite insertion
// with its repair and rollback.
// Part of core/refine/improve.cpp's translation unit (see improver.h).
#pragma once

#include "core/refine/improver.h"

namespace amesh::refine::detail {

template <int D>
std::optional<Pt<D>> ImproverD<D>::circumcentre(Index id) const {
  simplex::Matrix<D> m{};
  Pt<D> rhs{};
  const Pt<D>& o = p_[c_[id][0]];
  for (int i = 0; i < D; ++i) {
    const auto e = simplex::sub<D>(p_[c_[id][i + 1]], o);
    for (int k = 0; k < D; ++k) m[i][k] = 2 * e[k];
    rhs[i] = simplex::dot<D>(e, e);
  }
  const double det = simplex::determinant<D>(m);
  if (!(std::abs(det) > 0.0)) return std::nullopt;
  Pt<D> centre{};
  for (int k = 0; k < D; ++k) {
    simplex::Matrix<D> mk = m;
    for (int i = 0; i < D; ++i) mk[i][k] = rhs[i];
    centre[k] = o[k] + simplex::determinant<D>(mk) / det;
  }
  for (double c : centre)
    if (!std::isfinite(c)) return std::nullopt;
  return centre;
}

template <int D>
bool ImproverD<D>::in_circumsphere(Index id, const Pt<D>& x) const {
  simplex::Vertices<D, D> v;
  for (int k = 0; k <= D; ++k) v[k] = p_[c_[id][k]];
  const auto a = simplex::analyse<D, D>(v);
  if (!(a.det_g > 0.0)) return false;
  // Circumcentre from the barycentric form: solve via the edge vectors.
  simplex::Matrix<D> m{};
  Pt<D> rhs{};
  for (int i = 0; i < D; ++i) {
    const auto e = simplex::sub<D>(v[i + 1], v[0]);
    for (int k = 0; k < D; ++k) m[i][k] = 2 * e[k];
    rhs[i] = simplex::dot<D>(e, e);
  }
  const double det = simplex::determinant<D>(m);
  if (!(std::abs(det) > 0.0)) return false;
  Pt<D> centre{};
  for (int k = 0; k < D; ++k) {
    simplex::Matrix<D> mk = m;
    for (int i = 0; i < D; ++i) mk[i][k] = rhs[i];
    centre[k] = simplex::determinant<D>(mk) / det;
  }
  const double r2 = simplex::dot<D>(centre, centre);
  const auto d = simplex::sub<D>(simplex::sub<D>(x, v[0]), centre);
  return simplex::dot<D>(d, d) < r2;
}

// The cell outside `cavity` across the face of `c` that does not hold v, or -1.
template <int D>
Index ImproverD<D>::cell_behind(const Cell& c, Index v, const std::vector<Index>& cavity) const {
  std::array<Index, D> face{};
  int n = 0;
  for (Index w : c)
    if (w != v) face[n++] = w;
  for (Index s : star_[face[0]]) {
    if (std::find(cavity.begin(), cavity.end(), s) != cavity.end()) continue;
    bool all = true;
    for (int k = 1; k < D && all; ++k) all = has(c_[s], face[k]);
    if (all) return s;
  }
  return -1;
}

// Shrinks `cavity` (which holds `id`) until the vertex v sees every cavity face from inside,
// keeping it connected to `id`; fills `created` with the new cells (empty: impossible).
template <int D>
void ImproverD<D>::star_cavity(Index id, Index v, std::vector<Index>& cavity, std::vector<Cell>& created) const {
  for (int round = 0; round < 64; ++round) {
    created.clear();
    Index offender = -1;
    for (Index s : cavity) {
      for (int i = 0; i <= D && offender < 0; ++i) {
        const Index nb = neighbour(s, i);
        if (nb >= 0 && std::find(cavity.begin(), cavity.end(), nb) != cavity.end()) continue;
        Cell c = c_[s];
        c[i] = v;
        if (evaluate(c) <= kInvalid) offender = s;
        created.push_back(c);
      }
      if (offender >= 0) break;
    }
    if (offender < 0) return;
    if (offender == id) break;
    cavity.erase(std::find(cavity.begin(), cavity.end(), offender));
    std::vector<Index> connected{id};
    for (std::size_t front = 0; front < connected.size(); ++front) {
      const Index s = connected[front];
      for (int i = 0; i <= D; ++i) {
        const Index nb = neighbour(s, i);
        if (nb < 0 || std::find(cavity.begin(), cavity.end(), nb) == cavity.end()) continue;
        if (std::find(connected.begin(), connected.end(), nb) == connected.end()) connected.push_back(nb);
      }
    }
    cavity = std::move(connected);
  }
  created.clear();
}

// Inserts a vertex inside `id`: several cavities are tried (the cell alone, the cell and its
// neighbours, the cells whose circumsphere holds the barycentre), each shrunk until the new
// vertex sees all of its faces and never grown across a constrained face; the new vertex is
// smoothed within each, and the best is kept if it improves the worst cell it replaces.
// The cell holding x, walking from `start` towards it (-1: x lies outside the domain or beyond
// a constrained face, or the walk failed).
template <int D>
Index ImproverD<D>::locate(Index start, const Pt<D>& x) const {
  Index s = start;
  for (int step = 0; step < 200; ++step) {
    int exit = -1;
    for (int i = 0; i <= D && exit < 0; ++i) {
      Cell c = c_[s];
      simplex::Vertices<D, D> vs;
      for (int k = 0; k <= D; ++k) vs[k] = k == i ? x : p_[c[k]];
      int sign = 0;
      if constexpr (D == 3) {
        sign = predicates::orient3d(vs[0].data(), vs[1].data(), vs[2].data(), vs[3].data());
      } else {
        sign = predicates::orient2d(vs[0].data(), vs[1].data(), vs[2].data());
      }
      if (sign < 0) exit = i;
    }
    if (exit < 0) return s;
    const Index next = neighbour(s, exit);
    if (next < 0 || reg_[next] != reg_[start]) return -1;
    s = next;
  }
  return -1;
}

template <int D>
std::vector<Index> ImproverD<D>::delaunay_cavity(Index seed, const Pt<D>& x) const {
  std::vector<Index> cavity{seed};
  for (std::size_t front = 0; front < cavity.size() && cavity.size() < kMaxCavity; ++front) {
    const Index s = cavity[front];
    for (int i = 0; i <= D; ++i) {
      const Index nb = neighbour(s, i);
      if (nb < 0 || reg_[nb] != reg_[seed]) continue;
      if (std::find(cavity.begin(), cavity.end(), nb) != cavity.end()) continue;
      if (in_circumsphere(nb, x)) cavity.push_back(nb);
    }
  }
  return cavity;
}

template <int D>
std::vector<typename ImproverD<D>::Candidate> ImproverD<D>::insertion_candidates(Index id, const Pt<D>& x) const {
  std::vector<Candidate> candidates;
  candidates.push_back({x, id, {id}});
  std::vector<Index> near{id};
  for (int i = 0; i <= D; ++i) {
    const Index nb = neighbour(id, i);
    if (nb >= 0 && reg_[nb] == reg_[id]) near.push_back(nb);
  }
  if (near.size() > 1) candidates.push_back({x, id, near});
  std::vector<Index> delaunay = delaunay_cavity(id, x);
  if (delaunay.size() > near.size()) candidates.push_back({x, id, std::move(delaunay)});
  if (const auto centre = circumcentre(id)) {
    const Index holder = locate(id, *centre);
    if (holder >= 0) candidates.push_back({*centre, holder, delaunay_cavity(holder, *centre)});
  }
  if constexpr (D == 3) {
    // The ring of cells around each edge of the cell: a new vertex there replaces the edge's
    // fan by two cells, which is what a badly split fan at a boundary edge (whose end
    // vertices may not move) needs.
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Index a = c_[id][i], b = c_[id][j];
        std::vector<Index> ring;
        Pt<D> centre{};
        std::size_t count = 0;
        for (Index s : star_[a]) {
          if (!has(c_[s], b) || reg_[s] != reg_[id]) continue;
          ring.push_back(s);
          for (Index w : c_[s])
            if (w != a && w != b) {
              for (int k = 0; k < D; ++k) centre[k] += p_[w][k];
              ++count;
            }
        }
        if (ring.size() < 2 || count == 0) continue;
        Pt<D> start{};
        for (int k = 0; k < D; ++k)
          start[k] = 0.25 * (p_[a][k] + p_[b][k]) + 0.5 * centre[k] / static_cast<double>(count);
        candidates.push_back({start, id, std::move(ring)});
      }
  }
  return candidates;
}

template <int D>
std::optional<typename ImproverD<D>::Trial> ImproverD<D>::try_cavity(Index seed, Index v, std::vector<Index>& cavity,
                                                                     Index must, const Pt<D>& start) {
  Trial t;
  star_cavity(seed, v, cavity, t.created);
  if (t.created.empty() || std::find(cavity.begin(), cavity.end(), must) == cavity.end()) return std::nullopt;
  if (live_ + t.created.size() - cavity.size() > max_cells_) return std::nullopt;
  double old_volume = 0.0, new_volume = 0.0;
  for (Index s : cavity) {
    t.before = std::min(t.before, q_[s]);
    old_volume += volume(c_[s]);
  }
  for (const Cell& c : t.created) new_volume += volume(c);
  if (!(std::abs(new_volume - old_volume) <= 1e-9 * std::abs(old_volume))) return std::nullopt;
  t.position = start;
  t.after = optimise(v, t.created, t.position, kInterior, Pt<D>{}, {});
  return t;
}

// Inserts a vertex for `id`: several candidates are tried (insertion_candidates), each shrunk until
// the new vertex sees all of its faces and never grown across a constrained face; the new vertex
// is smoothed within each, and the best is kept if it improves the worst cell it replaces (which
// must include `id`). The best cavity is then grown across the faces of its worst new cells.
template <int D>
bool ImproverD<D>::insert(Index id, bool force) {
  if (live_ + D > max_cells_) return false;  // a cell alone becomes D + 1
  Pt<D> x{};
  for (Index w : c_[id])
    for (int k = 0; k < D; ++k) x[k] += p_[w][k] / (D + 1);
  std::vector<Candidate> candidates = insertion_candidates(id, x);

  const auto v = static_cast<Index>(p_.size());
  p_.push_back(x);
  star_.emplace_back();
  double best_gain = -HUGE_VAL;
  std::vector<Index> best_cavity;
  std::vector<Cell> best_cells;
  Pt<D> best_position{};
  Index best_seed = id;
  for (auto& candidate : candidates) {
    p_[v] = candidate.point;
    std::optional<Trial> t = try_cavity(candidate.seed, v, candidate.cavity, id, candidate.point);
    if (!t) continue;
    if (force ? !(t->after > kInvalid) : !(t->after > t->before + improvement_margin(t->before))) continue;
    // Compare cavities by how far the new worst lies above the old one (forced: by the new
    // worst itself, which the repair after it must lift).
    const double gain = force ? t->after : t->after - t->before;
    if (gain > best_gain) {
      best_gain = gain;
      best_cavity = candidate.cavity;
      best_cells = std::move(t->created);
      best_position = t->position;
      best_seed = candidate.seed;
    }
  }
  if (best_cells.empty()) {
    p_.pop_back();
    star_.pop_back();
    return false;
  }
  // Grow the best cavity across the faces of its worst new cells (Klingner & Shewchuk's
  // cavity improvement, greedily): a face that limits the new vertex disappears when the cell
  // behind it joins the cavity.
  double best_after = force ? best_gain : best_gain + [&] {
    double b = HUGE_VAL;
    for (Index s : best_cavity) b = std::min(b, q_[s]);
    return b;
  }();
  for (int growth = 0; growth < 16; ++growth) {
    p_[v] = best_position;
    std::vector<std::pair<double, std::size_t>> worst;
    for (std::size_t k = 0; k < best_cells.size(); ++k) worst.emplace_back(evaluate(best_cells[k]), k);
    std::sort(worst.begin(), worst.end());
    bool grown = false;
    for (std::size_t w = 0; w < std::min<std::size_t>(3, worst.size()) && !grown; ++w) {
      const Index behind = cell_behind(best_cells[worst[w].second], v, best_cavity);
      if (behind < 0 || reg_[behind] != reg_[id]) continue;
      std::vector<Index> cavity = best_cavity;
      cavity.push_back(behind);
      std::optional<Trial> t = try_cavity(best_seed, v, cavity, behind, best_position);
      if (!t) continue;
      if ((!force && !(t->after > t->before + improvement_margin(t->before))) ||
          !(t->after > best_after + improvement_margin(best_after)))
        continue;
      best_after = t->after;
      best_cavity = std::move(cavity);
      best_cells = std::move(t->created);
      best_position = t->position;
      grown = true;
    }
    if (!grown) break;
  }
  p_[v] = best_position;
  const Index region = reg_[id], parent = parent_[id];
  const std::array<Index, D + 1> source = c_[id];
  for (Index s : best_cavity) kill(s);
  for (const Cell& c : best_cells) add(c, region, parent);
  sources_.push_back(source);
  kind_.push_back(kInterior);  // a new vertex is interior: cavities never cross a constrained face
  dir_.push_back(Pt<D>{});
  return true;
}

// Boundary shape policy: a new vertex at the barycentre of the constrained face opposite vertex
// i of `id` (a boundary edge in 2D, a boundary or interface triangle in 3D), splitting the cells
// on both sides of it; the vertex then slides within the face's line (plane). The domain's
// geometry is unchanged: the face is straight (flat) and its pieces stay in it.
template <int D>
bool ImproverD<D>::keep_split(Index v, const std::vector<Index>& split, const std::vector<Cell>& created,
                              const std::vector<std::size_t>& from, double before, Kind kind, const Pt<D>& direction,
                              const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& pieces,
                              std::array<Index, D + 1> source) {
  Pt<D> position = p_[v];
  const double after = optimise(v, created, position, kind, direction, pieces);
  if (!(after > before + improvement_margin(before))) {
    p_.pop_back();
    star_.pop_back();
    return false;
  }
  p_[v] = position;
  std::vector<std::pair<Index, Index>> keep;  // (region, parent) per split cell
  for (Index s : split) keep.emplace_back(reg_[s], parent_[s]);
  for (Index s : split) kill(s);
  for (std::size_t k = 0; k < created.size(); ++k) add(created[k], keep[from[k]].first, keep[from[k]].second);
  sources_.push_back(source);
  kind_.push_back(kind);
  dir_.push_back(direction);
  return true;
}

template <int D>
bool ImproverD<D>::split_face(Index id, int i) {
  const Index other = neighbour(id, i);
  if (live_ + (other >= 0 ? 2 : 1) * (D - 1) > max_cells_) return false;
  std::array<Index, D> face{};
  int n = 0;
  for (int k = 0; k <= D; ++k)
    if (k != i) face[n++] = c_[id][k];
  Pt<D> x{};
  for (Index w : face)
    for (int k = 0; k < D; ++k) x[k] += p_[w][k] / D;
  const Pt<D> direction = face_direction(face);  // the plane's normal (3D), the line's direction (2D)
  std::vector<Index> split{id};
  if (other >= 0) split.push_back(other);
  const auto v = static_cast<Index>(p_.size());
  p_.push_back(x);
  star_.emplace_back();
  std::vector<Cell> created;
  double before = HUGE_VAL;
  for (Index s : split) {
    before = std::min(before, q_[s]);
    for (int j = 0; j <= D; ++j) {
      if (std::find(face.begin(), face.end(), c_[s][j]) == face.end()) continue;
      Cell c = c_[s];
      c[j] = v;
      created.push_back(c);
    }
  }
  // The pieces of the face, for the no-fold check of the sliding vertex.
  std::vector<std::pair<std::array<Index, D>, Pt<D>>> pieces;
  for (int j = 0; j < D; ++j) {
    std::array<Index, D> piece = face;
    piece[j] = v;
    pieces.emplace_back(piece, face_vector(piece));
  }
  // Each created cell came from one split cell: the one holding its other vertices.
  std::vector<std::size_t> from(created.size(), 0);
  for (std::size_t c = 0; c < created.size(); ++c)
    for (std::size_t k = 0; k < split.size(); ++k) {
      bool all = true;
      for (Index w : created[c])
        if (w != v && !has(c_[split[k]], w)) all = false;
      if (all) from[c] = k;
    }
  return keep_split(v, split, created, from, before, D == 3 ? kPlane : kLine, direction, pieces, c_[id]);
}

template <int D>
bool ImproverD<D>::split_edge(Index a, Index b, bool crease_only) {
  if constexpr (D != 3) {
    return false;
  } else {
    std::vector<Index> ring;
    for (Index s : star_[a])
      if (has(c_[s], b)) ring.push_back(s);
    if (ring.empty() || live_ + ring.size() > max_cells_) return false;
    // The constrained faces holding the edge (an interface face once from each side) and the
    // planes they lie in.
    std::vector<std::array<Index, 3>> faces;
    std::vector<Pt<3>> normals;
    for (Index s : ring)
      for (int i = 0; i <= 3; ++i) {
        if (c_[s][i] == a || c_[s][i] == b || !constrained(s, i)) continue;
        std::array<Index, 3> f{};
        int n = 0;
        for (int k = 0; k <= 3; ++k)
          if (k != i) f[n++] = c_[s][k];
        faces.push_back(f);
        add_direction(normals, face_direction(f));
      }
    if (faces.empty() || normals.size() > 2 || (crease_only && normals.size() != 2)) return false;
    const Kind kind = normals.size() == 1 ? kPlane : kLine;
    const Pt<3> direction = kind == kPlane ? normals[0] : normalised(simplex::sub<3>(p_[b], p_[a]));
    Pt<3> x;
    for (int k = 0; k < 3; ++k) x[k] = 0.5 * (p_[a][k] + p_[b][k]);
    const auto v = static_cast<Index>(p_.size());
    p_.push_back(x);
    star_.emplace_back();
    std::vector<Cell> created;
    double before = HUGE_VAL;
    for (Index s : ring) {
      before = std::min(before, q_[s]);
      for (const Index end : {a, b}) {
        Cell c = c_[s];
        *std::find(c.begin(), c.end(), end) = v;
        created.push_back(c);
      }
    }
    std::vector<std::pair<std::array<Index, 3>, Pt<3>>> pieces;
    for (const auto& f : faces)
      for (const Index end : {a, b}) {
        std::array<Index, 3> piece = f;
        *std::find(piece.begin(), piece.end(), end) = v;
        pieces.emplace_back(piece, face_vector(piece));
      }
    std::vector<std::size_t> from(created.size());
    for (std::size_t k = 0; k < created.size(); ++k) from[k] = k / 2;
    return keep_split(v, ring, created, from, before, kind, direction, pieces, {a, b, a, b});
  }
}

// Insertion that the cell's neighbourhood must first make room for (Klingner & Shewchuk's
// composite operations): the new vertex goes where its worst cell is best even when that is
// below the cells it replaces; then the worst of the cells made or changed is worked on by
// edge removal, flips and smoothing, a few times over. All of it is kept only if the lowest
// value of those cells ends above the lowest of the cells they replace; otherwise it is taken
// back, so the mesh's worst cell is never made worse.
template <int D>
bool ImproverD<D>::repair_composite(int rounds, PassStats& local) {
  for (int round = 0; round < rounds; ++round) {
    if (journal_after() > journal_.before + improvement_margin(journal_.before)) break;
    Index worst = -1;
    double lowest = HUGE_VAL;
    for (std::size_t s = journal_.cells; s < c_.size(); ++s)
      if (alive_[s] && q_[s] < lowest) {
        lowest = q_[s];
        worst = static_cast<Index>(s);
      }
    for (const auto& [v, old] : journal_.moved)
      for (Index s : star_[v])
        if (q_[s] < lowest) {
          lowest = q_[s];
          worst = s;
        }
    if (worst < 0 || !improve_topology_or_smooth(worst, local)) break;
  }
  return journal_after() > journal_.before + improvement_margin(journal_.before);
}

template <int D>
bool ImproverD<D>::insert_and_repair(Index id, PassStats& stats) {
  constexpr int kRepairRounds = 12;
  begin_journal();
  if (!insert(id, true)) {
    rollback();
    return false;
  }
  PassStats local;
  if (!repair_composite(kRepairRounds, local)) {
    rollback();
    return false;
  }
  journal_.on = false;
  stats.flips += local.flips;
  stats.removals += local.removals;
  stats.smoothed += local.smoothed;
  ++stats.insertions;
  return true;
}

}  // namespace amesh::refine::detail
