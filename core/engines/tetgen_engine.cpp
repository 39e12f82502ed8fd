// Engine tetgen: TetGen 1.5 (the library, tetrahedralize with switches). TetGen reports errors by
// throwing an int when built as a library; they become EngineErrors with TetGen's meaning.
// TetGen cannot be interrupted in-process and crashes on some invalid input, so it runs in a
// child process (core/engines/isolated.h) that the cancel flag can kill.
#define TETLIBRARY
#include <tetgen.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/engines/engine_factories.h"
#include "core/engines/isolated.h"
#include "core/engines/self_intersections.h"

namespace amesh::engines {
namespace {

std::string tetgen_error(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the input has at least two self-intersecting facets";
    case 4: return "a very small input feature size was detected (the input may be degenerate or have nearly coincident points)";
    case 5: return "two very close input facets were detected";
    case 10: return "an input error was detected (e.g. a facet with too few points or an invalid index)";
    default: return "error code " + std::to_string(code);
  }
}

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
    return c;
  }

  MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel) const override {
    check_request(*this, request);
    if (request.radius_edge > 0 && request.radius_edge < 1.0) {
      throw InvalidArgumentError("tetgen: a radius-edge ratio below 1.0 is not reachable (TetGen's refinement needs >= 1.0; 2.0 is its default)");
    }
    check_cancel(cancel);
    const auto start_time = std::chrono::steady_clock::now();
    const Plc& plc = request.input;
    MeshResult result = begin_result(*this, request);
    MeshReport& report = result.report;

    tetgenio in;
    tetgenio out;
    tetgenio extra;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(plc.point_count());
    in.pointlist = new REAL[plc.points.size()];
    std::copy(plc.points.begin(), plc.points.end(), in.pointlist);
    const bool plain = request.triangulation == Triangulation::Delaunay;
    if (!plain) {
      if (plc.facets.empty()) throw InvalidArgumentError("tetgen: the PLC has no facets (a plain Delaunay triangulation of its points needs --delaunay)");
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
    if (!request.extra_points.empty()) {
      extra.firstnumber = 0;
      extra.numberofpoints = static_cast<int>(request.extra_points.size() / 3);
      extra.pointlist = new REAL[request.extra_points.size()];
      std::copy(request.extra_points.begin(), request.extra_points.end(), extra.pointlist);
    }

    // Switches: p PLC, z zero-based, Q quiet, A region attributes, a volume bounds, q quality,
    // Y keep boundary, D conforming, i insert extra points.
    std::ostringstream sw;
    sw.precision(17);
    if (!plain) sw << 'p';
    sw << "zQ";
    if (!plain && !plc.regions.empty()) sw << 'A';
    bool region_sizes = false;
    for (const PlcRegion& r : plc.regions) region_sizes = region_sizes || r.max_size > 0;
    if (!plain && region_sizes) sw << 'a';
    if (request.max_size > 0) sw << 'a' << request.max_size;
    if (request.radius_edge > 0 || request.min_dihedral > 0) {
      sw << 'q' << (request.radius_edge > 0 ? request.radius_edge : 2.0);
      if (request.min_dihedral > 0) sw << '/' << request.min_dihedral;
    }
    if (!request.split_boundary) sw << 'Y';
    if (request.triangulation == Triangulation::Conforming) sw << 'D';
    if (!request.extra_points.empty()) sw << 'i';
    std::string switches = sw.str();
    report.options = "tetrahedralize(\"" + switches + "\")";

    // TetGen crashes on some invalid input (self-intersecting facets) and cannot be interrupted:
    // it runs in a child process, which sends the mesh back as raw arrays.
    auto work = [&]() -> std::string {
      try {
        tetrahedralize(switches.data(), &in, &out, request.extra_points.empty() ? nullptr : &extra, nullptr);
      } catch (int code) {
        throw EngineError("tetgen: " + tetgen_error(code));
      } catch (const std::bad_alloc&) {
        throw EngineError("tetgen: out of memory");
      }
      if (out.numberoftetrahedra <= 0) throw EngineError("tetgen: the result has no tetrahedra (is the PLC closed?)");
      Mesh m;
      m.dimension = 3;
      m.cell_dimension = 3;
      m.points.assign(out.pointlist, out.pointlist + 3 * static_cast<std::size_t>(out.numberofpoints));
      // TetGen's corner order is positively oriented in this library's convention (its .ele
      // files read with positive volumes; the tests check every result).
      const auto corners = static_cast<std::size_t>(out.numberofcorners);
      m.cells.reserve(4 * static_cast<std::size_t>(out.numberoftetrahedra));
      for (int t = 0; t < out.numberoftetrahedra; ++t) {
        const int* v = out.tetrahedronlist + static_cast<std::size_t>(t) * corners;
        m.cells.insert(m.cells.end(), v, v + 4);
      }
      const auto attributes = static_cast<std::size_t>(out.numberoftetrahedronattributes);
      for (int t = 0; t < out.numberoftetrahedra && attributes > 0; ++t) {
        m.regions.push_back(static_cast<Index>(std::lround(out.tetrahedronattributelist[static_cast<std::size_t>(t) * attributes])));
      }
      return pack_mesh(m);
    };
    try {
      result.mesh = unpack_mesh(run_isolated(work, cancel, "tetgen"), "tetgen");
    } catch (const EngineError& e) {
      // Self-intersecting facets make TetGen fail or crash: name them.
      const FacetIntersections found = intersecting_facets(plc);
      if (found.pairs > 0) throw EngineError("tetgen: the input intersects itself: " + describe(found) + "; " + e.what());
      throw;
    }
    finish_report(result, request, start_time);
    return result;
  }
};

}  // namespace

std::unique_ptr<Mesher> make_tetgen_engine() { return std::make_unique<TetgenEngine>(); }

}  // namespace amesh::engines
