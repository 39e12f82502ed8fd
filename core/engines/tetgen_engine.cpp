// Engine tetgen: TetGen 1.5 (the library, tetrahedralize with switches). TetGen reports errors by
// throwing an int when built as a library; they become EngineErrors with TetGen's meaning.
// TetGen cannot be interrupted in-process and crashes on some invalid input, so it runs in a
// child process (core/engines/worker_process.h) that the cancel flag can kill.
#define TETLIBRARY
#include <tetgen.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <vector>

#include "core/engines/engine_factories.h"
#include "core/engines/tetgen_calls.h"
#include "core/engines/worker_process.h"
#include "core/hull.h"
#include "core/engines/self_intersections.h"
#include "core/numbers.h"
#include "core/quality.h"
#include "core/geometry.h"

namespace amesh::engines {
// TetGen failed (or crashed) on `plc`: when its facets intersect, repeat or have no area, throws
// that message (with TetGen's own); otherwise returns, and the caller rethrows `failure` as it is.
void explain_failure(const Plc& plc, const EngineError& failure) {
  const FacetIntersections found = intersecting_facets(plc);
  if (!found.any()) return;
  throw EngineError(std::string("tetgen: the input ") + (found.pairs ? "intersects itself: " : "is not valid: ") +
                    describe(found) + " (tetgen failed on it: " + failure.what() + ")");
}

namespace {

// A number for TetGen's -q: its parser takes digits and '.' only ("q1e+17" is -q1 and -e), so the
// value is written without an exponent (check_options bounds it to 1e9 and 70 degrees).
std::string plain_decimal(double x) {
  std::string t;
  for (int digits = 0; digits <= 17; ++digits) {  // the fewest digits after the point that read back as x
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(digits);
    o << x;
    t = o.str();
    if (std::strtod(t.c_str(), nullptr) == x) break;
  }
  return t;
}

std::string tetgen_error(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the input has at least two self-intersecting facets";
    case 4:
      return "a very small input feature size was detected (the input may be degenerate or have nearly coincident "
             "points)";
    case 5:
      return "two very close input facets were detected";
    case 10:
      return "an input error was detected (e.g. a facet with too few points or an invalid index)";
    default:
      return "error code " + std::to_string(code);
  }
}

// The refinement that follows TetGen's first run. TetGen does not always meet its own bounds in
// one run: it refuses circumcentres that fall in the protecting balls of sharp input features
// (5 % of the elephant's tetrahedra stay above -q2, up to 4.3), and its mesh optimisation after
// refinement can push a few tetrahedra over their volume bound (0.02 % of example.poly's). Running
// it again on its own output (-r, the mesh as input, without optimisation) splits them: the bounds
// hold after a few passes where they can be met at all. Passes stop when every tetrahedron is
// within its bounds, when a pass changes nothing, or after the engine option refinement_passes
// (default kRepairPasses; 0 gives TetGen's first run as it is).
constexpr int kRepairPasses = 8;

struct Violations {
  std::size_t ratio = 0;  // tetrahedra above the radius-edge bound
  double worst_ratio = 0;
  std::size_t volume = 0;   // tetrahedra above their volume bound
  double worst_volume = 0;  // largest volume / bound
  std::size_t count() const { return ratio + volume; }
};

// TetGen's output as a Mesh. TetGen's corner order is positively oriented in this library's
// convention (its .ele files read with positive volumes; the tests check every result).
Mesh to_mesh(const tetgenio& out) {
  Mesh m;
  m.dimension = 3;
  m.cell_dimension = 3;
  m.points.assign(out.pointlist, out.pointlist + 3 * static_cast<std::size_t>(out.numberofpoints));
  const auto corners = static_cast<std::size_t>(out.numberofcorners);
  m.cells.reserve(4 * static_cast<std::size_t>(out.numberoftetrahedra));
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    const int* c = out.tetrahedronlist + static_cast<std::size_t>(t) * corners;
    m.cells.insert(m.cells.end(), c, c + 4);
  }
  const auto attributes = static_cast<std::size_t>(out.numberoftetrahedronattributes);
  for (int t = 0; t < out.numberoftetrahedra && attributes > 0; ++t) {
    m.regions.push_back(
        static_cast<Index>(std::lround(out.tetrahedronattributelist[static_cast<std::size_t>(t) * attributes])));
  }
  return m;
}

