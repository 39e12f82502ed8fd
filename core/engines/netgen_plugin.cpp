// The plugin libamesh_netgen.so (engine_plugin.h): Netgen's meshers through nglib. In 3D the
// surface triangles are Netgen's boundary as they are (its advancing front fills the volume and
// adds no point on them), then its volume optimisation steps. In 2D nglib reads a geometry only
// from a file: the domain's segments go to a temporary "splinecurves2dv2" file as straight lines,
// each with the numbers of the pieces on its left and right (0: outside), and Netgen's 2D mesher
// divides them and fills the pieces.
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/engines/engine_plugin.h"

namespace nglib {
#include <nglib.h>
}

namespace {

using amesh::Index;
using amesh::Mesh;
using amesh::engines::MeshRequest;
using amesh::engines::PlanarDomain;
using namespace amesh::engines::plugin;

const char* result_text(nglib::Ng_Result r) {
  switch (r) {
    case nglib::NG_SURFACE_INPUT_ERROR:
      return "the surface is not valid input (surface input error)";
    case nglib::NG_VOLUME_FAILURE:
      return "the volume mesher failed (the surface may intersect itself or not be closed)";
    case nglib::NG_SURFACE_FAILURE:
      return "surface meshing failed";
    case nglib::NG_ERROR:
      return "error";
    default:
      return "failure";
  }
}

// The surface itself is not valid input for Netgen (an input error, not the engine's failure).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Owns nglib's state for one call.
struct Session {
  nglib::Ng_Mesh* mesh = nullptr;
  Session() {
    nglib::Ng_Init();
    mesh = nglib::Ng_NewMesh();
  }
  ~Session() {
    if (mesh) nglib::Ng_DeleteMesh(mesh);
    nglib::Ng_Exit();
  }
};

// Netgen's size and grading from the request: maxh, else `bound_edge` (the edge of a regular
// cell of the size bound) when the request has one, else Netgen's.
nglib::Ng_Meshing_Parameters parameters(const MeshRequest& request, double bound_edge) {
  nglib::Ng_Meshing_Parameters mp;
  double maxh = engine_option(request, "maxh", 0);
  if (!(maxh > 0) && request.max_size > 0) maxh = bound_edge;
  if (maxh > 0) mp.maxh = maxh;
  mp.minh = engine_option(request, "minh", 0);
  mp.fineness = engine_option(request, "fineness", 0.5);
  mp.grading = engine_option(request, "grading", 0.3);
  return mp;
}

void run(const MeshRequest& request, EngineOutput& out) {
  const amesh::Plc& plc = request.input;
  Session s;
  nglib::Ng_Meshing_Parameters mp = parameters(request, std::cbrt(6.0 * std::sqrt(2.0) * request.max_size));
  mp.optsteps_3d = static_cast<int>(engine_option(request, "optsteps", 3));
  mp.optvolmeshenable = engine_option(request, "optimise", 1) != 0 ? 1 : 0;
  mp.check_overlapping_boundary = 1;
  std::ostringstream o;
  if (engine_option(request, "remesh_surface", 0) != 0) {
    // Netgen's STL meshing: the triangles as an STL geometry (outward), its feature edges found by
    // angle, the surface meshed anew to the sizes, then filled. (nglib has no call that frees an
    // STL geometry: the caller does not keep this worker for another job.)
    nglib::Ng_STL_Geometry* geometry = nglib::Ng_STL_NewGeometry();
    for (const amesh::PlcFacet& f : plc.facets) {
      double corner[3][3];
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t c = 0; c < 3; ++c)
          corner[k][c] = plc.points[3 * static_cast<std::size_t>(f.polygons[0][k]) + c];
      nglib::Ng_STL_AddTriangle(geometry, corner[0], corner[1], corner[2]);
    }
    if (nglib::Ng_STL_InitSTLGeometry(geometry) != nglib::NG_OK)
      throw InputError("netgen: Netgen does not take the triangles as an STL geometry");
    if (nglib::Ng_STL_MakeEdges(geometry, s.mesh, &mp) != nglib::NG_OK)
      throw std::runtime_error("netgen: Netgen found no feature edges on the STL geometry");
    const nglib::Ng_Result r = nglib::Ng_STL_GenerateSurfaceMesh(geometry, s.mesh, &mp);
    if (r != nglib::NG_OK) throw std::runtime_error(std::string("netgen: STL surface meshing: ") + result_text(r));
    o << "Ng_STL_GenerateSurfaceMesh + ";
  } else {
    for (std::size_t p = 0; p < plc.point_count(); ++p) {
      double x[3] = {plc.points[3 * p], plc.points[3 * p + 1], plc.points[3 * p + 2]};
      nglib::Ng_AddPoint(s.mesh, x);
    }
    // The surface as it comes: outward (Netgen's front meshes the side its normals leave).
    for (const amesh::PlcFacet& f : plc.facets) {
      const auto& t = f.polygons[0];
      int pi[3] = {static_cast<int>(t[0]) + 1, static_cast<int>(t[1]) + 1, static_cast<int>(t[2]) + 1};
      nglib::Ng_AddSurfaceElement(s.mesh, nglib::NG_TRIG, pi);
    }
  }
  o << "Ng_GenerateVolumeMesh(maxh = " << mp.maxh << ", minh = " << mp.minh << ", fineness = " << mp.fineness
    << ", grading = " << mp.grading << ", optsteps_3d = " << (mp.optvolmeshenable ? mp.optsteps_3d : 0) << ")";
  out.options = o.str();
  const nglib::Ng_Result r = nglib::Ng_GenerateVolumeMesh(s.mesh, &mp);
  if (r == nglib::NG_SURFACE_INPUT_ERROR) throw InputError(std::string("netgen: ") + result_text(r));
  if (r != nglib::NG_OK) throw std::runtime_error(std::string("netgen: ") + result_text(r));
  const int np = nglib::Ng_GetNP(s.mesh), ne = nglib::Ng_GetNE(s.mesh);
  if (ne <= 0) throw std::runtime_error("netgen: the volume mesh has no tetrahedra (is the surface closed?)");
  Mesh& m = out.mesh;
  m.dimension = 3;
  m.cell_dimension = 3;
  m.points.resize(3 * static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) nglib::Ng_GetPoint(s.mesh, p + 1, &m.points[3 * static_cast<std::size_t>(p)]);
  m.cells.reserve(4 * static_cast<std::size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    int pi[NG_VOLUME_ELEMENT_MAXPOINTS];
    if (nglib::Ng_GetVolumeElement(s.mesh, e + 1, pi) != nglib::NG_TET)
      throw std::runtime_error("netgen: the volume mesh holds an element that is not a tetrahedron");
    Index c[4];
    for (int k = 0; k < 4; ++k) {
      if (pi[k] < 1 || pi[k] > np) throw std::runtime_error("netgen: a tetrahedron uses a point that does not exist");
      c[k] = static_cast<Index>(pi[k] - 1);
    }
    m.cells.insert(m.cells.end(), c, c + 4);
  }
  orient_positively(m);
}

