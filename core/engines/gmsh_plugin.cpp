// The plugin libamesh_gmsh.so (engine_plugin.h): Gmsh 4.8's meshers through its C++ API. In 3D the
// surface is a discrete entity holding the triangles as they are (Gmsh keeps a discrete surface's
// mesh), bounding one volume; Gmsh's 3D algorithm (Delaunay or HXT; its Frontal needs Netgen,
// which Debian's Gmsh lacks) fills it, then its optimisers. In 2D every piece of the domain is a
// plane surface of Gmsh's built-in kernel bounded by its loops of straight lines (one line per
// segment, shared by the pieces on its two sides), with the segments and points inside it
// embedded; Gmsh's 2D algorithm meshes the surfaces.
#include <gmsh.h>

#include <cmath>
#include <new>
#include <sstream>
#include <string>
#include <algorithm>
#include <map>
#include <utility>

#include "core/engines/engine_plugin.h"

namespace {

using amesh::Index;
using amesh::Mesh;
using amesh::engines::MeshRequest;
using amesh::engines::PlanarDomain;
using namespace amesh::engines::plugin;

const char* algorithm_name(int a) {
  switch (a) {
    case 1:
      return "Delaunay";
    case 10:
      return "HXT";
    default:
      return "?";
  }
}

struct Session {
  Session() {
    gmsh::initialize(0, nullptr, false);  // not the user's gmshrc / gmsh-options: the same mesh for everyone
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::logger::start();
    gmsh::model::add("amesh");
  }
  ~Session() {
    gmsh::logger::stop();  // (a worker meshes again: the next session starts its own)
    gmsh::finalize();
  }
};

// Every node of the model (the surface's and the volume's), numbered in their order into `m`'s
// points (m.dimension coordinates each); tags mapped to those numbers.
struct NodeTable {
  std::vector<Index> index;  // by node tag (Gmsh numbers them 1, 2, ...)
  Index at(std::size_t tag, const char* what) const {
    if (tag >= index.size() || index[tag] < 0)
      throw std::runtime_error(std::string("gmsh: ") + what + " uses a node that does not exist");
    return index[tag];
  }
};

NodeTable node_table(Mesh& m) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  std::size_t largest = 0;
  for (const std::size_t t : node_tags) largest = std::max(largest, t);
  if (largest > 4 * node_tags.size() + 16) throw std::runtime_error("gmsh: the node numbers are not compact");
  NodeTable table;
  table.index.assign(largest + 1, -1);
  const auto d = static_cast<std::ptrdiff_t>(m.dimension);
  m.points.reserve(static_cast<std::size_t>(d) * node_tags.size());
  for (std::size_t k = 0; k < node_tags.size(); ++k) {
    if (table.index[node_tags[k]] >= 0) continue;
    table.index[node_tags[k]] = static_cast<Index>(m.points.size() / static_cast<std::size_t>(d));
    const auto first = coords.begin() + static_cast<std::ptrdiff_t>(3 * k);
    m.points.insert(m.points.end(), first, first + d);
  }
  return table;
}

// Gmsh's warnings, for the report.
void collect_warnings(EngineOutput& out) {
  std::vector<std::string> log;
  gmsh::logger::get(log);
  for (const std::string& line : log)
    if (line.rfind("Warning", 0) == 0) out.warnings.push_back("gmsh: " + line);
}

// The surface's shells (triangles joined by their points), the one enclosing the most volume
// first: Gmsh's volume is bounded by a loop per shell, the first outside, the others around
// cavities (a single discrete surface of several shells fills the cavities too).
std::vector<std::vector<std::size_t>> shells(const amesh::Plc& plc) {
  std::vector<std::size_t> parent(plc.point_count());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = v;
  auto root = [&](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const amesh::PlcFacet& f : plc.facets)
    for (std::size_t k = 1; k < 3; ++k)
      parent[root(static_cast<std::size_t>(f.polygons[0][k]))] = root(static_cast<std::size_t>(f.polygons[0][0]));
  std::map<std::size_t, std::size_t> number;
  std::vector<std::vector<std::size_t>> out;
  std::vector<double> volume;
  for (std::size_t t = 0; t < plc.facets.size(); ++t) {
    const auto& v = plc.facets[t].polygons[0];
    const auto [it, added] = number.emplace(root(static_cast<std::size_t>(v[0])), out.size());
    if (added) {
      out.emplace_back();
      volume.push_back(0);
    }
    out[it->second].push_back(t);
    const double* p = &plc.points[3 * static_cast<std::size_t>(v[0])];
    const double* q = &plc.points[3 * static_cast<std::size_t>(v[1])];
    const double* r = &plc.points[3 * static_cast<std::size_t>(v[2])];
    volume[it->second] +=
        p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) + p[2] * (q[0] * r[1] - q[1] * r[0]);
  }
  std::vector<std::size_t> order(out.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return volume[x] > volume[y]; });
  std::vector<std::vector<std::size_t>> sorted;
  for (const std::size_t k : order) sorted.push_back(std::move(out[k]));
  return sorted;
}