// The volume bound of each tetrahedron of `out` (<= 0: none): the global bound and its region's.
std::vector<double> volume_bounds(const tetgenio& out, const MeshRequest& request) {
  std::vector<double> bound(static_cast<std::size_t>(out.numberoftetrahedra),
                            request.max_size > 0 ? request.max_size : -1.0);
  if (out.numberoftetrahedronattributes > 0) {
    for (int t = 0; t < out.numberoftetrahedra; ++t) {
      const double attribute =
          out.tetrahedronattributelist[static_cast<std::size_t>(t) *
                                       static_cast<std::size_t>(out.numberoftetrahedronattributes)];
      for (const PlcRegion& r : request.input.regions) {
        if (r.attribute != attribute || !(r.max_size > 0)) continue;
        double& b = bound[static_cast<std::size_t>(t)];
        b = b > 0 ? std::min(b, r.max_size) : r.max_size;
      }
    }
  }
  return bound;
}

// The tetrahedra of `m` above the radius-edge bound or their volume bound, measured as the tests
// and `amesh quality` measure them.
Violations find_violations(const Mesh& m, const MeshRequest& request, const std::vector<double>& bound) {
  Violations v;
  const double ratio_bound = request.radius_edge > 0 ? request.radius_edge : (request.min_dihedral > 0 ? 2.0 : 0.0);
  if (ratio_bound > 0) {
    for (const double r : cell_quality(m, QualityMeasure::RadiusEdgeRatio)) {
      if (r > ratio_bound * (1 + 1e-12)) {
        ++v.ratio;
        v.worst_ratio = std::max(v.worst_ratio, r);
      }
    }
  }
  const std::vector<double> volumes = cell_measures(m);
  for (std::size_t t = 0; t < volumes.size(); ++t) {
    const double b = bound[t], vol = std::fabs(volumes[t]);
    if (b > 0 && vol > b * (1 + 1e-12)) {
      ++v.volume;
      v.worst_volume = std::max(v.worst_volume, vol / b);
    }
  }
  return v;
}

template <class T>
T* copy_array(const T* src, std::size_t n) {
  if (src == nullptr || n == 0) return nullptr;
  T* dst = new T[n];
  std::copy(src, src + n, dst);
  return dst;
}

// TetGen's output as the input of a refinement run (-r): points, tetrahedra with their attributes
// and volume bounds, boundary faces and edges with their markers.
void refinement_input(const tetgenio& out, const std::vector<double>& bound, tetgenio& next) {
  next.firstnumber = out.firstnumber;
  next.mesh_dim = 3;
  next.numberofpoints = out.numberofpoints;
  next.pointlist = copy_array(out.pointlist, 3 * static_cast<std::size_t>(out.numberofpoints));
  next.pointmarkerlist = copy_array(out.pointmarkerlist, static_cast<std::size_t>(out.numberofpoints));
  next.numberofpointattributes = out.numberofpointattributes;
  next.pointattributelist =
      copy_array(out.pointattributelist,
                 static_cast<std::size_t>(out.numberofpoints) * static_cast<std::size_t>(out.numberofpointattributes));
  next.numberoftetrahedra = out.numberoftetrahedra;
  next.numberofcorners = out.numberofcorners;
  next.tetrahedronlist = copy_array(out.tetrahedronlist, static_cast<std::size_t>(out.numberoftetrahedra) *
                                                             static_cast<std::size_t>(out.numberofcorners));
  next.numberoftetrahedronattributes = out.numberoftetrahedronattributes;
  next.tetrahedronattributelist =
      copy_array(out.tetrahedronattributelist, static_cast<std::size_t>(out.numberoftetrahedra) *
                                                   static_cast<std::size_t>(out.numberoftetrahedronattributes));
  next.tetrahedronvolumelist = copy_array(bound.data(), bound.size());
  next.numberoftrifaces = out.numberoftrifaces;
  next.trifacelist = copy_array(out.trifacelist, 3 * static_cast<std::size_t>(out.numberoftrifaces));
  next.trifacemarkerlist = copy_array(out.trifacemarkerlist, static_cast<std::size_t>(out.numberoftrifaces));
  next.numberofedges = out.numberofedges;
  next.edgelist = copy_array(out.edgelist, 2 * static_cast<std::size_t>(out.numberofedges));
  next.edgemarkerlist = copy_array(out.edgemarkerlist, static_cast<std::size_t>(out.numberofedges));
}

}  // namespace

