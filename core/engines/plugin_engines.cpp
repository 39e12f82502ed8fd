// Engines netgen and gmsh: Netgen's (nglib) and Gmsh's volume meshers from a closed triangle
// surface, and netgen2d and gmsh2d: their 2D meshers of a PSLG's domain. Their libraries live in
// plugins (engine_plugin.h) that only the worker opens, so the programs start as fast as before
// and a crash inside either library ends the worker only. A surface is checked here (triangles,
// closed, one consistent orientation) and handed over outward; a PSLG goes as its domain's pieces
// and their boundary loops (planar_domain.h), the domain cgal2d meshes.
#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/engines/engine_factories.h"
#include "core/engines/engine_plugin.h"
#include "core/engines/planar_domain.h"
#include "core/engines/worker_process.h"
#include "core/io/plugin_loader.h"
#include "core/numbers.h"

namespace amesh::engines {
namespace {

struct EngineSpec {
  const char* name;
  const char* library;  // the plugin: libamesh_<library>.so
  int dimension;
  const char* description;
  const char* guarantees;
  std::vector<EngineOption> options;
  bool keeps_points = true;  // (false: input points on no segment are not vertices of the mesh)
};

const EngineSpec kNetgen{
    "netgen",
    "netgen",
    3,
    "Netgen 6.2 (nglib) advancing-front volume mesher with its volume optimisation",
    "Keeps the surface triangles as they are (no point added on them); fills every region with well-shaped "
    "tetrahedra graded from its boundary (regions, holes and polygon facets as TetGen reads them); no angle bound is "
    "guaranteed.",
    {{"maxh", 0, 1e300, 1000, false, true, "the largest edge length inside (Netgen's maxh; default 1000)"},
     {"minh", 0, 1e300, 0, false, false, "the smallest edge length Netgen aims at"},
     {"fineness", 0, 1, 0.5, false, false, "mesh density: 0 coarse .. 1 fine"},
     {"grading", 0, 1, 0.3, false, false, "how fast sizes change: 0 uniform .. 1 aggressive"},
     {"optsteps", 0, 100, 3, true, false, "volume optimisation steps"},
     {"optimise", 0, 1, 1, true, false, "run Netgen's volume optimisation (0/1)"},
     {"remesh_surface", 0, 1, 0, true, false,
      "mesh the surface anew first with Netgen's STL mesher (its feature edges found by angle, sizes from "
      "maxh and curvature); 0 keeps the triangles"}}};

const EngineSpec kGmsh{
    "gmsh",
    "gmsh",
    3,
    "Gmsh 4.8 volume meshers (Delaunay, or HXT in parallel) with its optimiser",
    "Keeps the surface triangles as they are; fills every region (regions, holes and polygon facets as TetGen "
    "reads them) by Delaunay refinement (algorithm 1) or HXT (10, parallel); no angle bound is guaranteed.",
    {{"algorithm", 1, 10, 1, true, false,
      "3D algorithm: 1 Delaunay, 10 HXT (Frontal and MMG3D are not in Debian's Gmsh)"},
     {"threads", 0, 64, 0, true, false, "threads for HXT (0: Gmsh's choice)"},
     {"size_max", 0, 1e300, std::nan(""), false, true, "the largest edge length (Mesh.MeshSizeMax)"},
     {"optimise", 0, 1, 1, true, false, "run Gmsh's tetrahedron optimiser (0/1)"}}};

const EngineSpec kNetgen2d{
    "netgen2d",
    "netgen",
    2,
    "Netgen 6.2 (nglib) 2D advancing-front mesher of a PSLG's domain with its 2D optimisation",
    "Every input segment is a union of mesh edges (Netgen divides the segments by its size rules); holes and "
    "regions as in cgal2d; points on no segment are not kept; no angle bound, and the area bound is only a target "
    "edge length (triangles may be larger).",
    {{"maxh", 0, 1e300, 1000, false, true, "the largest edge length (Netgen's maxh; default 1000)"},
     {"minh", 0, 1e300, 0, false, false, "the smallest edge length Netgen aims at"},
     {"fineness", 0, 1, 0.5, false, false, "mesh density: 0 coarse .. 1 fine"},
     {"grading", 0, 1, 0.3, false, false, "how fast sizes change: 0 uniform .. 1 aggressive"},
     {"optsteps", 0, 100, 3, true, false, "2D optimisation steps"},
     {"optimise", 0, 1, 1, true, false, "run Netgen's 2D optimisation (0/1)"}},
    false};

const EngineSpec kGmsh2d{
    "gmsh2d",
    "gmsh",
    2,
    "Gmsh 4.8 2D meshers (Frontal-Delaunay, Delaunay, MeshAdapt) of a PSLG's domain",
    "Every input segment is a union of mesh edges (kept whole when no boundary split is allowed), every input point a "
    "vertex; "
    "holes and regions as in cgal2d; no angle bound, and the area bound is only a target edge length (triangles may "
    "be larger).",
    {{"algorithm", 1, 11, 6, true, false, "2D algorithm: 1 MeshAdapt, 2 Automatic, 5 Delaunay, 6 Frontal-Delaunay"},
     {"size_max", 0, 1e300, std::nan(""), false, true, "the largest edge length (Mesh.MeshSizeMax)"},
     {"smoothing", 0, 100, 1, true, false, "Laplacian smoothing steps (Mesh.Smoothing)"}}};

// Whether the request asks netgen to mesh the surface anew (Netgen's STL meshing).
bool remeshes_surface(const EngineSpec& spec, const MeshRequest& request) {
  const auto it = request.engine_options.find("remesh_surface");
  return std::string(spec.name) == "netgen" && it != request.engine_options.end() && it->second != 0;
}

void check_engine_options(const EngineSpec& spec, const MeshRequest& request) {
  if (remeshes_surface(spec, request) && !request.split_boundary)
    throw InvalidArgumentError("netgen: remesh_surface=1 meshes the boundary anew, which keeping it forbids");
  if (std::string(spec.name) == "gmsh2d") {
    const auto a = request.engine_options.find("algorithm");
    if (a != request.engine_options.end() && a->second != 1 && a->second != 2 && a->second != 5 && a->second != 6)
      throw InvalidArgumentError("gmsh2d: algorithm " + number_text(a->second) +
                                 " is not available (1: MeshAdapt, 2: Automatic, 5: Delaunay, 6: Frontal-Delaunay; "
                                 "Gmsh's quadrangle algorithms make no triangles)");
  }
  if (std::string(spec.name) == "gmsh") {
    const auto a = request.engine_options.find("algorithm");
    if (a != request.engine_options.end() && a->second != 1 && a->second != 10)
      throw InvalidArgumentError(
          "gmsh: algorithm " + number_text(a->second) +
          " is not available (1: Delaunay, 10: HXT; Gmsh's Frontal and MMG3D need libraries Debian's Gmsh lacks)");
  }
}

// The PLC's facets as one closed surface of triangles, every edge shared by exactly two of them in
// opposite directions, turned outward (a positive enclosed volume), with only the points the
// triangles use (renumbered in their order). Input errors otherwise. (Several shells of opposite
// orientations are not told apart: the enclosed volume is their sum.)
Plc closed_outward_surface(const Plc& plc, const std::string& engine) {
  Plc out;
  out.dimension = 3;
  const std::size_t n = plc.point_count();
  std::unordered_map<std::uint64_t, int> directed;  // edge (a -> b): count
  auto key = [](std::uint64_t a, std::uint64_t b) { return (a << 32) | b; };
  double volume = 0;
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    const PlcFacet& facet = plc.facets[f];
    if (facet.polygons.size() != 1 || facet.polygons[0].size() != 3 || !facet.holes.empty())
      throw InvalidMeshError(engine + " needs a triangle surface; facet " + std::to_string(f + 1) +
                             " is not a triangle");
    const auto& t = facet.polygons[0];
    for (const Index v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw InvalidMeshError(engine + ": facet " + std::to_string(f + 1) + " uses point " + std::to_string(v) +
                               ", beyond the input's " + std::to_string(n));
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidMeshError(engine + ": facet " + std::to_string(f + 1) + " repeats a point");
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(t[static_cast<std::size_t>(k)]),
                 b = static_cast<std::uint64_t>(t[static_cast<std::size_t>((k + 1) % 3)]);
      if (++directed[key(a, b)] > 1)
        throw InvalidMeshError(engine +
                               ": the surface's triangles do not have one orientation, or an edge has more "
                               "than two triangles (edge " +
                               std::to_string(a) + "-" + std::to_string(b) + ", facet " + std::to_string(f + 1) + ")");
    }
    // (Relative to the first facet's first point: far from the origin the products of raw
    // coordinates would swamp the volume's sign.)
    const double* o = &plc.points[3 * static_cast<std::size_t>(plc.facets[0].polygons[0][0])];
    double p[3], q[3], r[3];
    for (std::size_t k = 0; k < 3; ++k) {
      p[k] = plc.points[3 * static_cast<std::size_t>(t[0]) + k] - o[k];
      q[k] = plc.points[3 * static_cast<std::size_t>(t[1]) + k] - o[k];
      r[k] = plc.points[3 * static_cast<std::size_t>(t[2]) + k] - o[k];
    }
    volume +=
        p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) + p[2] * (q[0] * r[1] - q[1] * r[0]);
    out.facets.push_back(facet);
  }
  if (out.facets.empty()) throw InvalidMeshError(engine + ": the input has no facets");
  // Only the points the triangles use (an unused point would become a vertex of no cell).
  std::vector<Index> renumber(n, -1);
  for (PlcFacet& f : out.facets)
    for (Index& v : f.polygons[0]) {
      const auto old = static_cast<std::size_t>(v);
      if (renumber[old] < 0) {
        renumber[old] = static_cast<Index>(out.points.size() / 3);
        out.points.insert(out.points.end(), plc.points.begin() + static_cast<std::ptrdiff_t>(3 * old),
                          plc.points.begin() + static_cast<std::ptrdiff_t>(3 * old + 3));
      }
      v = renumber[old];
    }
  for (const auto& [k, count] : directed) {
    (void)count;
    if (!directed.count(((k & 0xffffffffu) << 32) | (k >> 32)))
      throw InvalidMeshError(engine + ": the surface is not closed (edge " + std::to_string(k >> 32) + "-" +
                             std::to_string(k & 0xffffffffu) + " has one triangle)");
  }
  if (!(volume > 0)) {
    if (!(volume < 0)) throw InvalidMeshError(engine + ": the surface encloses no volume");
    for (PlcFacet& f : out.facets) std::swap(f.polygons[0][1], f.polygons[0][2]);
  }
  return out;
}

