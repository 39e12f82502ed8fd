// A bounding-volume hierarchy over the cells of a mesh, for the collision tests: built once for
// the moving mesh B in B's own coordinates and queried with points and boxes already mapped
// into those coordinates, so that moving B never rebuilds it.
//
// Binary tree, depth-first node order (the left child follows its parent), at most kLeafSize
// cells per leaf, split at the median of the cell centres along the longest axis. Boxes are
// stored as floats rounded outwards, so a query never misses a cell whose double box it meets.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mesh.h"

namespace amesh::collision {

class CellTree {
 public:
  static constexpr int kLeafSize = 4;

  CellTree() = default;
  // Any simplicial mesh in R^2 or R^3 (z = 0 in 2D).
  explicit CellTree(const Mesh& mesh);

  bool empty() const { return nodes_.empty(); }
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t memory_bytes() const { return nodes_.size() * sizeof(Node) + order_.size() * sizeof(Index); }
  // {xmin, ymin, zmin, xmax, ymax, zmax} of all cells (empty tree: inverted).
  std::array<double, 6> bounds() const;

  // Calls visit(cell) for every cell whose box contains `p` until visit returns false; returns
  // false when it was stopped.
  template <class Visit>
  bool visit_point(const double* p, Visit&& visit) const {
    return visit_box(p, p, visit);
  }

  // Calls visit(cell) for every cell whose box meets the closed box [lo, hi] (3 coordinates
  // each) until visit returns false.
  template <class Visit>
  bool visit_box(const double* lo, const double* hi, Visit&& visit) const {
    if (nodes_.empty()) return true;
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (!(lo[0] <= n.hi[0] && hi[0] >= n.lo[0] && lo[1] <= n.hi[1] && hi[1] >= n.lo[1] && lo[2] <= n.hi[2] &&
            hi[2] >= n.lo[2]))
        continue;
      if (n.count > 0) {
        for (std::int32_t i = 0; i < n.count; ++i) {
          const Index cell = order_[static_cast<std::size_t>(n.first + i)];
          const float* b = cell_boxes_.data() + 6 * static_cast<std::size_t>(n.first + i);
          if (lo[0] <= b[3] && hi[0] >= b[0] && lo[1] <= b[4] && hi[1] >= b[1] && lo[2] <= b[5] && hi[2] >= b[2]) {
            if (!visit(cell)) return false;
          }
        }
      } else {
        const auto self = static_cast<std::int32_t>(&n - nodes_.data());
        stack[top++] = n.first;   // right child
        stack[top++] = self + 1;  // left child, visited first
      }
    }
    return true;
  }

 private:
  struct Node {
    float lo[3];
    std::int32_t first;  // leaf: first index into order_; inner: the right child
    float hi[3];
    std::int32_t count;  // leaf: number of cells (> 0); inner: 0
  };
  std::vector<Node> nodes_;
  std::vector<Index> order_;       // cell ids in leaf order
  std::vector<float> cell_boxes_;  // per entry of order_: lo xyz, hi xyz
};

}  // namespace amesh::collision
