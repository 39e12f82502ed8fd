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
};

// Pairs of facets that intersect other than along the edges and corners they share (facets are
// triangulated as fans for the test; exact predicates).
FacetIntersections intersecting_facets(const Plc& plc, std::size_t limit = 10);

// "205 pairs of facets intersect, e.g. facets 12 and 340, ..." (empty when none).
std::string describe(const FacetIntersections& found);

}  // namespace amesh::engines