// Whether a 3D input goes to a library piece by piece (surface_pieces) rather than as one closed
// surface: it has region or hole seeds, facets that are not plain triangles, edges of more than
// two triangles (interfaces) or several shells. A plain triangle surface with an edge of one
// triangle is not closed: an input error naming the edge (with seeds such a facet may lie inside
// a region, which TetGen's reading allows).
bool needs_pieces(const Plc& plc, const std::string& engine) {
  if (!plc.regions.empty() || !plc.holes.empty()) return true;
  const std::size_t n = plc.point_count();
  for (const PlcFacet& f : plc.facets)
    if (f.polygons.size() != 1 || f.polygons[0].size() != 3 || !f.holes.empty()) return true;
  std::unordered_map<std::uint64_t, int> uses;  // undirected edge (low << 32 | high): triangles
  std::vector<std::size_t> parent(n);
  for (std::size_t v = 0; v < n; ++v) parent[v] = v;
  auto root = [&](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  bool interfaces = false;
  for (const PlcFacet& f : plc.facets) {
    const auto& t = f.polygons[0];
    for (const Index v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= n) return false;  // (named by closed_outward_surface)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(t[static_cast<std::size_t>(k)]),
                 b = static_cast<std::uint64_t>(t[static_cast<std::size_t>((k + 1) % 3)]);
      interfaces = ++uses[(std::min(a, b) << 32) | std::max(a, b)] > 2 || interfaces;
      parent[root(static_cast<std::size_t>(a))] = root(static_cast<std::size_t>(b));
    }
  }
  for (const auto& [edge, count] : uses)
    if (count == 1)
      throw InvalidMeshError(engine + ": the surface is not closed (edge " + std::to_string(edge >> 32) + "-" +
                             std::to_string(edge & 0xffffffffu) + " has one triangle)");
  if (interfaces || plc.facets.empty()) return interfaces;
  const std::size_t first = root(static_cast<std::size_t>(plc.facets[0].polygons[0][0]));
  for (const PlcFacet& f : plc.facets)
    if (root(static_cast<std::size_t>(f.polygons[0][0])) != first) return true;  // several shells
  return false;
}