// TetGen's tetrahedralize with its failures as engine errors.
void run_tetgen(char* switches, tetgenio* from, tetgenio* to, tetgenio* add) {
  try {
    tetrahedralize(switches, from, to, add, nullptr);
  } catch (int code) {
    throw EngineError("tetgen: " + tetgen_error(code));
  } catch (const std::bad_alloc&) {
    throw EngineError("tetgen: out of memory");
  }
}

namespace {

// The switches of a refinement of an existing mesh (-r): regions (A), q radius-edge/min-dihedral,
// Y to keep the boundary, O level/kinds (mesh optimisation), o/ the largest dihedral angle the
// optimisation aims at; the engine options checked.
std::string refine_switches(const Mesh& mesh, const MeshRequest& request) {
  double level = 2, kinds = 7, max_dihedral = 0;
  for (const auto& [key, value] : request.engine_options) {
    if (key == "optimisation_level" && value >= 0 && value <= 10 && value == std::floor(value))
      level = value;
    else if (key == "optimisation_kinds" && value >= 0 && value <= 7 && value == std::floor(value))
      kinds = value;
    else if (key == "max_dihedral" && value > 90 && value < 180)
      max_dihedral = value;
    else
      throw InvalidArgumentError(
          "tetgen: refine option " + key + " = " + std::to_string(value) +
          " is unknown or out of range (optimisation_level 0..10, optimisation_kinds 0..7, max_dihedral 90..180)");
  }
  std::ostringstream sw;
  sw.precision(17);
  sw << "rzQ";
  if (mesh.has_regions()) sw << 'A';
  sw << 'q' << plain_decimal(request.radius_edge > 0 ? request.radius_edge : 2.0);
  if (request.min_dihedral > 0) sw << '/' << plain_decimal(request.min_dihedral);
  if (!request.split_boundary) sw << 'Y';
  sw << 'O' << level << '/' << kinds;
  if (max_dihedral > 0) sw << "o/" << max_dihedral;
  return sw.str();
}

// An existing mesh as TetGen's input: its tetrahedra, their regions and its boundary and interface
// faces `faces`.
void mesh_input(const Mesh& mesh, const Mesh& faces, tetgenio& in) {
  in.firstnumber = 0;
  in.mesh_dim = 3;
  in.numberofpoints = static_cast<int>(mesh.vertex_count());
  in.pointlist = copy_array(mesh.points.data(), mesh.points.size());
  in.numberoftetrahedra = static_cast<int>(mesh.cell_count());
  in.numberofcorners = 4;
  in.tetrahedronlist = copy_array(mesh.cells.data(), mesh.cells.size());
  if (mesh.has_regions()) {
    in.numberoftetrahedronattributes = 1;
    in.tetrahedronattributelist = new REAL[mesh.cell_count()];
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) in.tetrahedronattributelist[c] = mesh.regions[c];
  }
  in.numberoftrifaces = static_cast<int>(faces.cell_count());
  in.trifacelist = copy_array(faces.cells.data(), faces.cells.size());
  in.trifacemarkerlist = new int[faces.cell_count()];
  for (std::size_t f = 0; f < faces.cell_count(); ++f) in.trifacemarkerlist[f] = 1;
}

