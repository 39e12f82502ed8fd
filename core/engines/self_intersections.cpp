#include "core/engines/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>

namespace amesh::engines {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;

struct Tri {
  std::array<Index, 3> v;
  std::size_t facet;
};

// Do two triangles that share exactly the vertices in `shared` intersect anywhere else?
bool intersect(const std::vector<Point>& p, const Tri& a, const Tri& b) {
  int shared = 0;
  for (Index x : a.v)
    for (Index y : b.v) shared += x == y;
  const Triangle ta(p[static_cast<std::size_t>(a.v[0])], p[static_cast<std::size_t>(a.v[1])],
                    p[static_cast<std::size_t>(a.v[2])]);
  const Triangle tb(p[static_cast<std::size_t>(b.v[0])], p[static_cast<std::size_t>(b.v[1])],
                    p[static_cast<std::size_t>(b.v[2])]);
  if (ta.is_degenerate() || tb.is_degenerate()) return false;
  if (shared == 0) return CGAL::do_intersect(ta, tb);
  auto opposite = [&](const Tri& t, const Tri& other) {
    // The vertices of t not in other.
    std::vector<Index> out;
    for (Index x : t.v)
      if (std::find(other.v.begin(), other.v.end(), x) == other.v.end()) out.push_back(x);
    return out;
  };
  if (shared == 1) {
    // Only the common corner may be shared: test the edge of each triangle opposite that corner
    // against the other triangle.
    const auto oa = opposite(a, b), ob = opposite(b, a);
    const Segment ea(p[static_cast<std::size_t>(oa[0])], p[static_cast<std::size_t>(oa[1])]);
    const Segment eb(p[static_cast<std::size_t>(ob[0])], p[static_cast<std::size_t>(ob[1])]);
    return CGAL::do_intersect(ea, tb) || CGAL::do_intersect(eb, ta);
  }
  if (shared == 2) {
    // Sharing an edge: they overlap only when coplanar with the third corners on the same side.
    const Index c = opposite(a, b)[0], d = opposite(b, a)[0];
    std::vector<Index> edge;
    for (Index x : a.v)
      if (x != c) edge.push_back(x);
    const Point& e0 = p[static_cast<std::size_t>(edge[0])];
    const Point& e1 = p[static_cast<std::size_t>(edge[1])];
    if (CGAL::orientation(e0, e1, p[static_cast<std::size_t>(c)], p[static_cast<std::size_t>(d)]) != CGAL::COPLANAR)
      return false;
    return CGAL::coplanar_orientation(e0, e1, p[static_cast<std::size_t>(c)], p[static_cast<std::size_t>(d)]) ==
           CGAL::POSITIVE;
  }
  return false;  // the same triangle twice
}

// Is the facet one planar, strictly convex polygon (so that its fan covers exactly its area)? A
// facet with holes or several polygons (an outline and the outline of a hole, or segments within
// it), or a concave one, is not tested: its fan would cover what the facet leaves out.
bool fan_is_exact(const std::vector<Point>& p, const PlcFacet& facet) {
  if (facet.polygons.size() != 1 || !facet.holes.empty()) return false;
  const auto& poly = facet.polygons[0];
  if (poly.size() < 3) return false;
  for (Index id : poly)
    if (id < 0 || static_cast<std::size_t>(id) >= p.size()) return true;  // (the caller returns on invalid ids)
  if (poly.size() == 3) return true;
  std::vector<Index> sorted(poly.begin(), poly.end());
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return true;  // (reported as without area)
  auto at = [&](std::size_t k) -> const Point& { return p[static_cast<std::size_t>(poly[k % poly.size()])]; };
  for (std::size_t k = 3; k < poly.size(); ++k)
    if (CGAL::orientation(at(0), at(1), at(2), at(k)) != CGAL::COPLANAR) return false;
  const CGAL::Orientation turn = CGAL::coplanar_orientation(at(0), at(1), at(2));
  if (turn == CGAL::COLLINEAR) return false;
  for (std::size_t k = 1; k < poly.size(); ++k)
    if (CGAL::coplanar_orientation(at(k), at(k + 1), at(k + 2)) != turn) return false;
  return true;
}

}  // namespace

FacetIntersections intersecting_facets(const Plc& plc, std::size_t limit) {
  FacetIntersections found;
  if (plc.dimension != 3) return found;
  std::vector<Point> p;
  p.reserve(plc.point_count());
  for (std::size_t i = 0; i < plc.point_count(); ++i)
    p.emplace_back(plc.points[3 * i], plc.points[3 * i + 1], plc.points[3 * i + 2]);
  std::vector<Tri> tris;
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    if (!fan_is_exact(p, plc.facets[f])) continue;
    for (const auto& polygon : plc.facets[f].polygons) {
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
        tris.push_back({{polygon[0], polygon[k], polygon[k + 1]}, f});
    }
  }
  std::vector<Box> boxes;
  boxes.reserve(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t].v;
    for (Index id : v)
      if (id < 0 || static_cast<std::size_t>(id) >= p.size()) return found;  // invalid input: the engine reports it
    const auto bbox = p[static_cast<std::size_t>(v[0])].bbox() + p[static_cast<std::size_t>(v[1])].bbox() +
                      p[static_cast<std::size_t>(v[2])].bbox();
    boxes.emplace_back(bbox, t);
  }
  // The same triangle in two facets (its corners in any order): a duplicated face.
  std::map<std::array<Index, 3>, std::size_t> seen;
  for (const Tri& t : tris) {
    std::array<Index, 3> key = t.v;
    std::sort(key.begin(), key.end());
    if (key[0] == key[1] || key[1] == key[2]) {
      if (found.degenerate++ == 0) found.first_degenerate = t.facet;
      continue;
    }
    const auto [it, fresh] = seen.emplace(key, t.facet);
    if (!fresh && it->second != t.facet && found.duplicates++ == 0) found.first_duplicate = {it->second, t.facet};
  }
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    const Tri& ta = tris[a.handle()];
    const Tri& tb = tris[b.handle()];
    if (ta.facet == tb.facet) return;
    if (intersect(p, ta, tb)) pairs.insert({std::min(ta.facet, tb.facet), std::max(ta.facet, tb.facet)});
  });
  found.pairs = pairs.size();
  for (const auto& pr : pairs) {
    if (found.first.size() >= limit) break;
    found.first.push_back(pr);
  }
  return found;
}

std::string describe(const FacetIntersections& found) {
  std::string duplicated;
  if (found.duplicates > 0)
    duplicated = "facets " + std::to_string(found.first_duplicate.first) + " and " +
                 std::to_string(found.first_duplicate.second) + " are the same triangle (a duplicated face; " +
                 std::to_string(found.duplicates) + (found.duplicates == 1 ? " pair" : " pairs") +
                 "): remove one of each";
  if (found.degenerate > 0)
    duplicated = "facet " + std::to_string(found.first_degenerate) + " uses a vertex twice (a face without area; " +
                 std::to_string(found.degenerate) + " such) " + (duplicated.empty() ? "" : "; " + duplicated);
  if (found.pairs == 0) return duplicated;
  std::string out = (duplicated.empty() ? std::string() : duplicated + "; ") + std::to_string(found.pairs) +
                    (found.pairs == 1 ? " pair of facets intersects" : " pairs of facets intersect") +
                    " (facet ids from 0: ";
  for (std::size_t i = 0; i < found.first.size(); ++i) {
    if (i) out += ", ";
    out += std::to_string(found.first[i].first) + " and " + std::to_string(found.first[i].second);
  }
  if (found.first.size() < found.pairs) out += ", ...";
  return out + ")";
}

}  // namespace amesh::engines
