#include "core/refine/transfer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/geometry.h"

namespace amesh::refine {
namespace {

// Buckets of a uniform grid over `from`'s cells (by their bounding boxes), about one cell each.
class CellGrid {
 public:
  explicit CellGrid(const Mesh& m) : m_(m), d_(m.dimension) {
    const std::size_t n = m.vertex_count();
    for (int k = 0; k < d_; ++k) {
      lo_[k] = HUGE_VAL;
      hi_[k] = -HUGE_VAL;
    }
    for (std::size_t v = 0; v < n; ++v)
      for (int k = 0; k < d_; ++k) {
        lo_[k] = std::min(lo_[k], m.points[v * d_ + k]);
        hi_[k] = std::max(hi_[k], m.points[v * d_ + k]);
      }
    const double per_side = std::max(1.0, std::floor(std::pow(static_cast<double>(m.cell_count()), 1.0 / d_)));
    for (int k = 0; k < 3; ++k) {
      size_[k] = k < d_ ? static_cast<std::size_t>(per_side) : 1;
      width_[k] = k < d_ && hi_[k] > lo_[k] ? (hi_[k] - lo_[k]) / static_cast<double>(size_[k]) : 1.0;
    }
    std::vector<std::uint32_t> count(size_[0] * size_[1] * size_[2] + 1, 0);
    auto each_bucket = [&](std::size_t c, auto&& f) {
      std::array<std::size_t, 3> a{0, 0, 0}, b{0, 0, 0};
      for (int k = 0; k < d_; ++k) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = 0; i <= d_; ++i) {
          const double x = m.points[static_cast<std::size_t>(m.cells[c * (d_ + 1) + i]) * d_ + k];
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        a[k] = bucket(k, lo);
        b[k] = bucket(k, hi);
      }
      for (std::size_t z = a[2]; z <= b[2]; ++z)
        for (std::size_t y = a[1]; y <= b[1]; ++y)
          for (std::size_t x = a[0]; x <= b[0]; ++x) f((z * size_[1] + y) * size_[0] + x);
    };
    for (std::size_t c = 0; c < m.cell_count(); ++c) each_bucket(c, [&](std::size_t b) { ++count[b + 1]; });
    for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    start_.assign(count.begin(), count.end());
    cells_.resize(count.back());
    for (std::size_t c = 0; c < m.cell_count(); ++c)
      each_bucket(c, [&](std::size_t b) { cells_[count[b]++] = static_cast<Index>(c); });
  }

  // The cell that contains p best (the largest smallest barycentric coordinate), looked for in
  // p's bucket and then in rings around it until one contains it or the grid ends; its
  // barycentric coordinates.
  Index locate(const double* p, std::array<double, 4>& weights) const {
    std::array<std::size_t, 3> at{0, 0, 0};
    for (int k = 0; k < d_; ++k) at[k] = bucket(k, p[k]);
    Index best = -1;
    double best_min = -HUGE_VAL;
    const std::size_t rings = std::max({size_[0], size_[1], size_[2]});
    for (std::size_t r = 0; r <= rings; ++r) {
      auto range = [&](int k, std::size_t& a, std::size_t& b) {
        a = at[k] >= r ? at[k] - r : 0;
        b = std::min(size_[k] - 1, at[k] + r);
      };
      std::array<std::size_t, 3> a{}, b{};
      for (int k = 0; k < 3; ++k) range(k, a[k], b[k]);
      for (std::size_t z = a[2]; z <= b[2]; ++z)
        for (std::size_t y = a[1]; y <= b[1]; ++y)
          for (std::size_t x = a[0]; x <= b[0]; ++x) {
            // Only the ring's shell is new.
            const bool shell = (x + r == at[0] || x == at[0] + r) || (d_ > 1 && (y + r == at[1] || y == at[1] + r)) ||
                               (d_ > 2 && (z + r == at[2] || z == at[2] + r));
            if (r > 0 && !shell) continue;
            const std::size_t bk = (z * size_[1] + y) * size_[0] + x;
            for (std::size_t i = start_[bk]; i < start_[bk + 1]; ++i) {
              std::array<double, 4> w{};
              const double lowest = barycentric(static_cast<std::size_t>(cells_[i]), p, w);
              if (lowest > best_min) {
                best_min = lowest;
                best = cells_[i];
                weights = w;
              }
            }
          }
      if (best >= 0 && best_min >= -1e-12) break;
    }
    return best;
  }