// The number of refinement passes the request allows (refinement_passes, else kRepairPasses); the
// radius-edge bound checked.
int pass_limit_of(const MeshRequest& request) {
  if (request.radius_edge > 0 && request.radius_edge < 1.0) {
    throw InvalidArgumentError(
        "tetgen: a radius-edge ratio below 1.0 is not reachable (TetGen's refinement needs >= 1.0; 2.0 is its "
        "default)");
  }
  int pass_limit = kRepairPasses;
  if (const auto it = request.engine_options.find("refinement_passes"); it != request.engine_options.end()) {
    if (!(it->second >= 0 && it->second <= 100 && it->second == std::floor(it->second)))
      throw InvalidArgumentError("tetgen: refinement_passes must be a whole number in 0..100");
    pass_limit = static_cast<int>(it->second);
  }
  return pass_limit;
}

}  // namespace

// The PLC's facets (with their polygons, holes and markers), holes and regions as TetGen's input.
void plc_facets_input(const Plc& plc, tetgenio& in) {
  in.numberoffacets = static_cast<int>(plc.facets.size());
  in.facetlist = new tetgenio::facet[plc.facets.size()];
  in.facetmarkerlist = new int[plc.facets.size()];
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    const PlcFacet& src = plc.facets[f];
    tetgenio::facet& dst = in.facetlist[f];
    tetgenio::init(&dst);
    dst.numberofpolygons = static_cast<int>(src.polygons.size());
    dst.polygonlist = new tetgenio::polygon[src.polygons.size()];
    for (std::size_t p = 0; p < src.polygons.size(); ++p) {
      tetgenio::polygon& poly = dst.polygonlist[p];
      tetgenio::init(&poly);
      poly.numberofvertices = static_cast<int>(src.polygons[p].size());
      poly.vertexlist = new int[src.polygons[p].size()];
      std::copy(src.polygons[p].begin(), src.polygons[p].end(), poly.vertexlist);
    }
    dst.numberofholes = static_cast<int>(src.holes.size() / 3);
    if (dst.numberofholes > 0) {
      dst.holelist = new REAL[src.holes.size()];
      std::copy(src.holes.begin(), src.holes.end(), dst.holelist);
    }
    in.facetmarkerlist[f] = src.marker;
  }
  in.numberofholes = static_cast<int>(plc.holes.size() / 3);
  if (in.numberofholes > 0) {
    in.holelist = new REAL[plc.holes.size()];
    std::copy(plc.holes.begin(), plc.holes.end(), in.holelist);
  }
  in.numberofregions = static_cast<int>(plc.regions.size());
  if (in.numberofregions > 0) {
    in.regionlist = new REAL[plc.regions.size() * 5];
    for (std::size_t r = 0; r < plc.regions.size(); ++r) {
      const PlcRegion& region = plc.regions[r];
      REAL* dst = in.regionlist + 5 * r;
      dst[0] = region.point[0];
      dst[1] = region.point[1];
      dst[2] = region.point[2];
      dst[3] = region.attribute;
      dst[4] = region.max_size > 0 ? region.max_size : -1.0;
    }
  }
}

