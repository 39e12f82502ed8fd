// Helpers of the 3D image tests (test_volume_mesh, test_volume_thesis).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/mesh.h"
#include "core/topology.h"
#include "core/volume/volume_mesher.h"

namespace amesh::test {

// The report's entry of `label`, or null.
inline const volume::LabelFidelity* find_label(const std::vector<volume::LabelFidelity>& all, std::int64_t label) {
  for (const auto& f : all)
    if (f.label == label) return &f;
  return nullptr;
}

// Whether the cells of `region` (every cell when none is given) form one piece, joined across
// shared faces; false when there are none.
inline bool one_piece(const Mesh& mesh, std::optional<Index> region = std::nullopt) {
  const std::vector<Index> neighbours = cell_neighbours(mesh);
  auto in = [&](std::size_t c) { return !region || mesh.regions[c] == *region; };
  std::vector<char> seen(mesh.cell_count(), 0);
  std::vector<std::size_t> stack;
  std::size_t total = 0, reached = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    if (in(c)) {
      ++total;
      if (stack.empty() && !reached) {
        stack.push_back(c);
        seen[c] = 1;
        reached = 1;
      }
    }
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    for (int f = 0; f < 4; ++f) {
      const Index o = neighbours[4 * c + static_cast<std::size_t>(f)];
      if (o >= 0 && !seen[static_cast<std::size_t>(o)] && in(static_cast<std::size_t>(o))) {
        seen[static_cast<std::size_t>(o)] = 1;
        ++reached;
        stack.push_back(static_cast<std::size_t>(o));
      }
    }
  }
  return total > 0 && reached == total;
}

}  // namespace amesh::test
