// Boundary vertices: their kinds under the boundary policy (fixed, on a plane, on a line, free)
// with their directions, and the bounds the boundary itself sets on the worst cell (face_bound,
// angle_bound with the 2D grading bound).
// Part of core/refine/improve.cpp's translation unit (see improver.h).
#pragma once

#include "core/refine/improver.h"

namespace amesh::refine::detail {

template <int D>
double ImproverD<D>::face_bound(std::vector<Index>* face) const {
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
      // The best apex of a single cell on the face is not found from one start: from the current
      // apex alone the house's faces allowed 37.25 degrees after one iteration and 41.73 after a
      // hundred (the same faces; 60.85 from these starts). So also from fixed starts above the face's
      // centroid at several heights on the apex's side, and the best of all.
      std::vector<Pt<D>> starts{p_[apex]};
      Pt<D> centroid{}, normal{};
      double length = 0.0;
      std::array<Pt<D>, D> corner{};
      for (int k = 0, m = 0; k <= D; ++k)
        if (k != i) corner[m++] = p_[c_[id][k]];
      for (int m = 0; m < D; ++m)
        for (int k = 0; k < D; ++k) centroid[k] += corner[m][k] / D;
      for (int m = 0; m < D; ++m)
        for (int n = m + 1; n < D; ++n) {
          const auto e = simplex::sub<D>(corner[m], corner[n]);
          length = std::max(length, std::sqrt(simplex::dot<D>(e, e)));
        }
      if constexpr (D == 3) {
        normal = cross(simplex::sub<3>(corner[1], corner[0]), simplex::sub<3>(corner[2], corner[0]));
      } else {
        normal = {corner[0][1] - corner[1][1], corner[1][0] - corner[0][0]};
      }
      const double nn = std::sqrt(simplex::dot<D>(normal, normal));
      const double side = simplex::dot<D>(normal, simplex::sub<D>(p_[apex], centroid)) > 0.0 ? 1.0 : -1.0;
      if (nn > 0.0 && length > 0.0)
        for (const double height : {0.25, 0.5, 0.82, 1.2}) {
          Pt<D> start{};
          for (int k = 0; k < D; ++k) start[k] = centroid[k] + side * height * length * normal[k] / nn;
          starts.push_back(start);
        }
      double best = kInvalid;
      for (const Pt<D>& start : starts) {
        // (A face whose apex already reaches the lowest bound so far cannot lower it.)
        if (best >= lowest) break;
        Pt<D> position = start;
        self->p_[v] = position;
        double reached = kInvalid;
        for (int round = 0; round < 20; ++round) {
          const double next = optimise(v, {c}, position, kInterior, Pt<D>{}, {});
          if (!(next > reached + 1e-9)) {
            reached = std::max(reached, next);
            break;
          }
          reached = next;
        }
        best = std::max(best, reached);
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

// The domain's angle at each constrained sub-face (3D: an edge of a boundary or interface face;
// 2D: a vertex of one) per region, keyed by its sorted ids and the region: the sum of the cells'
// angles there and how many cells share it.
template <int D>
std::map<std::vector<Index>, std::pair<double, int>> ImproverD<D>::domain_angles() const {
  std::map<std::vector<Index>, std::pair<double, int>> angle;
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
        angle.emplace(key_of(k, reg_[id]), std::pair{0.0, 0});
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
      if (it != angle.end()) {
        it->second.first += to_degrees(std::acos(a.angle_cos[n]));
        ++it->second.second;
      }
    }
  }
  return angle;
}

template <int D>
double ImproverD<D>::angle_bound(std::vector<Index>* where, std::string* why) const {
  const auto angle = domain_angles();
  double lowest = HUGE_VAL;
  for (const auto& [k, value] : angle)
    if (value.first < lowest) {
      lowest = value.first;
      if (where) where->assign(k.begin(), k.end() - 1);
      if (why) *why = D == 3 ? "the domain's angle at edge" : "the domain's angle at vertex";
    }
  if constexpr (D == 2) grading_bound(angle, lowest, where, why);
  return lowest;
}

template <int D>
double ImproverD<D>::fan_limit(std::vector<Index>* where, int* cells, double* total) const {
  double lowest = HUGE_VAL;
  for (const auto& [k, value] : domain_angles()) {
    if (value.second <= 0) continue;
    const double share = value.first / value.second;
    if (share < lowest) {
      lowest = share;
      if (where) where->assign(k.begin(), k.end() - 1);
      if (cells) *cells = value.second;
      if (total) *total = value.first;
    }
  }
  return lowest;
}

// 2D under keep: at a boundary vertex whose region's sector of angle theta lies between
// constrained edges of lengths a <= b, the triangles at the vertex form a fan from one edge
// to the other; with every angle at least alpha it has at most theta / alpha triangles, and in
// each the two edges at the vertex differ by at most r(alpha) = sin(largest other angle) /
// sin(alpha) (1 / sin alpha up to 45 degrees). So b / a <= r(alpha)^floor(theta / alpha):
// the largest alpha that allows this bounds the minimum angle (a long boundary edge beside a
// short one, as image meshing leaves, allows little).
template <int D>
void ImproverD<D>::grading_bound(const std::map<std::vector<Index>, std::pair<double, int>>& angle, double& lowest,
                                 std::vector<Index>* where, std::string* why) const {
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
    const double theta = it->second.first;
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
        w << "the boundary edges of lengths " << std::min(edges[0], edges[1]) << " and " << std::max(edges[0], edges[1])
          << " in a sector of " << theta << " deg: no fan of triangles with larger angles grades that fast; at vertex";
        *why = w.str();
      }
    }
  }
}

