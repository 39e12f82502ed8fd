// Local mesh improvement: smoothing, flips, edge removal and vertex insertion, each accepted only
// when the worst cell it replaces gets strictly better (so the mesh's worst cell never gets worse).
// Written once for triangles in R^2 and tetrahedra in R^3: a "face" is the (D-1)-simplex opposite
// a vertex of a cell, a face flip replaces the two cells of a face by D cells around the segment
// joining their apexes (the 2D edge flip, the 3D 2-3 flip).
#include "core/refine/improve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "core/predicates.h"
#include "core/simplex.h"

namespace amesh::refine::detail {
namespace {

constexpr double kInvalid = -1e300;
constexpr std::size_t kMaxCavity = 48;
constexpr std::size_t kMaxRing = 9;

double improvement_margin(double old_value) { return 1e-10 * (1.0 + std::abs(old_value)); }

template <int D>
using Pt = std::array<double, D>;

// Validity by the exact orientation predicate: a cell is usable only when strictly positive.
template <int D>
bool positive(const simplex::Vertices<D, D>& v) {
  if constexpr (D == 3) {
    return predicates::orient3d(v[0].data(), v[1].data(), v[2].data(), v[3].data()) > 0;
  } else {
    return predicates::orient2d(v[0].data(), v[1].data(), v[2].data()) > 0;
  }
}

// A positive cell's value of `measure` as an objective (higher is better; see to_objective), from
// the measure table's per-cell value; kInvalid where the value is undefined.
double objective_from_value(QualityMeasure measure, double value) {
  switch (measure) {
    case QualityMeasure::Shape:
      return value > 0.0 ? value : std::numeric_limits<double>::min();
    case QualityMeasure::RadiusRatio:
      return std::abs(value);  // (signed by a rounded measure; the cell is positive)
    case QualityMeasure::RadiusEdgeRatio:
      return value < HUGE_VAL ? -value : kInvalid;
    default:
      return lower_is_worse(measure) ? value : -value;
  }
}

template <int D>
double objective_of(QualityMeasure measure, const simplex::Vertices<D, D>& v) {
  if (!positive<D>(v)) return kInvalid;
  return objective_from_value(measure, measure_value<D, D>(measure, v));
}

// The lowest of the cell's values relative to the bounds (see refine::Target::also).
template <int D>
double objective_of(const std::vector<Bound>& bounds, const simplex::Vertices<D, D>& v) {
  if (!positive<D>(v)) return kInvalid;
  const auto a = simplex::analyse<D, D>(v);
  double lowest = HUGE_VAL;
  for (const Bound& b : bounds) {
    double value = measure_value<D, D>(b.measure, v, a);
    if (b.measure == QualityMeasure::RadiusRatio) value = std::abs(value);
    if (!(value < HUGE_VAL)) return kInvalid;  // (a degenerate radius-edge, as the measure alone judges it)
    lowest = std::min(lowest, relative_to_bound(b.measure, value, b.threshold));
  }
  return lowest;
}

template <int D>
class ImproverD final : public Improver {
 public:
  using Cell = std::array<Index, D + 1>;
  enum Kind : std::uint8_t { kInterior, kFixed, kPlane, kLine, kFree };

  ImproverD(const Mesh& mesh, QualityMeasure measure, BoundaryPolicy policy, bool insertion, std::size_t max_cells,
            std::vector<Bound> bounds)
      : measure_(measure), bounds_(std::move(bounds)), policy_(policy), insertion_(insertion), max_cells_(max_cells) {
    meta_.dimension = mesh.dimension;
    meta_.cell_dimension = mesh.cell_dimension;
    meta_.vertex_attributes = mesh.vertex_attributes;
    meta_.cell_attributes = mesh.cell_attributes;
    has_regions_ = mesh.has_regions();
    const std::size_t nv = mesh.vertex_count();
    const std::size_t nc = mesh.cell_count();
    p_.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < D; ++k) p_[v][k] = mesh.points[v * D + k];
    input_vertices_ = nv;
    star_.resize(nv);
    c_.reserve(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      Cell cell;
      for (int k = 0; k <= D; ++k) cell[k] = mesh.cells[c * (D + 1) + k];
      add(cell, has_regions_ ? mesh.regions[c] : 0, static_cast<Index>(c));
    }
    added_.clear();
    classify_vertices();
  }

  PassStats pass(const std::vector<std::uint8_t>& missing, double requeue_below,
                 const std::function<bool()>& stop) override {
    PassStats stats;
    using Entry = std::pair<double, Index>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    std::size_t k = 0;
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      if (k < missing.size() && missing[k]) queue.emplace(q_[id], static_cast<Index>(id));
      ++k;
    }
    std::size_t budget = 4 * queue.size() + 1000;
    std::vector<std::uint8_t> tries(c_.size(), 0);
    while (!queue.empty() && budget-- > 0) {
      const auto [value, id] = queue.top();
      queue.pop();
      if (!alive_[id] || q_[id] != value) continue;
      if (stop && stop()) break;  // (every cell: a composite insertion can take milliseconds)
      ++stats.attempts;
      if (tries.size() < c_.size()) tries.resize(c_.size(), 0);
      if (tries[id] >= 3) continue;
      ++tries[id];
      added_.clear();
      const bool done = improve_cell(id, stats);
      if (!done) continue;
      for (Index n : added_)
        if (alive_[n] && q_[n] < requeue_below) queue.emplace(q_[n], n);
      if (alive_[id] && q_[id] < requeue_below && q_[id] > value) queue.emplace(q_[id], id);
    }
    return stats;
  }

