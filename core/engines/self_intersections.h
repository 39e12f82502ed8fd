// Self-intersections of a 3D PLC's facets (TetGen refuses such input or crashes on it; the
// engines report the facet pairs instead).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/plc.h"

namespace amesh::engines {

struct FacetIntersections {
  std::size_t pairs = 0;                                   // all intersecting facet pairs
  std::vector<std::pair<std::size_t, std::size_t>> first;  // the first `limit` of them (facet ids)
  // Facets that are the same triangle (a duplicated face): how many pairs, and the first.
  std::size_t duplicates = 0;
  std::pair<std::size_t, std::size_t> first_duplicate{0, 0};
  // Facets with a corner repeated (a face without area): how many, and the first.
  std::size_t degenerate = 0;
  std::size_t first_degenerate = 0;
  bool any() const { return pairs > 0 || duplicates > 0 || degenerate > 0; }
};

// Pairs of facets that intersect other than along the edges and corners they share (exact
// predicates). Facets are tested as fans of triangles, so only those a fan covers exactly: one
// planar convex polygon without holes (every triangle facet); others are left out of the test.
FacetIntersections intersecting_facets(const Plc& plc, std::size_t limit = 10);

// "205 pairs of facets intersect (facet ids from 0: 12 and 340, ...)", "facets 0 and 12 are the
// same triangle (a duplicated face; 1 pair)" (empty when none).
std::string describe(const FacetIntersections& found);

}  // namespace amesh::engines