// A temporary file, removed when it goes.
struct TemporaryFile {
  std::string path;
  TemporaryFile() {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/amesh-netgen-XXXXXX.in2d";
    const int fd = ::mkstemps(pattern.data(), 5);
    if (fd < 0) throw std::runtime_error("netgen: cannot create a temporary file for the 2D geometry in " + pattern);
    ::close(fd);
    path = pattern;
  }
  ~TemporaryFile() { ::unlink(path.c_str()); }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
};

void run_2d(const PlanarDomain& d, const MeshRequest& request, EngineOutput& out) {
  nglib::Ng_Meshing_Parameters mp = parameters(request, triangle_edge_of_area(request.max_size));
  // Netgen's own default (its Python module, its GUI): a segment may stay one element. (nglib's
  // default of 2 splits every segment, also where the size asks for none.)
  mp.elementsperedge = 1.0;
  mp.optsteps_2d = static_cast<int>(engine_option(request, "optsteps", 3));
  if (engine_option(request, "optimise", 1) == 0) mp.optsteps_2d = 0;
  // Every side of a loop once: the pieces on its left and right (numbered from 1; 0 outside).
  struct Sides {
    int left = 0, right = 0;  // of the side from the lower-numbered point
  };
  std::map<std::pair<Index, Index>, Sides> sides;
  std::size_t inner_points = 0;
  for (std::size_t p = 0; p < d.pieces.size(); ++p) {
    const int number = static_cast<int>(p) + 1;
    for (const std::vector<Index>& loop : d.pieces[p].loops)
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Index a = loop[k], b = loop[(k + 1) % loop.size()];
        Sides& s = sides[{std::min(a, b), std::max(a, b)}];
        (a < b ? s.left : s.right) = number;
      }
    for (std::size_t k = 0; k + 1 < d.pieces[p].inner_segments.size(); k += 2) {
      const Index a = d.pieces[p].inner_segments[k], b = d.pieces[p].inner_segments[k + 1];
      sides[{std::min(a, b), std::max(a, b)}] = {number, number};
    }
    inner_points += d.pieces[p].inner_points.size();
  }
  // (Removed as soon as Netgen has read it: a worker killed while Netgen meshes leaves no file.)
  auto file = std::make_unique<TemporaryFile>();
  {
    std::FILE* f = std::fopen(file->path.c_str(), "w");
    if (!f) throw std::runtime_error("netgen: cannot write the 2D geometry to " + file->path);
    // (The refinement factor, how fast sizes grow along a segment from its ends: 1, as in
    // Netgen's own SplineGeometry; the grading is the meshing parameter's.)
    std::fprintf(f, "splinecurves2dv2\n1\n\npoints\n");
    for (std::size_t p = 0; 2 * p + 1 < d.points.size(); ++p)
      std::fprintf(f, "%zu %.17g %.17g\n", p + 1, d.points[2 * p], d.points[2 * p + 1]);
    std::fprintf(f, "\nsegments\n");
    for (const auto& [key, s] : sides)
      std::fprintf(f, "%d %d 2 %lld %lld\n", s.left, s.right, static_cast<long long>(key.first) + 1,
                   static_cast<long long>(key.second) + 1);
    std::fprintf(f, "\nmaterials\n");
    for (std::size_t p = 0; p < d.pieces.size(); ++p)
      std::fprintf(f, "%zu piece%zu -maxh=%.17g\n", p + 1, p + 1, mp.maxh);
    if (std::fclose(f) != 0) throw std::runtime_error("netgen: cannot write the 2D geometry to " + file->path);
  }
  std::ostringstream o;
  o << "Ng_GenerateMesh_2D(maxh = " << mp.maxh << ", minh = " << mp.minh << ", fineness = " << mp.fineness
    << ", grading = " << mp.grading << ", optsteps_2d = " << mp.optsteps_2d << "), " << d.pieces.size()
    << (d.pieces.size() == 1 ? " domain, " : " domains, ") << sides.size()
    << (sides.size() == 1 ? " straight segment" : " straight segments");
  out.options = o.str();
  if (inner_points > 0)
    out.warnings.push_back("netgen: " + std::to_string(inner_points) +
                           " input points on no segment are not vertices of the mesh (Netgen meshes a plane "
                           "domain from its segments)");
  nglib::Ng_Init();
  // (nglib has no call that frees a 2D geometry; the worker ends after the job.)
  struct Exit {
    nglib::Ng_Mesh* mesh = nullptr;
    ~Exit() {
      if (mesh) nglib::Ng_DeleteMesh(mesh);
      nglib::Ng_Exit();
    }
  } s;
  nglib::Ng_Geometry_2D* geometry = nglib::Ng_LoadGeometry_2D(file->path.c_str());
  file.reset();
  if (!geometry) throw std::runtime_error("netgen: the 2D geometry was not read");
  const nglib::Ng_Result r = nglib::Ng_GenerateMesh_2D(geometry, &s.mesh, &mp);
  if (r != nglib::NG_OK || !s.mesh) throw std::runtime_error(std::string("netgen: ") + result_text(r));
  const int np = nglib::Ng_GetNP_2D(s.mesh), ne = nglib::Ng_GetNE_2D(s.mesh);
  if (ne <= 0) throw std::runtime_error("netgen: the mesh has no triangles");
  Mesh& m = out.mesh;
  m.dimension = 2;
  m.cell_dimension = 2;
  m.points.resize(2 * static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) nglib::Ng_GetPoint_2D(s.mesh, p + 1, &m.points[2 * static_cast<std::size_t>(p)]);
  m.cells.reserve(3 * static_cast<std::size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    int pi[8], domain = 0;
    if (nglib::Ng_GetElement_2D(s.mesh, e + 1, pi, &domain) != nglib::NG_TRIG)
      throw std::runtime_error("netgen: the mesh holds an element that is not a triangle");
    for (int k = 0; k < 3; ++k) {
      if (pi[k] < 1 || pi[k] > np) throw std::runtime_error("netgen: a triangle uses a point that does not exist");
      m.cells.push_back(static_cast<Index>(pi[k] - 1));
    }
    if (domain < 1 || static_cast<std::size_t>(domain) > d.pieces.size())
      throw std::runtime_error("netgen: a triangle lies in domain " + std::to_string(domain) + ", which was not given");
    if (d.regions) m.regions.push_back(d.pieces[static_cast<std::size_t>(domain) - 1].region);
  }
  orient_positively(m);
}

template <class Run>
void guarded(const Run& run, EngineFailure& failure) {
  const QuietStdout quiet;
  try {
    run();
  } catch (const std::bad_alloc&) {
    failure = {EngineErrorKind::OutOfMemory, "netgen: out of memory"};
  } catch (const InputError& e) {
    failure = {EngineErrorKind::InvalidInput, e.what()};
  } catch (const std::exception& e) {
    const std::string what = e.what();
    failure = {EngineErrorKind::Engine, what.rfind("netgen: ", 0) == 0 ? what : "netgen: " + what};
  } catch (...) {
    failure = {EngineErrorKind::Engine, "netgen: the library failed (an exception of its own)"};
  }
}

void mesh(const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  guarded([&] { run(request, out); }, failure);
}

void mesh_2d(const PlanarDomain& domain, const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  guarded([&] { run_2d(domain, request, out); }, failure);
}

const EnginePluginApi kApi{kEnginePluginVersion,
                           sizeof(Mesh),
                           sizeof(MeshRequest),
                           "netgen",
                           "6.2 (nglib)",
                           sizeof(PlanarDomain),
                           &mesh,
                           &mesh_2d};

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginApi* amesh_engine_plugin() { return &kApi; }