  double face_bound(std::vector<Index>* face) const override {
    double lowest = HUGE_VAL;
    auto* self = const_cast<ImproverD*>(this);
    const auto v = static_cast<Index>(p_.size());
    self->p_.push_back(Pt<D>{});
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      for (int i = 0; i <= D; ++i) {
        if (!constrained(static_cast<Index>(id), i)) continue;
        Cell c = c_[id];
        const Index apex = c[i];
        c[i] = v;
        Pt<D> position = p_[apex];
        self->p_[v] = position;
        double best = kInvalid;
        for (int round = 0; round < 20; ++round) {
          const double next = optimise(v, {c}, position, kInterior, Pt<D>{}, {});
          if (!(next > best + 1e-9)) {
            best = std::max(best, next);
            break;
          }
          best = next;
        }
        if (best < lowest) {
          lowest = best;
          if (face) {
            face->clear();
            for (int k = 0; k <= D; ++k)
              if (k != i) face->push_back(c_[id][k]);
          }
        }
      }
    }
    self->p_.pop_back();
    return lowest;
  }

  double angle_bound(std::vector<Index>* where, std::string* why) const override {
    // Constrained sub-faces: edges of constrained faces (3D) or their vertices (2D).
    std::map<std::vector<Index>, double> angle;
    auto key_of = [](std::vector<Index> k, Index region) {
      std::sort(k.begin(), k.end());
      k.push_back(region);
      return k;
    };
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      for (int i = 0; i <= D; ++i) {
        if (!constrained(static_cast<Index>(id), i)) continue;
        for (int j = 0; j <= D; ++j) {
          if (j == i) continue;
          // The sub-face of face i without vertex j: an edge (3D) or a vertex (2D).
          std::vector<Index> k;
          for (int m = 0; m <= D; ++m)
            if (m != i && m != j) k.push_back(c_[id][m]);
          angle.emplace(key_of(k, reg_[id]), 0.0);
        }
      }
    }
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      simplex::Vertices<D, D> v;
      for (int k = 0; k <= D; ++k) v[k] = p_[c_[id][k]];
      const auto a = simplex::analyse<D, D>(v);
      constexpr auto pairs = simplex::vertex_pairs<D>();
      for (std::size_t n = 0; n < pairs.size(); ++n) {
        // Faces pairs[n] meet at the sub-face made of the other vertices.
        std::vector<Index> k;
        for (int m = 0; m <= D; ++m)
          if (m != pairs[n][0] && m != pairs[n][1]) k.push_back(c_[id][m]);
        const auto it = angle.find(key_of(k, reg_[id]));
        if (it != angle.end()) it->second += to_degrees(std::acos(a.angle_cos[n]));
      }
    }
    double lowest = HUGE_VAL;
    for (const auto& [k, value] : angle)
      if (value < lowest) {
        lowest = value;
        if (where) where->assign(k.begin(), k.end() - 1);
        if (why) *why = D == 3 ? "the domain's angle at edge" : "the domain's angle at vertex";
      }
    if constexpr (D == 2) grading_bound(angle, lowest, where, why);
    return lowest;
  }

  // 2D under keep: at a boundary vertex whose region's sector of angle theta lies between
  // constrained edges of lengths a <= b, the triangles at the vertex form a fan from one edge
  // to the other; with every angle at least alpha it has at most theta / alpha triangles, and in
  // each the two edges at the vertex differ by at most r(alpha) = sin(largest other angle) /
  // sin(alpha) (1 / sin alpha up to 45 degrees). So b / a <= r(alpha)^floor(theta / alpha):
  // the largest alpha that allows this bounds the minimum angle (a long boundary edge beside a
  // short one, as image meshing leaves, allows little).
  void grading_bound(const std::map<std::vector<Index>, double>& angle, double& lowest, std::vector<Index>* where,
                     std::string* why) const {
    std::map<std::pair<Index, Index>, std::vector<double>> lengths;  // (vertex, region) -> its constrained edges
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      for (int i = 0; i <= D; ++i) {
        if (!constrained(static_cast<Index>(id), i)) continue;
        const Index a = c_[id][(i + 1) % 3], b = c_[id][(i + 2) % 3];
        const double length = std::hypot(p_[a][0] - p_[b][0], p_[a][1] - p_[b][1]);
        lengths[{a, reg_[id]}].push_back(length);
        lengths[{b, reg_[id]}].push_back(length);
      }
    }
    auto ratio_per_triangle = [](double alpha) {  // degrees
      const double largest = std::min(90.0, 180.0 - 2.0 * alpha);
      return std::sin(largest / kDegreesPerRadian) / std::sin(alpha / kDegreesPerRadian);
    };
    for (const auto& [key, edges] : lengths) {
      if (edges.size() != 2) continue;  // (a vertex where the region meets itself: several sectors)
      const auto it = angle.find({key.first, key.second});
      if (it == angle.end()) continue;
      const double theta = it->second;
      const double spread = std::log(std::max(edges[0], edges[1]) / std::min(edges[0], edges[1]));
      if (!(spread > 0)) continue;
      auto allows = [&](double alpha) {
        return std::floor(theta / alpha) * std::log(ratio_per_triangle(alpha)) >= spread;
      };
      // allows() holds for small alpha and fails from some alpha on (both factors fall).
      double lo = 0.0, hi = std::min(theta, 60.0);
      if (allows(hi)) continue;
      for (int step = 0; step < 60; ++step) {
        const double mid = 0.5 * (lo + hi);
        (mid > 0 && allows(mid) ? lo : hi) = mid;
      }
      if (hi < lowest) {
        lowest = hi;
        if (where) where->assign(1, key.first);
        if (why) {
          std::ostringstream w;
          w.precision(4);
          w << "the boundary edges of lengths " << std::min(edges[0], edges[1]) << " and "
            << std::max(edges[0], edges[1]) << " in a sector of " << theta
            << " deg: no fan of triangles with larger angles grades that fast; at vertex";
          *why = w.str();
        }
      }
    }
  }

  Mesh mesh() const override {
    Mesh m;
    m.dimension = meta_.dimension;
    m.cell_dimension = meta_.cell_dimension;
    m.points.resize(p_.size() * D);
    for (std::size_t v = 0; v < p_.size(); ++v)
      for (int k = 0; k < D; ++k) m.points[v * D + k] = p_[v][k];
    std::vector<Index> parents;
    for (std::size_t id = 0; id < c_.size(); ++id) {
      if (!alive_[id]) continue;
      for (Index v : c_[id]) m.cells.push_back(v);
      if (has_regions_) m.regions.push_back(reg_[id]);
      parents.push_back(parent_[id]);
    }
    for (const Attribute& a : meta_.cell_attributes) {
      Attribute out{a.name, a.components, {}};
      out.values.reserve(parents.size() * static_cast<std::size_t>(a.components));
      for (Index parent : parents)
        for (int k = 0; k < a.components; ++k)
          out.values.push_back(a.values[static_cast<std::size_t>(parent) * a.components + k]);
      m.cell_attributes.push_back(std::move(out));
    }
    for (const Attribute& a : meta_.vertex_attributes) {
      Attribute out = a;
      const auto comps = static_cast<std::size_t>(a.components);
      out.values.resize(p_.size() * comps, 0.0);
      for (std::size_t v = input_vertices_; v < p_.size(); ++v) {
        const auto& src = sources_[v - input_vertices_];
        for (std::size_t k = 0; k < comps; ++k) {
          double sum = 0.0;
          for (Index s : src) sum += out.values[static_cast<std::size_t>(s) * comps + k];
          out.values[v * comps + k] = sum / static_cast<double>(src.size());
        }
      }
      m.vertex_attributes.push_back(std::move(out));
    }
    return m;
  }

 private:
  // ------------------------------------------------------------------ the mesh

  double evaluate(const Cell& cell) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = p_[cell[k]];
    return bounds_.empty() ? objective_of<D>(measure_, v) : objective_of<D>(bounds_, v);
  }
  double evaluate_moved(const Cell& cell, Index moved, const Pt<D>& position) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = cell[k] == moved ? position : p_[cell[k]];
    return bounds_.empty() ? objective_of<D>(measure_, v) : objective_of<D>(bounds_, v);
  }
  double volume(const Cell& cell) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = p_[cell[k]];
    return simplex::signed_measure<D, D>(v);
  }

  Index add(const Cell& cell, Index region, Index parent) {
    const auto id = static_cast<Index>(c_.size());
    c_.push_back(cell);
    reg_.push_back(region);
    parent_.push_back(parent);
    alive_.push_back(1);
    q_.push_back(evaluate(cell));
    for (Index v : cell) {
      star_[v].push_back(id);
      if (touched_.size() <= static_cast<std::size_t>(v)) touched_.resize(static_cast<std::size_t>(v) + 1, 0);
      stamp(v);
    }
    added_.push_back(id);
    ++live_;
    return id;
  }

  void kill(Index id) {
    if (journal_.on) {
      journal_.killed.push_back(id);
      note_original(id, q_[id]);
    }
    alive_[id] = 0;
    for (Index v : c_[id]) stamp(v);
    unlink(id);
    --live_;
  }

  // Takes the cell out of its vertices' stars.
  void unlink(Index id) {
    for (Index v : c_[id]) {
      auto& s = star_[v];
      const auto it = std::find(s.begin(), s.end(), id);
      if (it != s.end()) {
        *it = s.back();
        s.pop_back();
      }
    }
  }

  // Something changed at vertex v now (its old stamp kept by the journal, for a rollback).
  void stamp(Index v) {
    if (journal_.on) journal_.stamps.emplace(v, touched_[v]);
    touched_[v] = ++clock_;
  }

  // An old cell changes (is killed, or a vertex of it moves) while the journal is on: its value
  // before the journal began is the one that counts, so only its first change is recorded.
  void note_original(Index id, double value) {
    if (static_cast<std::size_t>(id) >= journal_.cells) return;
    if (journal_.values.emplace(id, value).second) journal_.before = std::min(journal_.before, value);
  }

  static bool has(const Cell& cell, Index v) { return std::find(cell.begin(), cell.end(), v) != cell.end(); }

  bool edge_exists(Index a, Index b) const {
    for (Index s : star_[a])
      if (has(c_[s], b)) return true;
    return false;
  }

  // The cell across the face of `id` opposite its vertex i, or -1 on the hull.
  Index neighbour(Index id, int i) const {
    const Cell& cell = c_[id];
    const Index first = cell[i == 0 ? 1 : 0];
    for (Index s : star_[first]) {
      if (s == id) continue;
      bool all = true;
      for (int k = 0; k <= D && all; ++k)
        if (k != i && !has(c_[s], cell[k])) all = false;
      if (all) return s;
    }
    return -1;
  }

  bool constrained(Index id, int i) const {
    const Index n = neighbour(id, i);
    return n < 0 || reg_[n] != reg_[id];
  }

  // ------------------------------------------------------------------ boundary vertices

  void classify_vertices() {
    kind_.assign(p_.size(), kInterior);
    dir_.assign(p_.size(), Pt<D>{});
    // The directions of the constrained faces at each boundary vertex: normals (3D) or edge
    // directions (2D), up to sign.
    std::vector<std::vector<Pt<D>>> directions(p_.size());
    std::vector<std::uint8_t> boundary(p_.size(), 0);
    for (std::size_t id = 0; id < c_.size(); ++id) {
      for (int i = 0; i <= D; ++i) {
        if (!constrained(static_cast<Index>(id), i)) continue;
        std::array<Index, D> f{};
        int n = 0;
        for (int k = 0; k <= D; ++k)
          if (k != i) f[n++] = c_[id][k];
        const Pt<D> d = face_direction(f);
        for (Index v : f) {
          boundary[v] = 1;
          if (policy_ == BoundaryPolicy::Shape) add_direction(directions[v], d);
        }
      }
    }
    for (std::size_t v = 0; v < p_.size(); ++v) {
      if (!boundary[v]) continue;
      switch (policy_) {
        case BoundaryPolicy::Keep:
          kind_[v] = kFixed;
          break;
        case BoundaryPolicy::Free:
          kind_[v] = kFree;
          break;
        case BoundaryPolicy::Shape: {
          const auto& ds = directions[v];
          if constexpr (D == 3) {
            if (ds.size() == 1) {
              kind_[v] = kPlane;
              dir_[v] = ds[0];
            } else if (ds.size() == 2) {
              kind_[v] = kLine;
              dir_[v] = normalised(cross(ds[0], ds[1]));
            } else {
              kind_[v] = kFixed;
            }
          } else {
            if (ds.size() == 1) {
              kind_[v] = kLine;
              dir_[v] = ds[0];
            } else {
              kind_[v] = kFixed;
            }
          }
          break;
        }
      }
    }
  }

  static Pt<D> normalised(Pt<D> a) {
    double n = 0.0;
    for (double x : a) n += x * x;
    n = std::sqrt(n);
    if (n > 0.0)
      for (double& x : a) x /= n;
    return a;
  }
  static Pt<D> cross(const Pt<D>& a, const Pt<D>& b) {
    if constexpr (D == 3) {
      return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    } else {
      return a;
    }
  }
  // Unnormalised normal of a face (3D) or direction of an edge (2D).
  Pt<D> face_vector(const std::array<Index, D>& f) const {
    if constexpr (D == 3) {
      const Pt<3> u = simplex::sub<3>(p_[f[1]], p_[f[0]]);
      const Pt<3> w = simplex::sub<3>(p_[f[2]], p_[f[0]]);
      return cross(u, w);
    } else {
      return simplex::sub<2>(p_[f[1]], p_[f[0]]);
    }
  }
  Pt<D> face_direction(const std::array<Index, D>& f) const { return normalised(face_vector(f)); }
  static void add_direction(std::vector<Pt<D>>& list, const Pt<D>& d) {
    for (const auto& e : list) {
      // Parallel (up to sign) within round-off: the same plane (line) through the shared vertex.
      double c = 0.0;
      if constexpr (D == 3) {
        const auto x = cross(e, d);
        c = std::sqrt(simplex::dot<3>(x, x));
      } else {
        c = std::abs(e[0] * d[1] - e[1] * d[0]);
      }
      if (c < 1e-9) return;
    }
    list.push_back(d);
  }

  // The constrained faces at a vertex, each with its vector before a move (for the no-fold check
  // of a sliding vertex).
  std::vector<std::pair<std::array<Index, D>, Pt<D>>> constrained_faces_at(Index v) const {
    std::vector<std::pair<std::array<Index, D>, Pt<D>>> faces;
    for (Index s : star_[v]) {
      for (int i = 0; i <= D; ++i) {
        if (c_[s][i] == v || !constrained(s, i)) continue;
        std::array<Index, D> f{};
        int n = 0;
        for (int k = 0; k <= D; ++k)
          if (k != i) f[n++] = c_[s][k];
        faces.emplace_back(f, face_vector(f));
      }
    }
    return faces;
  }

  // ------------------------------------------------------------------ smoothing

  // Whether moving v to `candidate` folds one of its constrained faces or takes it out of its
  // plane (3D).
  bool folds_at(Index v, const Pt<D>& candidate,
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

  // Maximises the worst objective of `cells` over the position of `v` (Freitag & Ollivier-Gooch:
  // steepest ascent of the active set's minimum-norm gradient, a step to the next crossing).
  // Returns the best worst value found; `position` holds the best position.
  double optimise(Index v, const std::vector<Cell>& cells, Pt<D>& position, Kind kind, const Pt<D>& dir,
                  const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const {
    const std::size_t n = cells.size();
    std::vector<double> f(n);
    double current = HUGE_VAL;
    for (std::size_t s = 0; s < n; ++s) {
      f[s] = evaluate_moved(cells[s], v, position);
      current = std::min(current, f[s]);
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
    if (count == 0 || !(length > 0.0)) return current;
    length /= static_cast<double>(count);
    const double h = 1e-6 * length;
    std::vector<Pt<D>> g(n);
    // Smart Laplacian first: the centroid of the star's other vertices, where that is better.
    if (kind != kFixed) {
      Pt<D> centroid{};
      for (const Cell& cell : cells)
        for (Index w : cell)
          if (w != v)
            for (int k = 0; k < D; ++k) centroid[k] += p_[w][k] / static_cast<double>(count);
      Pt<D> candidate = position;
      const Pt<D> offset = project(simplex::sub<D>(centroid, position), kind, dir);
      for (int k = 0; k < D; ++k) candidate[k] += offset[k];
      if (faces.empty() || !folds_at(v, candidate, faces)) {
        double w = HUGE_VAL;
        std::vector<double> fc(n);
        for (std::size_t s = 0; s < n && w > current; ++s) {
          fc[s] = evaluate_moved(cells[s], v, candidate);
          w = std::min(w, fc[s]);
        }
        if (w > current) {
          position = candidate;
          f = std::move(fc);
          current = w;
        }
      }
    }
    auto folds = [&](const Pt<D>& candidate) { return folds_at(v, candidate, faces); };
    for (int iteration = 0; iteration < 16; ++iteration) {
      if (current <= kInvalid) return current;
      // Gradients by central differences.
      for (std::size_t s = 0; s < n; ++s) {
        for (int k = 0; k < D; ++k) {
          Pt<D> a = position, b = position;
          a[k] += h;
          b[k] -= h;
          const double fa = evaluate_moved(cells[s], v, a);
          const double fb = evaluate_moved(cells[s], v, b);
          if (fa > kInvalid && fb > kInvalid) {
            g[s][k] = (fa - fb) / (2 * h);
          } else if (fa > kInvalid) {
            g[s][k] = (fa - f[s]) / h;
          } else if (fb > kInvalid) {
            g[s][k] = (f[s] - fb) / h;
          } else {
            g[s][k] = 0.0;
          }
        }
      }
      // The active set and the minimum-norm point of its gradients' convex hull (Frank-Wolfe).
      const double tolerance = 1e-5 * (1.0 + std::abs(current));
      std::vector<std::size_t> active;
      for (std::size_t s = 0; s < n; ++s)
        if (f[s] <= current + tolerance) active.push_back(s);
      Pt<D> d = project(g[active[0]], kind, dir);
      for (int round = 0; round < 30 && active.size() > 1; ++round) {
        std::size_t best = active[0];
        double lowest = HUGE_VAL;
        for (std::size_t s : active) {
          const double x = simplex::dot<D>(project(g[s], kind, dir), d);
          if (x < lowest) {
            lowest = x;
            best = s;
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
      const double dnorm2 = simplex::dot<D>(d, d);
      if (!(dnorm2 > 1e-30)) break;
      const double dnorm = std::sqrt(dnorm2);
      // Step to where the first inactive cell's linear model meets the active minimum.
      double alpha = 0.25 * length / dnorm;
      for (std::size_t s = 0; s < n; ++s) {
        if (f[s] <= current + tolerance) continue;
        const double slope = simplex::dot<D>(g[s], d);
        if (slope < dnorm2) {
          const double a = (f[s] - current) / (dnorm2 - slope);
          if (a > 0.0 && a < alpha) alpha = a;
        }
      }
      bool moved = false;
      for (int halving = 0; halving < 12; ++halving, alpha *= 0.5) {
        Pt<D> candidate = position;
        for (int k = 0; k < D; ++k) candidate[k] += alpha * d[k];
        if (!faces.empty() && folds(candidate)) continue;
        double worst = HUGE_VAL;
        std::vector<double> fc(n);
        for (std::size_t s = 0; s < n && worst > current; ++s) {
          fc[s] = evaluate_moved(cells[s], v, candidate);
          worst = std::min(worst, fc[s]);
        }
        if (worst > current + improvement_margin(current) * 1e-2) {
          position = candidate;
          f = std::move(fc);
          current = worst;
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    return current;
  }

  static Pt<D> project(const Pt<D>& g, Kind kind, const Pt<D>& dir) {
    if (kind == kPlane) {
      const double x = simplex::dot<D>(g, dir);
      Pt<D> r = g;
      for (int k = 0; k < D; ++k) r[k] -= x * dir[k];
      return r;
    }
    if (kind == kLine) {
      const double x = simplex::dot<D>(g, dir);
      Pt<D> r;
      for (int k = 0; k < D; ++k) r[k] = x * dir[k];
      return r;
    }
    return g;
  }

  bool smooth(Index v) {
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

  // A sliding vertex keeps the exact plane (line) of its constraint: its offset from the
  // original position is projected once more (guarding against drift over many moves).
  void snap_to_constraint(Index v, Pt<D>& position) const {
    const Pt<D>& origin = p_[v];
    Pt<D> offset = simplex::sub<D>(position, origin);
    offset = project(offset, static_cast<Kind>(kind_[v]), dir_[v]);
    for (int k = 0; k < D; ++k) position[k] = origin[k] + offset[k];
  }

  // ------------------------------------------------------------------ flips

  // Replaces the two cells of the face opposite vertex i of `id` by D cells around the segment
  // joining the two apexes (2D: edge flip; 3D: 2-3 flip), if that improves their worst.
  bool flip_face(Index id, int i) {
    const Index n = neighbour(id, i);
    if (n < 0 || reg_[n] != reg_[id]) return false;
    const Cell t = c_[id];
    Index apex = -1;
    for (Index w : c_[n])
      if (!has(t, w)) apex = w;
    if (apex < 0 || edge_exists(t[i], apex)) return false;
    if (live_ + D - 2 > max_cells_) return false;
    const double before = std::min(q_[id], q_[n]);
    std::array<Cell, D> created{};
    double after = HUGE_VAL;
    int m = 0;
    for (int j = 0; j <= D; ++j) {
      if (j == i) continue;
      Cell c = t;
      c[j] = apex;
      after = std::min(after, evaluate(c));
      if (!(after > before)) return false;
      created[m++] = c;
    }
    if (!(after > before + improvement_margin(before))) return false;
    const Index region = reg_[id], parent = parent_[id];
    kill(id);
    kill(n);
    for (const Cell& c : created) add(c, region, parent);
    return true;
  }

  // Edge removal (3D): the ring of cells around the interior edge (a, b) is retriangulated by the
  // triangulation of its ring polygon that maximises the worst new cell (3-2, 4-4, ... flips).
  bool remove_edge(Index a, Index b) {
    static_assert(D == 3 || D == 2);
    if constexpr (D == 2) {
      return false;
    } else {
      std::vector<Index> ring_cells;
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
      std::vector<Index> u{others[0][0], others[0][1]};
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

  // ------------------------------------------------------------------ insertion

  std::optional<Pt<D>> circumcentre(Index id) const {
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

  bool in_circumsphere(Index id, const Pt<D>& x) const {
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
  Index cell_behind(const Cell& c, Index v, const std::vector<Index>& cavity) const {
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
  void star_cavity(Index id, Index v, std::vector<Index>& cavity, std::vector<Cell>& created) const {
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
  Index locate(Index start, const Pt<D>& x) const {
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

  std::vector<Index> delaunay_cavity(Index seed, const Pt<D>& x) const {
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

  // Inserts a vertex for `id`: several candidates are tried (at the barycentre: the cell alone,
  // the cell and its neighbours, the cells whose circumsphere holds it; at the circumcentre, as in
  // Delaunay refinement: its Delaunay cavity), each shrunk until the new vertex sees all of its
  // faces and never grown across a constrained face; the new vertex is smoothed within each, and
  // the best is kept if it improves the worst cell it replaces (which must include `id`).
  bool insert(Index id, bool force = false) {
    if (live_ + D > max_cells_) return false;  // a cell alone becomes D + 1
    Pt<D> x{};
    for (Index w : c_[id])
      for (int k = 0; k < D; ++k) x[k] += p_[w][k] / (D + 1);
    struct Candidate {
      Pt<D> point;
      Index seed;
      std::vector<Index> cavity;
    };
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
      std::vector<Cell> created;
      std::vector<Index>& cavity = candidate.cavity;
      star_cavity(candidate.seed, v, cavity, created);
      if (created.empty() || std::find(cavity.begin(), cavity.end(), id) == cavity.end()) continue;
      if (live_ + created.size() - cavity.size() > max_cells_) continue;
      double before = HUGE_VAL, old_volume = 0.0, new_volume = 0.0;
      for (Index s : cavity) {
        before = std::min(before, q_[s]);
        old_volume += volume(c_[s]);
      }
      for (const Cell& c : created) new_volume += volume(c);
      if (!(std::abs(new_volume - old_volume) <= 1e-9 * std::abs(old_volume))) continue;
      Pt<D> position = candidate.point;
      const double after = optimise(v, created, position, kInterior, Pt<D>{}, {});
      if (force ? !(after > kInvalid) : !(after > before + improvement_margin(before))) continue;
      // Compare cavities by how far the new worst lies above the old one (forced: by the new
      // worst itself, which the repair after it must lift).
      const double gain = force ? after : after - before;
      if (gain > best_gain) {
        best_gain = gain;
        best_cavity = cavity;
        best_cells = std::move(created);
        best_position = position;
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
        const Cell& c = best_cells[worst[w].second];
        const Index behind = cell_behind(c, v, best_cavity);
        if (behind < 0 || reg_[behind] != reg_[id]) continue;
        std::vector<Index> cavity = best_cavity;
        cavity.push_back(behind);
        std::vector<Cell> created;
        star_cavity(best_seed, v, cavity, created);
        if (created.empty() || std::find(cavity.begin(), cavity.end(), behind) == cavity.end()) continue;
        if (live_ + created.size() - cavity.size() > max_cells_) continue;
        double before = HUGE_VAL, old_volume = 0.0, new_volume = 0.0;
        for (Index s : cavity) {
          before = std::min(before, q_[s]);
          old_volume += volume(c_[s]);
        }
        for (const Cell& n : created) new_volume += volume(n);
        if (!(std::abs(new_volume - old_volume) <= 1e-9 * std::abs(old_volume))) continue;
        Pt<D> position = best_position;
        const double after = optimise(v, created, position, kInterior, Pt<D>{}, {});
        if ((!force && !(after > before + improvement_margin(before))) ||
            !(after > best_after + improvement_margin(best_after)))
          continue;
        best_after = after;
        best_cavity = std::move(cavity);
        best_cells = std::move(created);
        best_position = position;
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
  bool split_face(Index id, int i) {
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
    const Kind kind = D == 3 ? kPlane : kLine;
    Pt<D> position = x;
    const double after = optimise(v, created, position, kind, direction, pieces);
    if (!(after > before + improvement_margin(before))) {
      p_.pop_back();
      star_.pop_back();
      return false;
    }
    p_[v] = position;
    std::vector<std::pair<Index, Index>> keep;  // (region, parent) per split cell
    for (Index s : split) keep.emplace_back(reg_[s], parent_[s]);
    const std::array<Index, D + 1> source = c_[id];
    for (Index s : split) kill(s);
    for (const Cell& c : created) {
      // Each created cell came from one split cell: the one holding its other vertices.
      std::size_t from = 0;
      for (std::size_t k = 0; k < split.size(); ++k) {
        bool all = true;
        for (Index w : c)
          if (w != v && !has(c_[split[k]], w)) all = false;
        if (all) from = k;
      }
      add(c, keep[from].first, keep[from].second);
    }
    sources_.push_back(source);
    kind_.push_back(kind);
    dir_.push_back(direction);
    return true;
  }

  // ------------------------------------------------------------------ composite operations

  // A record of what the operations change while it is on, so that they can be taken back:
  // the cells and vertices there were, the cells killed, the vertices moved (with their old
  // positions), and the lowest value the changed cells of the old mesh had.
  struct Journal {
    bool on = false;
    std::size_t cells = 0, points = 0, sources = 0, added = 0, live = 0;
    std::vector<Index> killed;
    std::vector<std::pair<Index, Pt<D>>> moved;
    std::unordered_map<Index, double> values;         // old cells' values before their first change
    std::unordered_map<Index, std::uint64_t> stamps;  // vertices' change stamps before the first
    double before = HUGE_VAL;
  };

  void begin_journal() {
    journal_ = Journal{};
    journal_.on = true;
    journal_.cells = c_.size();
    journal_.points = p_.size();
    journal_.sources = sources_.size();
    journal_.added = added_.size();
    journal_.live = live_;
  }

  // The lowest value of the cells made or changed since begin_journal().
  double journal_after() const {
    double after = HUGE_VAL;
    for (std::size_t id = journal_.cells; id < c_.size(); ++id)
      if (alive_[id]) after = std::min(after, q_[id]);
    for (const auto& [v, old] : journal_.moved)
      for (Index s : star_[v]) after = std::min(after, q_[s]);
    return after;
  }

  void rollback() {
    journal_.on = false;
    for (std::size_t id = journal_.cells; id < c_.size(); ++id)
      if (alive_[id]) unlink(static_cast<Index>(id));
    c_.resize(journal_.cells);
    reg_.resize(journal_.cells);
    parent_.resize(journal_.cells);
    alive_.resize(journal_.cells);
    q_.resize(journal_.cells);
    for (auto it = journal_.killed.rbegin(); it != journal_.killed.rend(); ++it) {
      const Index id = *it;
      if (static_cast<std::size_t>(id) >= journal_.cells) continue;
      alive_[id] = 1;
      for (Index v : c_[id]) star_[v].push_back(id);
    }
    for (auto it = journal_.moved.rbegin(); it != journal_.moved.rend(); ++it) p_[it->first] = it->second;
    p_.resize(journal_.points);
    star_.resize(journal_.points);
    kind_.resize(journal_.points);
    dir_.resize(journal_.points);
    sources_.resize(journal_.sources);
    // (Restored, not evaluated again: the pass's queue compares values exactly.)
    for (const auto& [id, value] : journal_.values) q_[id] = value;
    for (const auto& [v, stamp] : journal_.stamps)
      if (static_cast<std::size_t>(v) < touched_.size()) touched_[v] = stamp;
    added_.resize(journal_.added);
    live_ = journal_.live;
  }

  // Insertion that the cell's neighbourhood must first make room for (Klingner & Shewchuk's
  // composite operations): the new vertex goes where its worst cell is best even when that is
  // below the cells it replaces; then the worst of the cells made or changed is worked on by
  // edge removal, flips and smoothing, a few times over. All of it is kept only if the lowest
  // value of those cells ends above the lowest of the cells they replace; otherwise it is taken
  // back, so the mesh's worst cell is never made worse.
  bool insert_and_repair(Index id, PassStats& stats) {
    constexpr int kRepairRounds = 12;
    begin_journal();
    if (!insert(id, true)) {
      rollback();
      return false;
    }
    PassStats local;
    for (int round = 0; round < kRepairRounds; ++round) {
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
    if (!(journal_after() > journal_.before + improvement_margin(journal_.before))) {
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

  // Edge removal, flips, then smoothing of the cell's vertices: true when one of them did something.
  bool improve_topology_or_smooth(Index id, PassStats& stats) {
    if (change_topology(id, stats)) return true;
    return smooth_vertices(c_[id], stats);
  }

  // The cell's edges removed, or its faces flipped (the first that improves): true when one was.
  bool change_topology(Index id, PassStats& stats) {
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

  // Smooths each vertex of `cell`: true when one moved.
  bool smooth_vertices(const Cell& cell, PassStats& stats) {
    bool any = false;
    for (Index v : cell)
      if (smooth(v)) {
        ++stats.smoothed;
        any = true;
      }
    return any;
  }

  // ------------------------------------------------------------------ one cell

  bool improve_cell(Index id, PassStats& stats) {
    // Topological changes first: they are cheap and keep the vertex count.
    if (change_topology(id, stats)) return true;
    const Cell cell = c_[id];
    const double before = q_[id];
    const bool smoothed = smooth_vertices(cell, stats);
    // Smoothing that lifted this cell is enough for now; otherwise a new vertex may help.
    if (smoothed && q_[id] > before + improvement_margin(before)) return true;
    if (insertion_ && insert(id)) {
      ++stats.insertions;
      return true;
    }
    if (insertion_ && policy_ == BoundaryPolicy::Shape) {
      for (int i = 0; i <= D; ++i)
        if (constrained(id, i) && split_face(id, i)) {
          ++stats.insertions;
          return true;
        }
    }
    if (smoothed) return true;
    // (In 2D the composite made the Tux logo's mesh worse under shape, 15.5 -> 9.4 degrees, and
    // slower: it is used for tetrahedra.) A cell it failed on is tried again only once something
    // at its vertices has changed.
    if constexpr (D == 3) {
      if (failed_at_.size() < c_.size()) failed_at_.resize(c_.size(), 0);
      bool changed = failed_at_[id] == 0;
      for (Index v : cell) changed = changed || touched_[v] > failed_at_[id];
      if (insertion_ && changed) {
        if (insert_and_repair(id, stats)) return true;
        failed_at_[id] = ++clock_;
      }
    }
    // Stuck: the cell's vertices may be held by their other cells. Smooth the vertices around
    // it, then its own again.
    std::vector<Index> ring;
    for (Index v : cell)
      for (Index s : star_[v])
        for (Index w : c_[s])
          if (!has(cell, w) && std::find(ring.begin(), ring.end(), w) == ring.end()) ring.push_back(w);
    bool any = false;
    for (Index w : ring)
      if (smooth(w)) {
        ++stats.smoothed;
        any = true;
      }
    if (!any) return false;
    for (Index v : cell)
      if (smooth(v)) ++stats.smoothed;
    return true;
  }

  QualityMeasure measure_;
  std::vector<Bound> bounds_;  // non-empty: the objective is the lowest value relative to them
  BoundaryPolicy policy_;
  bool insertion_;
  std::size_t max_cells_;
  Mesh meta_;
  bool has_regions_ = false;
  std::size_t input_vertices_ = 0;
  std::size_t live_ = 0;
  std::vector<Pt<D>> p_;
  std::vector<Cell> c_;
  std::vector<Index> reg_, parent_;
  std::vector<std::uint8_t> alive_;
  std::vector<double> q_;
  std::vector<std::vector<Index>> star_;
  std::vector<std::uint8_t> kind_;
  std::vector<Pt<D>> dir_;
  std::vector<std::array<Index, D + 1>> sources_;
  std::vector<Index> added_;
  Journal journal_;
  // When something last changed at each vertex (a cell made or removed, a vertex of its star
  // moved), and when the composite insertion last failed on each cell, by one clock.
  std::uint64_t clock_ = 0;
  std::vector<std::uint64_t> touched_, failed_at_;
};

}  // namespace

std::string PassStats::note() const {
  std::ostringstream s;
  s << "smoothed " << smoothed << ", flips " << flips;
  if (removals) s << ", edge removals " << removals;
  s << ", inserted " << insertions;
  return s.str();
}

double Improver::to_objective(QualityMeasure measure, double value) { return lower_is_worse(measure) ? value : -value; }

std::unique_ptr<Improver> Improver::make(const Mesh& mesh, QualityMeasure objective, BoundaryPolicy policy,
                                         bool insertion, std::size_t max_cells, std::vector<Bound> bounds) {
  if (mesh.dimension == 3 && mesh.cell_dimension == 3)
    return std::make_unique<ImproverD<3>>(mesh, objective, policy, insertion, max_cells, std::move(bounds));
  return std::make_unique<ImproverD<2>>(mesh, objective, policy, insertion, max_cells, std::move(bounds));
}

}  // namespace amesh::refine::detail