void build_and_mesh(const MeshRequest& request, EngineOutput& out) {
  const amesh::Plc& plc = request.input;
  std::vector<int> loops;
  for (const std::vector<std::size_t>& shell : shells(plc)) {
    const int surface = gmsh::model::addDiscreteEntity(2);
    std::vector<std::size_t> tags, triangles;
    std::vector<double> coords;
    std::vector<char> added(plc.point_count(), 0);
    triangles.reserve(3 * shell.size());
    for (const std::size_t t : shell)
      for (const Index v : plc.facets[t].polygons[0]) {
        const auto p = static_cast<std::size_t>(v);
        triangles.push_back(p + 1);
        if (added[p]) continue;
        added[p] = 1;
        tags.push_back(p + 1);
        coords.insert(coords.end(), plc.points.begin() + static_cast<std::ptrdiff_t>(3 * p),
                      plc.points.begin() + static_cast<std::ptrdiff_t>(3 * p + 3));
      }
    gmsh::model::mesh::addNodes(2, surface, tags, coords);
    gmsh::model::mesh::addElementsByType(surface, 2, {}, triangles);
    loops.push_back(gmsh::model::geo::addSurfaceLoop({surface}));
  }
  gmsh::model::geo::addVolume(loops);
  gmsh::model::geo::synchronize();
  const int algorithm = static_cast<int>(engine_option(request, "algorithm", 1));
  gmsh::option::setNumber("Mesh.Algorithm3D", algorithm);
  const int threads = static_cast<int>(engine_option(request, "threads", 0));
  gmsh::option::setNumber("General.NumThreads", threads);
  double size = engine_option(request, "size_max", 0);
  if (!(size > 0) && request.max_size > 0) size = std::cbrt(6.0 * std::sqrt(2.0) * request.max_size);
  if (size > 0) gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  const int optimise = static_cast<int>(engine_option(request, "optimise", 1));
  gmsh::option::setNumber("Mesh.Optimize", optimise);
  std::ostringstream o;
  o << "gmsh::model::mesh::generate(3), Mesh.Algorithm3D = " << algorithm << " (" << algorithm_name(algorithm)
    << "), General.NumThreads = " << threads << ", Mesh.Optimize = " << optimise;
  if (size > 0) o << ", Mesh.MeshSizeMax = " << size;
  out.options = o.str();
  gmsh::model::mesh::generate(3);
  Mesh& m = out.mesh;
  m.dimension = 3;
  m.cell_dimension = 3;
  const NodeTable nodes = node_table(m);
  std::vector<std::size_t> element_tags, element_nodes;
  gmsh::model::mesh::getElementsByType(4, element_tags, element_nodes);  // 4: 4-node tetrahedra
  if (element_tags.empty()) throw std::runtime_error("gmsh: the volume mesh has no tetrahedra");
  m.cells.reserve(element_nodes.size());
  for (std::size_t e = 0; e + 4 <= element_nodes.size(); e += 4) {
    Index c[4];
    for (std::size_t k = 0; k < 4; ++k) {
      c[k] = nodes.at(element_nodes[e + k], "a tetrahedron");
    }
    m.cells.insert(m.cells.end(), c, c + 4);
  }
  orient_positively(m);
  collect_warnings(out);
}

const char* algorithm_2d_name(int a) {
  switch (a) {
    case 1:
      return "MeshAdapt";
    case 2:
      return "Automatic";
    case 5:
      return "Delaunay";
    case 6:
      return "Frontal-Delaunay";
    default:
      return "?";
  }
}