namespace {

// The switches of a meshing request and of its refinement passes. First run: p PLC, z zero-based,
// Q quiet, A region attributes, a volume bounds, q quality, Y keep boundary, D conforming, i insert
// extra points. The passes: the mesh as input (r), the same bounds (per-tetrahedron volumes a), no
// optimisation afterwards (O0).
struct MeshSwitches {
  std::string first;
  std::string repair;
  bool bounded = false;  // any bound the passes repair
};

MeshSwitches mesh_switches(const MeshRequest& request) {
  const Plc& plc = request.input;
  const bool plain = request.triangulation == Triangulation::Delaunay;
  // The quality and boundary switches, the same in the first run and the refinement passes.
  auto quality_switches = [&](std::ostream& o) {
    if (request.radius_edge > 0 || request.min_dihedral > 0) {
      o << 'q' << plain_decimal(request.radius_edge > 0 ? request.radius_edge : 2.0);
      if (request.min_dihedral > 0) o << '/' << plain_decimal(request.min_dihedral);
    }
    if (!request.split_boundary) o << 'Y';
  };
  bool region_sizes = false;
  for (const PlcRegion& r : plc.regions) region_sizes = region_sizes || r.max_size > 0;
  std::ostringstream sw;
  sw.precision(17);
  if (!plain) sw << 'p';
  sw << "zQ";
  if (!plain && !plc.regions.empty()) sw << 'A';
  if (!plain && region_sizes) sw << 'a';
  if (request.max_size > 0) sw << 'a' << request.max_size;
  quality_switches(sw);
  if (request.triangulation == Triangulation::Conforming) sw << 'D';
  if (!request.extra_points.empty()) sw << 'i';
  std::ostringstream rsw;
  rsw.precision(17);
  rsw << "rzQ";
  if (!plain && !plc.regions.empty()) rsw << 'A';
  if (request.max_size > 0 || region_sizes) rsw << 'a';
  quality_switches(rsw);
  rsw << "O0";
  MeshSwitches out;
  out.first = sw.str();
  out.repair = rsw.str();
  out.bounded = request.radius_edge > 0 || request.min_dihedral > 0 || request.max_size > 0 || region_sizes;
  return out;
}

// In the worker: TetGen's first run, then refinement passes while tetrahedra exceed their bounds
// (see kRepairPasses). The reply: the passes and what is left over ("passes ratio worst_ratio
// volume worst_volume"), with the mesh.
std::string mesh_and_repair(const MeshRequest& request, MeshSwitches switches, int pass_limit, tetgenio& in,
                            tetgenio* extra) {
  tetgenio out;
  run_tetgen(switches.first.data(), &in, &out, extra);
  if (out.numberoftetrahedra <= 0) throw EngineError("tetgen: the result has no tetrahedra (is the PLC closed?)");
  tetgenio* current = &out;
  std::unique_ptr<tetgenio> owned;
  Mesh m = to_mesh(out);
  int passes = 0;
  Violations v;
  if (switches.bounded) {
    std::vector<double> bound = volume_bounds(*current, request);
    v = find_violations(m, request, bound);
    while (v.count() > 0 && passes < pass_limit) {
      tetgenio next;
      refinement_input(*current, bound, next);
      auto refined = std::make_unique<tetgenio>();
      run_tetgen(switches.repair.data(), &next, refined.get(), nullptr);
      if (refined->numberoftetrahedra <= 0) throw EngineError("tetgen: a refinement pass returned no tetrahedra");
      ++passes;
      const bool changed = refined->numberofpoints != current->numberofpoints ||
                           refined->numberoftetrahedra != current->numberoftetrahedra;
      owned = std::move(refined);
      current = owned.get();
      m = to_mesh(*current);
      bound = volume_bounds(*current, request);
      v = find_violations(m, request, bound);
      if (!changed) break;
    }
  }
  std::ostringstream head;
  head.precision(17);
  head << passes << ' ' << v.ratio << ' ' << v.worst_ratio << ' ' << v.volume << ' ' << v.worst_volume;
  return pack_reply({head.str()}, m);
}

// The worker's reply to mesh_and_repair into `result`: the mesh, the passes in the options and
// what is left over as warnings.
void take_repaired(WorkerReply reply, const std::string& repair_switches, MeshResult& result) {
  if (reply.lines.size() != 1) throw EngineError("tetgen: the worker's reply has no summary line");
  std::istringstream head(reply.lines.front());
  int passes = 0;
  Violations left;
  if (!(head >> passes >> left.ratio >> left.worst_ratio >> left.volume >> left.worst_volume))
    throw EngineError("tetgen: the worker's summary line is unreadable");
  result.mesh = std::move(reply.mesh);
  MeshReport& report = result.report;
  if (passes > 0)
    report.options += " + " + std::to_string(passes) + " refinement pass" + (passes > 1 ? "es" : "") +
                      " tetrahedralize(\"" + repair_switches + "\")";
  if (left.ratio > 0) {
    std::ostringstream w;
    w << left.ratio << " tetrahedra above the radius-edge bound (worst " << left.worst_ratio << ") after " << passes
      << " refinement passes";
    report.warnings.push_back(w.str());
  }
  if (left.volume > 0) {
    std::ostringstream w;
    w << left.volume << " tetrahedra above their volume bound (worst " << left.worst_volume << " times it) after "
      << passes << " refinement passes";
    report.warnings.push_back(w.str());
  }
}

// TetGen's Delaunay refinement ends for radius-edge bounds of 2 and above; its dihedral bound has
// no such guarantee. In practice (example.poly, the shared elephant) it ends up to about 20 degrees
// and radius-edge ratios down to 1.1, and beyond either it can run forever without growing: 25 to
// 70 degrees or a ratio of 1.0 spin for minutes at a few megabytes, so the cell budget never stops
// them. Such a request without a time limit of its own gets its guard_time_limit; when that ends
// it, the error says why and what to do.
constexpr double kEndingDihedral = 20.0;
constexpr double kEndingRadiusEdge = 1.1;

// What in the request may keep TetGen from ending ("" when nothing).
std::string ending_risk(const MeshRequest& r) {
  std::ostringstream risk;
  if (r.min_dihedral > kEndingDihedral)
    risk << "a minimum dihedral angle above " << number_text(kEndingDihedral)
         << " degrees (asked: " << number_text(r.min_dihedral) << ")";
  if (r.radius_edge > 0 && r.radius_edge < kEndingRadiusEdge)
    risk << (risk.tellp() > 0 ? " and " : "") << "a radius-edge ratio below " << number_text(kEndingRadiusEdge)
         << " (asked: " << number_text(r.radius_edge) << ")";
  return risk.str();
}

constexpr const char* kEndingRemedy =
    "ask for less and raise the angles afterwards by refinement (amesh refine, the Refinement panel)";

class TetgenEngine : public Mesher {
 public:
  std::string name() const override { return "tetgen"; }
  std::string description() const override { return "TetGen 1.5 constrained/conforming Delaunay tetrahedralisation"; }
  Capabilities capabilities() const override {
    Capabilities c;
    c.dimension = 3;
    c.radius_edge = true;
    c.min_dihedral = true;
    c.keep_boundary = true;
    c.options = {"refinement_passes"};
    c.option_info = {{"refinement_passes", 0, 100, kRepairPasses, true, false,
                      "runs of TetGen's refinement on its own output while cells exceed their bounds"}};
    c.guarantees =
        "Keeps every input facet (split by Steiner points unless the boundary is kept whole) and the regions; "
        "radius-edge ratio and volume bounds hold, dihedral bounds where TetGen reaches them.";
    c.refines_meshes = true;
    c.refine_options = {"optimisation_level", "optimisation_kinds", "max_dihedral"};
    return c;
  }

