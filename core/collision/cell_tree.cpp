#include "core/collision/cell_tree.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/errors.h"

namespace amesh::collision {

namespace {

// The float nearest below / above a double.
float float_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_up(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

struct Builder {
  const std::vector<float>& boxes;    // per cell: lo xyz, hi xyz
  const std::vector<float>& centres;  // per cell: xyz
  std::vector<Index>& order;
  std::vector<std::array<float, 8>>& out;  // lo[3], first, hi[3], count (as raw storage)

  // Builds the subtree over order[begin, end) and returns its node index.
  std::int32_t build(std::size_t begin, std::size_t end, int depth) {
    const auto index = static_cast<std::int32_t>(out.size());
    out.emplace_back();
    float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                   std::numeric_limits<float>::infinity()};
    float hi[3] = {-lo[0], -lo[0], -lo[0]};
    float clo[3] = {lo[0], lo[1], lo[2]}, chi[3] = {hi[0], hi[1], hi[2]};
    for (std::size_t i = begin; i < end; ++i) {
      const auto c = static_cast<std::size_t>(order[i]);
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], boxes[6 * c + static_cast<std::size_t>(k)]);
        hi[k] = std::max(hi[k], boxes[6 * c + 3 + static_cast<std::size_t>(k)]);
        clo[k] = std::min(clo[k], centres[3 * c + static_cast<std::size_t>(k)]);
        chi[k] = std::max(chi[k], centres[3 * c + static_cast<std::size_t>(k)]);
      }
    }
    auto& node = out[static_cast<std::size_t>(index)];
    for (int k = 0; k < 3; ++k) {
      node[static_cast<std::size_t>(k)] = lo[k];
      node[static_cast<std::size_t>(4 + k)] = hi[k];
    }
    const std::size_t n = end - begin;
    if (n <= static_cast<std::size_t>(CellTree::kLeafSize) || depth >= 100) {
      std::int32_t first = static_cast<std::int32_t>(begin), count = static_cast<std::int32_t>(n);
      std::memcpy(&node[3], &first, sizeof first);
      std::memcpy(&node[7], &count, sizeof count);
      return index;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    const std::size_t mid = begin + n / 2;
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin),
                     order.begin() + static_cast<std::ptrdiff_t>(mid), order.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](Index a, Index b) {
                       return centres[3 * static_cast<std::size_t>(a) + static_cast<std::size_t>(axis)] <
                              centres[3 * static_cast<std::size_t>(b) + static_cast<std::size_t>(axis)];
                     });
    build(begin, mid, depth + 1);
    const std::int32_t right = build(mid, end, depth + 1);
    auto& again = out[static_cast<std::size_t>(index)];  // `out` may have grown
    const std::int32_t zero = 0;
    std::memcpy(&again[3], &right, sizeof right);
    std::memcpy(&again[7], &zero, sizeof zero);
    return index;
  }
};

}  // namespace

CellTree::CellTree(const Mesh& mesh) {
  const std::size_t cells = mesh.cell_count();
  if (cells == 0) return;
  if (cells > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
    throw InvalidMeshError("the collision tree holds at most 1e9 cells");
  const auto d = static_cast<std::size_t>(mesh.dimension);
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  std::vector<float> boxes(6 * cells), centres(3 * cells);
  for (std::size_t c = 0; c < cells; ++c) {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (std::size_t a = 0; a < d; ++a) {
      lo[a] = std::numeric_limits<double>::infinity();
      hi[a] = -lo[a];
    }
    for (std::size_t i = 0; i < k; ++i) {
      const double* p = mesh.points.data() + static_cast<std::size_t>(mesh.cells[c * k + i]) * d;
      for (std::size_t a = 0; a < d; ++a) {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    }
    for (std::size_t a = 0; a < 3; ++a) {
      boxes[6 * c + a] = float_down(lo[a]);
      boxes[6 * c + 3 + a] = float_up(hi[a]);
      centres[3 * c + a] = static_cast<float>(0.5 * (lo[a] + hi[a]));
    }
  }
  order_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) order_[c] = static_cast<Index>(c);
  std::vector<std::array<float, 8>> raw;
  raw.reserve(2 * cells / static_cast<std::size_t>(kLeafSize) + 2);
  Builder{boxes, centres, order_, raw}.build(0, cells, 0);
  nodes_.resize(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) std::memcpy(&nodes_[i], raw[i].data(), sizeof(Node));
  cell_boxes_.resize(6 * cells);
  for (std::size_t i = 0; i < cells; ++i)
    std::copy_n(boxes.begin() + static_cast<std::ptrdiff_t>(6 * static_cast<std::size_t>(order_[i])), 6,
                cell_boxes_.begin() + static_cast<std::ptrdiff_t>(6 * i));
}

std::array<double, 6> CellTree::bounds() const {
  if (nodes_.empty()) return {1, 1, 1, -1, -1, -1};
  const Node& r = nodes_[0];
  return {r.lo[0], r.lo[1], r.lo[2], r.hi[0], r.hi[1], r.hi[2]};
}

}  // namespace amesh::collision
