// TetGen's reading of a PLC into the closed pieces of space its facets bound (engine_factories.h),
// for the engines that fill one closed surface at a time (netgen and gmsh, plugin_engines.cpp).
#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/engines/engine_factories.h"
#include "core/engines/tetgen_calls.h"
#include "core/geometry.h"

namespace amesh::engines {

SurfacePieces surface_pieces(const Plc& plc, const std::string& engine, const CancelFlag* cancel) {
  if (plc.dimension != 3 || plc.facets.empty()) throw InvalidMeshError(engine + ": the input has no facets");
  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(plc.point_count());
  in.pointlist = new REAL[plc.points.size()];
  std::copy(plc.points.begin(), plc.points.end(), in.pointlist);
  plc_facets_input(plc, in);
  // p PLC, Y no point on the facets (a triangle input keeps its triangles), z from 0, Q quiet,
  // A the regions' attributes.
  std::string switches = plc.regions.empty() ? "pYzQ" : "pYzQA";
  tetgenio out;
  try {
    run_tetgen(switches.data(), &in, &out, nullptr);
  } catch (const EngineError& e) {
    try {
      explain_failure(plc, e);
    } catch (const EngineError& named) {
      throw InvalidMeshError(engine + ": " + named.what());
    }
    throw EngineError(engine + ": the pieces the facets bound could not be told apart (" + e.what() + ")");
  }
  check_cancel(cancel);
  const auto tets = static_cast<std::size_t>(out.numberoftetrahedra);
  const auto corners = static_cast<std::size_t>(out.numberofcorners);
  if (tets == 0) throw InvalidMeshError(engine + ": the facets enclose no volume (is the surface closed?)");
  // Every tetrahedron's faces (corners sorted), sorted: the tetrahedra on the two sides of a face
  // follow each other. (TetGen's own face-to-tetrahedron list gives no sign of the outside.)
  struct Face {
    std::array<int, 3> v;
    int tet;
  };
  std::vector<Face> all;
  all.reserve(4 * tets);
  for (std::size_t t = 0; t < tets; ++t) {
    const int* c = out.tetrahedronlist + corners * t;
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> v{c[(k + 1) % 4], c[(k + 2) % 4], c[(k + 3) % 4]};
      std::sort(v.begin(), v.end());
      all.push_back({v, static_cast<int>(t)});
    }
  }
  std::sort(all.begin(), all.end(), [](const Face& x, const Face& y) { return x.v < y.v; });
  const auto faces = static_cast<std::size_t>(out.numberoftrifaces);
  std::vector<std::pair<std::array<int, 3>, std::size_t>> facet_faces(faces);  // sorted corners, face number
  for (std::size_t f = 0; f < faces; ++f) {
    std::array<int, 3> v{out.trifacelist[3 * f], out.trifacelist[3 * f + 1], out.trifacelist[3 * f + 2]};
    std::sort(v.begin(), v.end());
    facet_faces[f] = {v, f};
  }
  std::sort(facet_faces.begin(), facet_faces.end());
  std::vector<std::array<int, 2>> sides(faces, {-1, -1});  // the tetrahedra on each side of a facet face
  std::vector<int> parent(tets);
  for (std::size_t t = 0; t < tets; ++t) parent[t] = static_cast<int>(t);
  auto root = [&](int t) {
    while (parent[static_cast<std::size_t>(t)] != t)
      t = parent[static_cast<std::size_t>(t)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(t)])];
    return t;
  };
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].v == all[i].v) ++j;
    const auto hit = std::lower_bound(facet_faces.begin(), facet_faces.end(), all[i].v,
                                      [](const auto& e, const std::array<int, 3>& v) { return e.first < v; });
    if (hit != facet_faces.end() && hit->first == all[i].v) {
      sides[hit->second] = {all[i].tet, j > i + 1 ? all[i + 1].tet : -1};
    } else if (j > i + 1) {
      parent[static_cast<std::size_t>(root(all[i].tet))] = root(all[i + 1].tet);  // one piece
    }
    i = j;
  }
  std::vector<int> piece(tets, -1);
  int pieces = 0;
  std::vector<int> number(tets, -1);
  for (std::size_t t = 0; t < tets; ++t) {
    const auto r = static_cast<std::size_t>(root(static_cast<int>(t)));
    if (number[r] < 0) number[r] = pieces++;
    piece[t] = number[r];
  }
  SurfacePieces result;
  result.pieces.resize(static_cast<std::size_t>(pieces));
  for (std::size_t t = 0; t < tets; ++t) {
    SurfacePiece& p = result.pieces[static_cast<std::size_t>(piece[t])];
    if (out.numberoftetrahedronattributes > 0)
      p.attribute = out.tetrahedronattributelist[t * static_cast<std::size_t>(out.numberoftetrahedronattributes)];
  }
  // Every face between two pieces (or a piece and the outside) bounds each: the faces by piece,
  // each with the tetrahedron on the piece's side.
  std::vector<std::vector<std::pair<std::size_t, int>>> bounding(static_cast<std::size_t>(pieces));
  for (std::size_t f = 0; f < faces; ++f) {
    const int pa = sides[f][0] >= 0 ? piece[static_cast<std::size_t>(sides[f][0])] : -1;
    const int pb = sides[f][1] >= 0 ? piece[static_cast<std::size_t>(sides[f][1])] : -1;
    if (pa == pb) {
      result.inner_faces += pa >= 0;
      continue;
    }
    for (const int t : sides[f])
      if (t >= 0) bounding[static_cast<std::size_t>(piece[static_cast<std::size_t>(t)])].push_back({f, t});
  }
  // Each piece's faces turned outward from it, with its own numbering of the points they use (one
  // table for all pieces, cleared after each).
  std::vector<Index> local(static_cast<std::size_t>(out.numberofpoints), -1);
  for (std::size_t p = 0; p < bounding.size(); ++p) {
    Plc& surface = result.pieces[p].surface;
    std::vector<int> used;
    for (const auto& [f, t] : bounding[p]) {
      const int* tri = out.trifacelist + 3 * f;
      const int* c = out.tetrahedronlist + corners * static_cast<std::size_t>(t);
      int off = -1;  // the tetrahedron's corner off the face: the face is outward when it lies below
      for (std::size_t k = 0; k < 4; ++k)
        if (c[k] != tri[0] && c[k] != tri[1] && c[k] != tri[2]) off = c[k];
      if (off < 0) throw EngineError(engine + ": TetGen's faces and tetrahedra do not match");
      double coords[12];
      const int order[4] = {tri[0], tri[1], tri[2], off};
      for (std::size_t k = 0; k < 4; ++k)
        std::copy(out.pointlist + 3 * order[k], out.pointlist + 3 * order[k] + 3, coords + 3 * k);
      std::array<int, 3> turned = {tri[0], tri[1], tri[2]};
      if (orientation(coords, 3) > 0) std::swap(turned[1], turned[2]);
      PlcFacet facet;
      facet.polygons.assign(1, {});
      for (const int v : turned) {
        Index& id = local[static_cast<std::size_t>(v)];
        if (id < 0) {
          id = static_cast<Index>(surface.point_count());
          used.push_back(v);
          surface.points.insert(surface.points.end(), out.pointlist + 3 * v, out.pointlist + 3 * v + 3);
        }
        facet.polygons[0].push_back(id);
      }
      surface.facets.push_back(std::move(facet));
    }
    for (const int v : used) local[static_cast<std::size_t>(v)] = -1;
  }
  return result;
}

}  // namespace amesh::engines