// The vertices of `mesh` at no point of `input` (its Steiner points, where the engine may have
// left input points out: the count of vertices beyond the input's would miss the added ones).
std::size_t new_vertices(const Plc& input, const Mesh& mesh) {
  const auto d = static_cast<std::size_t>(input.dimension);
  auto key = [d](const double* p) {
    std::string k(d * sizeof(double), '\0');
    std::memcpy(k.data(), p, k.size());
    return k;
  };
  std::unordered_set<std::string> given;
  for (std::size_t i = 0; i < input.point_count(); ++i) given.insert(key(&input.points[d * i]));
  std::size_t added = 0;
  for (std::size_t v = 0; v < mesh.vertex_count() && mesh.dimension == input.dimension; ++v)
    added += given.count(key(&mesh.points[d * v])) == 0;
  return added;
}

// The plugin libamesh_<engine>.so, opened once (in the worker).
const plugin::EnginePluginApi& plugin_api(const std::string& engine) {
  static std::mutex mutex;
  static std::map<std::string, const plugin::EnginePluginApi*> opened;
  const std::lock_guard lock(mutex);
  if (const auto it = opened.find(engine); it != opened.end()) return *it->second;
  using Entry = const plugin::EnginePluginApi* (*)();
  auto accept = [&engine](void* entry) {
    const plugin::EnginePluginApi* a = reinterpret_cast<Entry>(entry)();
    return a && a->version == plugin::kEnginePluginVersion && a->mesh_size == sizeof(Mesh) &&
           a->request_size == sizeof(MeshRequest) && a->domain_size == sizeof(PlanarDomain) && engine == a->engine;
  };
  std::string why;
#ifdef AMESH_NGLIB_LIBRARY
  // nglib is outside the loader's path: opened by its full path first, it meets the plugin's need.
  if (engine == "netgen") {
    int flags = RTLD_NOW | RTLD_LOCAL;
#if !defined(__SANITIZE_ADDRESS__)
    flags |= RTLD_DEEPBIND;
#endif
    if (!dlopen(AMESH_NGLIB_LIBRARY, flags)) {
      const char* e = dlerror();
      throw EngineError(std::string("netgen: Netgen's library ") + AMESH_NGLIB_LIBRARY +
                        " cannot be opened (is libnglib-6.2 installed?): " + (e ? e : "unknown error"));
    }
  }
#endif
  // (Its own symbols first: Gmsh bundles a TetGen of its own, the worker links TetGen 1.5.)
  void* entry = io::open_plugin("libamesh_" + engine + ".so", "amesh_engine_plugin", accept, why, true);
  if (!entry)
    throw EngineError(engine + ": the engine's plugin libamesh_" + engine + ".so was not found or not loaded:" + why);
  const plugin::EnginePluginApi* api = reinterpret_cast<Entry>(entry)();
  opened[engine] = api;
  return *api;
}