 private:
  std::size_t bucket(int k, double x) const {
    const double t = std::floor((x - lo_[k]) / width_[k]);
    if (!(t > 0)) return 0;
    return std::min(size_[k] - 1, static_cast<std::size_t>(t));
  }

  // Barycentric coordinates of p in cell c (solved by Cramer's rule); returns the smallest.
  double barycentric(std::size_t c, const double* p, std::array<double, 4>& w) const {
    const auto corner = [&](int i) { return &m_.points[static_cast<std::size_t>(m_.cells[c * (d_ + 1) + i]) * d_]; };
    const double* o = corner(0);
    double a[3][3] = {}, r[3] = {};
    for (int k = 0; k < d_; ++k) {
      for (int i = 0; i < d_; ++i) a[k][i] = corner(i + 1)[k] - o[k];
      r[k] = p[k] - o[k];
    }
    if (d_ == 2) {
      const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
      if (det == 0) return -HUGE_VAL;
      w[1] = (r[0] * a[1][1] - a[0][1] * r[1]) / det;
      w[2] = (a[0][0] * r[1] - r[0] * a[1][0]) / det;
      w[0] = 1 - w[1] - w[2];
      return std::min({w[0], w[1], w[2]});
    }
    auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double det = det3(a);
    if (det == 0) return -HUGE_VAL;
    for (int i = 0; i < 3; ++i) {
      double b[3][3];
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) b[k][j] = j == i ? r[k] : a[k][j];
      w[static_cast<std::size_t>(i) + 1] = det3(b) / det;
    }
    w[0] = 1 - w[1] - w[2] - w[3];
    return std::min({w[0], w[1], w[2], w[3]});
  }

  const Mesh& m_;
  int d_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, width_[3] = {1, 1, 1};
  std::size_t size_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;
  std::vector<Index> cells_;
};

}  // namespace

void transfer_attributes(const Mesh& from, Mesh& to) {
  if (from.vertex_attributes.empty() && from.cell_attributes.empty()) return;
  if (from.cell_count() == 0 || from.dimension != to.dimension || from.cell_dimension != from.dimension ||
      to.cell_dimension != to.dimension)
    return;
  const int d = from.dimension;
  const CellGrid grid(from);
  const std::size_t n = to.vertex_count();
  std::vector<Attribute> vertex(from.vertex_attributes);
  for (Attribute& a : vertex) a.values.assign(n * static_cast<std::size_t>(a.components), 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    const double* p = &to.points[v * d];
    const bool same = v < from.vertex_count() && std::equal(p, p + d, &from.points[v * d]);
    std::array<double, 4> w{};
    const Index c = same ? -1 : grid.locate(p, w);
    for (std::size_t i = 0; i < vertex.size(); ++i) {
      const Attribute& src = from.vertex_attributes[i];
      const auto k = static_cast<std::size_t>(src.components);
      for (std::size_t j = 0; j < k; ++j) {
        double value = 0.0;
        if (same) {
          value = src.values[v * k + j];
        } else if (c >= 0) {
          for (int corner = 0; corner <= d; ++corner)
            value +=
                w[static_cast<std::size_t>(corner)] *
                src.values[static_cast<std::size_t>(from.cells[static_cast<std::size_t>(c) * (d + 1) + corner]) * k +
                           j];
        }
        vertex[i].values[v * k + j] = value;
      }
    }
  }
  std::vector<Attribute> cell(from.cell_attributes);
  for (Attribute& a : cell) a.values.assign(to.cell_count() * static_cast<std::size_t>(a.components), 0.0);
  for (std::size_t t = 0; t < to.cell_count(); ++t) {
    const auto b = cell_barycentre(to, t);
    std::array<double, 4> w{};
    const Index c = grid.locate(b.data(), w);
    if (c < 0) continue;
    for (std::size_t i = 0; i < cell.size(); ++i) {
      const auto k = static_cast<std::size_t>(cell[i].components);
      for (std::size_t j = 0; j < k; ++j)
        cell[i].values[t * k + j] = from.cell_attributes[i].values[static_cast<std::size_t>(c) * k + j];
    }
  }
  to.vertex_attributes = std::move(vertex);
  to.cell_attributes = std::move(cell);
}

}  // namespace amesh::refine