template <int D>
void ImproverD<D>::classify_vertices() {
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

template <int D>
Pt<D> ImproverD<D>::normalised(Pt<D> a) {
  double n = 0.0;
  for (double x : a) n += x * x;
  n = std::sqrt(n);
  if (n > 0.0)
    for (double& x : a) x /= n;
  return a;
}

template <int D>
Pt<D> ImproverD<D>::cross(const Pt<D>& a, const Pt<D>& b) {
  if constexpr (D == 3) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  } else {
    return a;
  }
}

// Unnormalised normal of a face (3D) or direction of an edge (2D).
template <int D>
Pt<D> ImproverD<D>::face_vector(const std::array<Index, D>& f) const {
  if constexpr (D == 3) {
    const Pt<3> u = simplex::sub<3>(p_[f[1]], p_[f[0]]);
    const Pt<3> w = simplex::sub<3>(p_[f[2]], p_[f[0]]);
    return cross(u, w);
  } else {
    return simplex::sub<2>(p_[f[1]], p_[f[0]]);
  }
}

template <int D>
void ImproverD<D>::add_direction(std::vector<Pt<D>>& list, const Pt<D>& d) {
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
template <int D>
std::vector<std::pair<std::array<Index, D>, Pt<D>>> ImproverD<D>::constrained_faces_at(Index v) const {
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

template <int D>
Pt<D> ImproverD<D>::project(const Pt<D>& g, Kind kind, const Pt<D>& dir) {
  if (kind == kPlane) {
    // Twice: when g is nearly normal to the plane, one pass leaves a normal part of round-off
    // size relative to g, which can be a large part of what is left (a vertex split into a flat
    // facet moved 6.6e-8 out of it over 0.011, changing the volume by 1e-9).
    Pt<D> r = g;
    for (int pass = 0; pass < 2; ++pass) {
      const double x = simplex::dot<D>(r, dir);
      for (int k = 0; k < D; ++k) r[k] -= x * dir[k];
    }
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

// A sliding vertex keeps the exact plane (line) of its constraint: its offset from the
// original position is projected once more (guarding against drift over many moves).
template <int D>
void ImproverD<D>::snap_to_constraint(Index v, Pt<D>& position) const {
  const Pt<D>& origin = p_[v];
  Pt<D> offset = simplex::sub<D>(position, origin);
  offset = project(offset, static_cast<Kind>(kind_[v]), dir_[v]);
  for (int k = 0; k < D; ++k) position[k] = origin[k] + offset[k];
}

}  // namespace amesh::refine::detail