  // TetGen's -r on the tetrahedra, their regions and the boundary and interface faces (see
  // refine_switches).
  MeshResult refine_mesh(const Mesh& mesh, const MeshRequest& request, const CancelFlag* cancel) const override {
    if (mesh.dimension != 3 || mesh.cell_dimension != 3)
      throw InvalidMeshError("tetgen: refinement needs a tetrahedral mesh");
    if (request.radius_edge > 0 && request.radius_edge < 1.0)
      throw InvalidArgumentError(
          "tetgen: a radius-edge ratio below 1.0 is not reachable (TetGen's refinement needs >= 1.0)");
    if (!in_worker())  // TetGen runs in a worker process
      return run_guarded(request, name(), ending_risk(request), kEndingRemedy,
                         [&](const MeshRequest& r) { return refine_in_worker(name(), mesh, r, cancel); });
    std::string switches = refine_switches(mesh, request);
    check_cancel(cancel);
    const auto start_time = std::chrono::steady_clock::now();
    MeshResult result;
    result.report.engine = name();
    result.report.input_points = mesh.vertex_count();
    result.report.options = "tetrahedralize(\"" + switches + "\") on the existing mesh";
    HullOptions h;
    h.interfaces = mesh.has_regions();
    h.compact = false;
    const Mesh faces = hull(mesh, h);
    auto work = [&]() -> std::string {
      tetgenio in, out;
      mesh_input(mesh, faces, in);
      run_tetgen(switches.data(), &in, &out, nullptr);
      if (out.numberoftetrahedra <= 0) throw EngineError("tetgen: the refined mesh has no tetrahedra");
      return pack_reply({}, to_mesh(out));
    };
    WorkerReply reply = unpack_reply(run_isolated(work, cancel, "tetgen", memory_budget_for(request)), "tetgen");
    result.mesh = std::move(reply.mesh);
    if (!mesh.has_regions()) result.mesh.regions.clear();
    result.report.vertices = result.mesh.vertex_count();
    result.report.cells = result.mesh.cell_count();
    result.report.steiner_points =
        result.report.vertices > mesh.vertex_count() ? result.report.vertices - mesh.vertex_count() : 0;
    result.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return result;
  }

  MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel) const override {
    check_request(*this, request);
    if (!in_worker()) {  // TetGen runs in a worker process
      try {
        return run_guarded(request, name(), ending_risk(request), kEndingRemedy,
                           [&](const MeshRequest& r) { return mesh_in_worker(name(), r, cancel); });
      } catch (const WorkerError&) {
        throw;  // the machinery, not the input
      } catch (const TimeLimitError&) {
        throw;  // stopped, not failed
      } catch (const EngineError& e) {
        // Self-intersecting facets make TetGen fail or crash (the worker with it): name them.
        if (std::string(e.what()).find("tetgen: the input ") != std::string::npos) throw;
        explain_failure(request.input, e);
        throw;
      }
    }
    const int pass_limit = pass_limit_of(request);
    check_cancel(cancel);
    const auto start_time = std::chrono::steady_clock::now();
    const Plc& plc = request.input;
    MeshResult result = begin_result(*this, request);
    tetgenio in;
    tetgenio extra;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(plc.point_count());
    in.pointlist = new REAL[plc.points.size()];
    std::copy(plc.points.begin(), plc.points.end(), in.pointlist);
    if (request.triangulation != Triangulation::Delaunay) {
      if (plc.facets.empty())
        throw InvalidArgumentError(
            "tetgen: the PLC has no facets (only a plain Delaunay triangulation of its points is possible)",
            Remedy::PlainDelaunay);
      plc_facets_input(plc, in);
    }
    if (!request.extra_points.empty()) {
      extra.firstnumber = 0;
      extra.numberofpoints = static_cast<int>(request.extra_points.size() / 3);
      extra.pointlist = new REAL[request.extra_points.size()];
      std::copy(request.extra_points.begin(), request.extra_points.end(), extra.pointlist);
    }
    const MeshSwitches switches = mesh_switches(request);
    result.report.options = "tetrahedralize(\"" + switches.first + "\")";
    // TetGen crashes on some invalid input (self-intersecting facets) and cannot be interrupted:
    // it runs in a child process, which sends the mesh back as raw arrays.
    auto work = [&]() -> std::string {
      return mesh_and_repair(request, switches, pass_limit, in, request.extra_points.empty() ? nullptr : &extra);
    };
    try {
      take_repaired(unpack_reply(run_isolated(work, cancel, "tetgen", memory_budget_for(request)), "tetgen"),
                    switches.repair, result);
    } catch (const EngineError& e) {
      // Self-intersecting facets make TetGen fail or crash: name them.
      explain_failure(plc, e);
      throw;
    }
    finish_report(result, request, start_time);
    return result;
  }
};

}  // namespace

std::unique_ptr<Mesher> make_tetgen_engine() { return std::make_unique<TetgenEngine>(); }

}  // namespace amesh::engines
