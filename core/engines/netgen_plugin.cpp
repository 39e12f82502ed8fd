// The plugin libamesh_netgen.so (engine_plugin.h): Netgen's volume mesher through nglib. The
// surface triangles are Netgen's boundary as they are (its advancing front fills the volume and
// adds no point on them), then its volume optimisation steps.
#include <cmath>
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

void run(const MeshRequest& request, EngineOutput& out) {
  const amesh::Plc& plc = request.input;
  Session s;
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
  nglib::Ng_Meshing_Parameters mp;
  // The size: maxh, else the edge of a regular tetrahedron of the volume bound, else Netgen's.
  double maxh = engine_option(request, "maxh", 0);
  if (!(maxh > 0) && request.max_size > 0) maxh = std::cbrt(6.0 * std::sqrt(2.0) * request.max_size);
  if (maxh > 0) mp.maxh = maxh;
  mp.minh = engine_option(request, "minh", 0);
  mp.fineness = engine_option(request, "fineness", 0.5);
  mp.grading = engine_option(request, "grading", 0.3);
  mp.optsteps_3d = static_cast<int>(engine_option(request, "optsteps", 3));
  mp.optvolmeshenable = engine_option(request, "optimise", 1) != 0 ? 1 : 0;
  mp.check_overlapping_boundary = 1;
  std::ostringstream o;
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

void mesh(const MeshRequest& request, EngineOutput& out, EngineFailure& failure) {
  const QuietStdout quiet;
  try {
    run(request, out);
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

const EnginePluginApi kApi{kEnginePluginVersion, sizeof(Mesh), sizeof(MeshRequest), "netgen", "6.2 (nglib)", &mesh};

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginApi* amesh_engine_plugin() { return &kApi; }