class PluginEngine : public Mesher {
 public:
  explicit PluginEngine(const EngineSpec& spec) : spec_(spec) {}
  std::string name() const override { return spec_.name; }
  std::string description() const override { return spec_.description; }
  Capabilities capabilities() const override {
    Capabilities c;
    c.dimension = spec_.dimension;
    c.delaunay = false;
    c.conforming = false;
    if (spec_.dimension == 3) {
      c.keep_boundary = true;  // both keep the surface triangles
      c.extra_points = false;
      c.regions = true;  // piece by piece (mesh_by_pieces)
      c.holes = true;
    } else {
      c.keep_boundary = std::string(spec_.library) == "gmsh";  // (transfinite lines of 2 nodes)
      c.extra_points = false;
      c.regions = true;
      c.holes = true;
    }
    for (const EngineOption& o : spec_.options) c.options.push_back(o.name);
    c.option_info = spec_.options;
    c.guarantees = spec_.guarantees;
    return c;
  }

  MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel) const override {
    check_request(*this, request);
    const bool plane = spec_.dimension == 2;
    // 3D: one closed surface goes to the library as it is (checked here, before the worker
    // starts); regions, holes, several shells, interfaces and polygons go piece by piece (below).
    // 2D: the domain is found in the worker.
    const bool by_pieces = !plane && needs_pieces(request.input, name());
    const bool remeshed = remeshes_surface(spec_, request);
    if (remeshed && by_pieces)
      throw InvalidArgumentError(
          "netgen: remesh_surface=1 takes one closed surface (without region or hole seeds, interfaces or "
          "polygons): pieces meshed anew one by one would not share their common triangles");
    const Plc surface = plane || by_pieces ? Plc{} : closed_outward_surface(request.input, name());
    if (!in_worker()) return mesh_in_worker(name(), request, cancel, !remeshed);
    check_cancel(cancel);
    const auto start = std::chrono::steady_clock::now();
    MeshResult result = begin_result(*this, request);
    auto work = [&]() -> std::string {
      const plugin::EnginePluginApi& api = plugin_api(spec_.library);
      plugin::EngineOutput out;
      if (plane) {
        const PlanarDomain domain = planar_domain(request.input, name(), cancel);
        out.warnings = domain.warnings;
        plugin::EngineFailure failure;
        api.mesh_2d(domain, request, out, failure);
        raise(failure);
      } else if (by_pieces) {
        out = mesh_by_pieces(api, request, cancel);
      } else {
        MeshRequest prepared = without_input(request);
        prepared.input = surface;
        plugin::EngineFailure failure;
        api.mesh(prepared, out, failure);
        raise(failure);
      }
      std::vector<std::string> lines{out.options};
      lines.insert(lines.end(), out.warnings.begin(), out.warnings.end());
      for (std::string& line : lines)
        for (char& ch : line)
          if (ch == '\n') ch = ' ';
      return pack_reply(lines, out.mesh);
    };
    WorkerReply reply = unpack_reply(run_isolated(work, cancel, name(), memory_budget_for(request)), name());
    result.mesh = std::move(reply.mesh);
    if (!reply.lines.empty()) {
      result.report.options = reply.lines.front();
      result.report.warnings.assign(reply.lines.begin() + 1, reply.lines.end());
    }
    finish_report(result, request, start);
    if (!spec_.keeps_points || remeshed) result.report.steiner_points = new_vertices(request.input, result.mesh);
    return result;
  }

  void check_settings(const MeshRequest& request) const override { check_engine_options(spec_, request); }

 private:
  static void raise(const plugin::EngineFailure& failure) {
    switch (failure.kind) {
      case plugin::EngineErrorKind::None:
        return;
      case plugin::EngineErrorKind::InvalidArgument:
        throw InvalidArgumentError(failure.message);
      case plugin::EngineErrorKind::InvalidInput:
        throw InvalidMeshError(failure.message);
      case plugin::EngineErrorKind::OutOfMemory:
        throw std::bad_alloc();
      case plugin::EngineErrorKind::Engine:
        throw EngineError(failure.message);
    }
  }

  // The request's settings without its input.
  static MeshRequest without_input(const MeshRequest& request) {
    MeshRequest r = request;  // (one copy of the input, dropped: the pieces copy the rest)
    r.input = Plc{};
    return r;
  }

  // In the worker: every piece of space the facets bound (surface_pieces: TetGen tells them apart,
  // drops the holes' and names the regions') filled by the library on its own, the pieces' meshes
  // joined at their common triangles (the libraries keep them, so their vertices are the same
  // points), each piece's cells in its region, its size bound the region's.
  plugin::EngineOutput mesh_by_pieces(const plugin::EnginePluginApi& api, const MeshRequest& request,
                                      const CancelFlag* cancel) const {
    const auto start = std::chrono::steady_clock::now();
    const SurfacePieces found = surface_pieces(request.input, name(), cancel);
    const double reading = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    plugin::EngineOutput joined;
    Mesh& m = joined.mesh;
    m.dimension = 3;
    m.cell_dimension = 3;
    std::unordered_map<std::string, Index> vertex_at;
    auto key = [](const double* p) { return std::string(reinterpret_cast<const char*>(p), 3 * sizeof(double)); };
    const bool regions = !request.input.regions.empty();
    std::set<std::string> warnings;
    const MeshRequest settings = without_input(request);
    for (const SurfacePiece& piece : found.pieces) {
      check_cancel(cancel);
      MeshRequest one = settings;
      one.input = closed_outward_surface(piece.surface, name());
      for (const PlcRegion& r : request.input.regions)
        if (r.attribute == piece.attribute && r.max_size > 0)
          one.max_size = one.max_size > 0 ? std::min(one.max_size, r.max_size) : r.max_size;
      plugin::EngineOutput out;
      plugin::EngineFailure failure;
      api.mesh(one, out, failure);
      raise(failure);
      if (joined.options.empty()) joined.options = out.options;
      for (const std::string& w : out.warnings)
        if (warnings.insert(w).second) joined.warnings.push_back(w);
      std::vector<Index> global(out.mesh.vertex_count());
      for (std::size_t v = 0; v < global.size(); ++v) {
        const double* p = &out.mesh.points[3 * v];
        const auto [at, added] = vertex_at.emplace(key(p), static_cast<Index>(m.vertex_count()));
        if (added) m.points.insert(m.points.end(), p, p + 3);
        global[v] = at->second;
      }
      for (const Index v : out.mesh.cells) m.cells.push_back(global[static_cast<std::size_t>(v)]);
      if (regions)
        m.regions.insert(m.regions.end(), out.mesh.cell_count(), static_cast<Index>(std::lround(piece.attribute)));
    }
    joined.options += "; " + std::to_string(found.pieces.size()) + " piece" + (found.pieces.size() == 1 ? "" : "s") +
                      " of space filled one by one (told apart by TetGen's tetrahedralize(\"pYzQ" +
                      (regions ? "A" : "") + "\") in " + number_text(std::round(reading * 1000) / 1000) + " s)";
    if (found.inner_faces > 0)
      joined.warnings.push_back(name() + ": " + std::to_string(found.inner_faces) +
                                " facet triangles have the same piece of space on both sides; " + name() +
                                " fills a piece from its boundary only, so they are not faces of the mesh");
    return joined;
  }

 private:
  const EngineSpec& spec_;
};

}  // namespace

std::unique_ptr<Mesher> make_netgen_engine() { return std::make_unique<PluginEngine>(kNetgen); }
std::unique_ptr<Mesher> make_gmsh_engine() { return std::make_unique<PluginEngine>(kGmsh); }
std::unique_ptr<Mesher> make_netgen2d_engine() { return std::make_unique<PluginEngine>(kNetgen2d); }
std::unique_ptr<Mesher> make_gmsh2d_engine() { return std::make_unique<PluginEngine>(kGmsh2d); }

}  // namespace amesh::engines