void build_and_mesh_2d(const PlanarDomain& d, const MeshRequest& request, EngineOutput& out) {
  namespace geo = gmsh::model::geo;
  const std::size_t np = d.points.size() / 2;
  for (std::size_t p = 0; p < np; ++p)
    geo::addPoint(d.points[2 * p], d.points[2 * p + 1], 0, 0, static_cast<int>(p + 1));
  // One line per segment, from its lower-numbered point; a loop's side a -> b is it or its reverse.
  std::map<std::pair<Index, Index>, int> lines;
  auto line = [&lines](Index a, Index b) {
    const std::pair<Index, Index> key{std::min(a, b), std::max(a, b)};
    auto it = lines.find(key);
    if (it == lines.end()) it = lines.emplace(key, geo::addLine(key.first + 1, key.second + 1)).first;
    return a == key.first ? it->second : -it->second;
  };
  std::vector<int> surfaces;
  for (const amesh::engines::PlanarPiece& piece : d.pieces) {
    std::vector<int> loops;
    for (const std::vector<Index>& loop : piece.loops) {
      std::vector<int> curves;
      for (std::size_t k = 0; k < loop.size(); ++k) curves.push_back(line(loop[k], loop[(k + 1) % loop.size()]));
      loops.push_back(geo::addCurveLoop(curves));
    }
    surfaces.push_back(geo::addPlaneSurface(loops));
  }
  std::vector<std::vector<int>> inner(d.pieces.size());
  for (std::size_t s = 0; s < d.pieces.size(); ++s)
    for (std::size_t k = 0; k + 1 < d.pieces[s].inner_segments.size(); k += 2)
      inner[s].push_back(std::abs(line(d.pieces[s].inner_segments[k], d.pieces[s].inner_segments[k + 1])));
  geo::synchronize();
  for (std::size_t s = 0; s < d.pieces.size(); ++s) {
    if (!inner[s].empty()) gmsh::model::mesh::embed(1, inner[s], 2, surfaces[s]);
    std::vector<int> points;
    for (const Index v : d.pieces[s].inner_points) points.push_back(static_cast<int>(v) + 1);
    if (!points.empty()) gmsh::model::mesh::embed(0, points, 2, surfaces[s]);
  }
  // Segments kept whole: each line one mesh edge.
  if (!request.split_boundary)
    for (const auto& [key, tag] : lines) gmsh::model::mesh::setTransfiniteCurve(tag, 2);
  const int algorithm = static_cast<int>(engine_option(request, "algorithm", 6));
  gmsh::option::setNumber("Mesh.Algorithm", algorithm);
  double size = engine_option(request, "size_max", 0);
  if (!(size > 0) && request.max_size > 0) size = triangle_edge_of_area(request.max_size);
  if (size > 0) gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  const int smoothing = static_cast<int>(engine_option(request, "smoothing", 1));
  gmsh::option::setNumber("Mesh.Smoothing", smoothing);
  std::ostringstream o;
  o << "gmsh::model::mesh::generate(2), Mesh.Algorithm = " << algorithm << " (" << algorithm_2d_name(algorithm)
    << "), Mesh.Smoothing = " << smoothing << ", " << surfaces.size()
    << (surfaces.size() == 1 ? " plane surface, " : " plane surfaces, ") << lines.size()
    << (lines.size() == 1 ? " line" : " lines");
  if (size > 0) o << ", Mesh.MeshSizeMax = " << size;
  if (!request.split_boundary) o << ", lines transfinite with 2 nodes";
  out.options = o.str();
  gmsh::model::mesh::generate(2);
  Mesh& m = out.mesh;
  m.dimension = 2;
  m.cell_dimension = 2;
  const NodeTable nodes = node_table(m);
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    std::vector<std::size_t> element_tags, element_nodes;
    gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes, surfaces[s]);  // 2: 3-node triangles
    for (std::size_t e = 0; e + 3 <= element_nodes.size(); e += 3) {
      for (std::size_t k = 0; k < 3; ++k) m.cells.push_back(nodes.at(element_nodes[e + k], "a triangle"));
      if (d.regions) m.regions.push_back(d.pieces[s].region);
    }
  }
  if (m.cells.empty()) throw std::runtime_error("gmsh: the mesh has no triangles");
  orient_positively(m);
  collect_warnings(out);
}

// Gmsh's last error (its logger's), while the session lives.
std::string last_error() {
  std::string last;
  try {
    gmsh::logger::getLastError(last);
  } catch (...) {
  }
  return last.empty() ? std::string("the library failed") : last;
}

template <class Build>
void run(const Build& build) {
  Session session;
  try {
    build();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    const std::string last = last_error();
    throw std::runtime_error(last.find(e.what()) != std::string::npos ? last : std::string(e.what()) + ": " + last);
  } catch (...) {  // Gmsh 4.8 throws other things too; its logger holds the message
    throw std::runtime_error(last_error());
  }
}

template <class Build>
void guarded(const Build& build, EngineFailure& failure) {
  const QuietStdout quiet;
  try {
    run(build);
  } catch (const std::bad_alloc&) {
    failure = {EngineErrorKind::OutOfMemory, "gmsh: out of memory"};
  } catch (const std::exception& e) {
    failure = {EngineErrorKind::Engine, std::string("gmsh: ") + e.what()};
  } catch (...) {
    failure = {EngineErrorKind::Engine, "gmsh: the library failed"};
  }
}

void mesh(const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  guarded([&] { build_and_mesh(request, out); }, failure);
}

void mesh_2d(const PlanarDomain& domain, const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  guarded([&] { build_and_mesh_2d(domain, request, out); }, failure);
}

const EnginePluginApi kApi{kEnginePluginVersion,
                           sizeof(Mesh),
                           sizeof(MeshRequest),
                           "gmsh",
                           GMSH_API_VERSION,
                           sizeof(PlanarDomain),
                           &mesh,
                           &mesh_2d};

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginApi* amesh_engine_plugin() { return &kApi; }
