// The plugin libamesh_gmsh.so (engine_plugin.h): Gmsh 4.8's 3D meshers through its C++ API. The
// surface is a discrete entity holding the triangles as they are (Gmsh keeps a discrete surface's
// mesh), bounding one volume; Gmsh's 3D algorithm (Delaunay or HXT; its Frontal needs Netgen,
// which Debian's Gmsh lacks) fills it, then its optimisers.
#include <gmsh.h>

#include <cmath>
#include <new>
#include <sstream>
#include <string>
#include <algorithm>

#include "core/engines/engine_plugin.h"

namespace {

using amesh::Index;
using amesh::Mesh;
using amesh::engines::MeshRequest;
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
  ~Session() { gmsh::finalize(); }
};

void build_and_mesh(const MeshRequest& request, EngineOutput& out) {
  const amesh::Plc& plc = request.input;
  const int surface = gmsh::model::addDiscreteEntity(2);
  std::vector<std::size_t> tags(plc.point_count());
  for (std::size_t p = 0; p < tags.size(); ++p) tags[p] = p + 1;
  gmsh::model::mesh::addNodes(2, surface, tags, plc.points);
  std::vector<std::size_t> triangles;
  triangles.reserve(3 * plc.facets.size());
  for (const amesh::PlcFacet& f : plc.facets)
    for (const Index v : f.polygons[0]) triangles.push_back(static_cast<std::size_t>(v) + 1);
  gmsh::model::mesh::addElementsByType(surface, 2, {}, triangles);
  const int loop = gmsh::model::geo::addSurfaceLoop({surface});
  gmsh::model::geo::addVolume({loop});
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
  // Every node (the surface's and the volume's), numbered in their order.
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  // Node tags are small positive numbers (Gmsh numbers them 1, 2, ...): a table from tag to index.
  std::size_t largest = 0;
  for (const std::size_t t : node_tags) largest = std::max(largest, t);
  if (largest > 4 * node_tags.size() + 16) throw std::runtime_error("gmsh: the node numbers are not compact");
  constexpr Index kNone = -1;
  std::vector<Index> index(largest + 1, kNone);
  Mesh& m = out.mesh;
  m.dimension = 3;
  m.cell_dimension = 3;
  m.points.reserve(coords.size());
  for (std::size_t k = 0; k < node_tags.size(); ++k) {
    if (index[node_tags[k]] != kNone) continue;
    index[node_tags[k]] = static_cast<Index>(m.points.size() / 3);
    m.points.insert(m.points.end(), coords.begin() + static_cast<std::ptrdiff_t>(3 * k),
                    coords.begin() + static_cast<std::ptrdiff_t>(3 * k + 3));
  }
  std::vector<std::size_t> element_tags, element_nodes;
  gmsh::model::mesh::getElementsByType(4, element_tags, element_nodes);  // 4: 4-node tetrahedra
  if (element_tags.empty()) throw std::runtime_error("gmsh: the volume mesh has no tetrahedra");
  m.cells.reserve(element_nodes.size());
  for (std::size_t e = 0; e + 4 <= element_nodes.size(); e += 4) {
    Index c[4];
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t tag = element_nodes[e + k];
      if (tag > largest || index[tag] == kNone)
        throw std::runtime_error("gmsh: a tetrahedron uses a node that does not exist");
      c[k] = index[tag];
    }
    m.cells.insert(m.cells.end(), c, c + 4);
  }
  orient_positively(m);
  std::vector<std::string> log;
  gmsh::logger::get(log);
  for (const std::string& line : log)
    if (line.rfind("Warning", 0) == 0) out.warnings.push_back("gmsh: " + line);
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

void run(const MeshRequest& request, EngineOutput& out) {
  Session session;
  try {
    build_and_mesh(request, out);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    const std::string last = last_error();
    throw std::runtime_error(last.find(e.what()) != std::string::npos ? last : std::string(e.what()) + ": " + last);
  } catch (...) {  // Gmsh 4.8 throws other things too; its logger holds the message
    throw std::runtime_error(last_error());
  }
}

void mesh(const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  const QuietStdout quiet;
  try {
    run(request, out);
  } catch (const std::bad_alloc&) {
    failure = {EngineErrorKind::OutOfMemory, "gmsh: out of memory"};
  } catch (const std::exception& e) {
    failure = {EngineErrorKind::Engine, std::string("gmsh: ") + e.what()};
  } catch (...) {
    failure = {EngineErrorKind::Engine, "gmsh: the library failed"};
  }
}

const EnginePluginApi kApi{kEnginePluginVersion, sizeof(Mesh), sizeof(MeshRequest), "gmsh", GMSH_API_VERSION, &mesh};

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginApi* amesh_engine_plugin() { return &kApi; }
