// cgal3d's 3D-image meshing: CGAL Mesh_3 on a labelled image domain (every label its own
// subdomain, the region id of its cells) or, with an isovalue, on a grey image (the domain where the
// value is above it), as CGAL's mesh_3D_image and mesh_3D_gray_image examples do; the criteria
// (facet angle, size, distance, radius-edge, cell size, a cell size per label) and perturb / exude
// as options. Runs in the worker like the surface meshing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/engines/engine_factories.h"
#include "core/engines/worker_process.h"
#include "core/numbers.h"
#include "core/volume/volume.h"

namespace amesh::engines {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
using Triangulation3 = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation3>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation3>;
namespace params = CGAL::parameters;

constexpr const char* kPerLabel = "label_cell_size_";  // + the label: that label's cell size

struct ImageSettings {
  double facet_angle = 30, facet_size = 0, facet_distance = 0, radius_edge = 3, cell_size = 0;
  std::map<int, double> label_cell_size;
  bool grey = false;
  double isovalue = 0;
  bool perturb = true, exude = true;
  double time_limit = 30;

  std::string text() const {
    std::ostringstream o;
    o << "Mesh_criteria_3(facet_angle = " << facet_angle << ", facet_size = " << number_text(facet_size)
      << ", facet_distance = " << number_text(facet_distance) << ", cell_radius_edge_ratio = " << radius_edge
      << ", cell_size = " << number_text(cell_size);
    for (const auto& [label, size] : label_cell_size) o << ", cell_size[" << label << "] = " << number_text(size);
    o << ")" << (grey ? " on the grey image above " + number_text(isovalue) : " on the labelled image")
      << (perturb ? " perturb" : "") << (exude ? " exude" : "");
    if (perturb || exude) o << " (time_limit = " << time_limit << " s)";
    return o.str();
  }
};

double image_option(const MeshRequest& r, const std::string& name, double fallback, double min, double max, bool open) {
  const auto it = r.engine_options.find(name);
  if (it == r.engine_options.end()) return fallback;
  const std::string what = "cgal3d: " + name;
  open ? check_above(it->second, min, max, what) : check_range(it->second, min, max, what);
  return it->second;
}

ImageSettings image_settings(const volume::Volume& v, const MeshRequest& request) {
  for (const auto& [name, value] : request.engine_options) {
    const bool known = name == "facet_angle" || name == "facet_size" || name == "facet_distance" ||
                       name == "cell_size" || name == "isovalue" || name == "perturb" || name == "exude" ||
                       name == "time_limit" || name.rfind(kPerLabel, 0) == 0;
    if (!known)
      throw InvalidArgumentError("cgal3d: " + name +
                                 " is not an option of image meshing (facet_angle, facet_size, facet_distance, "
                                 "cell_size, label_cell_size_L, isovalue, perturb, exude, time_limit)");
  }
  // Lengths default to multiples of the voxel's size (its cube root of volume, `s`): facets of
  // about 8 voxels, within 2 voxels of the image's surface, cells of circumradius 10 voxels.
  const double s = std::cbrt(v.voxel_volume());
  constexpr double kSmallest = 1e-150;  // (Mesh_3 compares squares: below this they underflow)
  ImageSettings out;
  out.facet_angle = image_option(request, "facet_angle", 30.0, 0.0, 30.0, true);
  out.facet_size = image_option(request, "facet_size", 8 * s, kSmallest, HUGE_VAL, true);
  out.facet_distance = image_option(request, "facet_distance", 2 * s, kSmallest, HUGE_VAL, true);
  out.cell_size = image_option(request, "cell_size", 10 * s, kSmallest, HUGE_VAL, true);
  out.radius_edge = request.radius_edge > 0 ? request.radius_edge : 3.0;
  for (const auto& [name, value] : request.engine_options)
    if (name.rfind(kPerLabel, 0) == 0) {
      const std::string label = name.substr(std::strlen(kPerLabel));
      const std::int64_t id = parse_whole(label, "cgal3d: the label of " + name);
      check_above(value, kSmallest, HUGE_VAL, "cgal3d: " + name);
      out.label_cell_size[static_cast<int>(id)] = value;
    }
  if (const auto it = request.engine_options.find("isovalue"); it != request.engine_options.end()) {
    if (!std::isfinite(it->second)) throw InvalidArgumentError("cgal3d: isovalue must be finite");
    out.grey = true;
    out.isovalue = it->second;
  }
  auto flag = [&](const char* name, bool fallback) {
    const double x = image_option(request, name, fallback ? 1 : 0, 0, 1, false);
    if (x != 0 && x != 1) throw InvalidArgumentError(std::string("cgal3d: ") + name + " is 0 or 1");
    return x != 0;
  };
  out.perturb = flag("perturb", true);
  out.exude = flag("exude", true);
  out.time_limit = image_option(request, "time_limit", 30.0, 0.0, 1e6, false);
  return out;
}

// The volume as CGAL's image (a copy of the voxels; CGAL places voxel (i, j, k) at
// origin + (i vx, j vy, k vz)).
CGAL::Image_3 to_cgal_image(const volume::Volume& v) {
  WORD_KIND kind = WK_FIXED;
  SIGN sign = SGN_UNSIGNED;
  switch (v.type) {
    case volume::VoxelType::I8:
    case volume::VoxelType::I16:
    case volume::VoxelType::I32:
      sign = SGN_SIGNED;
      break;
    case volume::VoxelType::F32:
    case volume::VoxelType::F64:
      kind = WK_FLOAT;
      sign = SGN_UNKNOWN;
      break;
    default:
      break;
  }
  _image* im = ::_createImage(static_cast<std::size_t>(v.dims[0]), static_cast<std::size_t>(v.dims[1]),
                              static_cast<std::size_t>(v.dims[2]), 1, v.spacing[0], v.spacing[1], v.spacing[2],
                              volume::voxel_bytes(v.type), kind, sign);
  if (!im) throw EngineError("cgal3d: CGAL could not allocate the image");
  std::memcpy(im->data, v.bytes.data(), v.bytes.size());
  im->tx = static_cast<float>(v.origin[0]);
  im->ty = static_cast<float>(v.origin[1]);
  im->tz = static_cast<float>(v.origin[2]);
  return CGAL::Image_3(im);
}

// The complex's tetrahedra with their subdomain index as the region.
Mesh complex_to_mesh(const Complex& c3t3) {
  Mesh m;
  m.dimension = 3;
  m.cell_dimension = 3;
  std::unordered_map<const void*, Index> ids;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const auto v = c->vertex(i);
      const auto [it, inserted] = ids.emplace(&*v, static_cast<Index>(ids.size()));
      if (inserted) {
        const auto& p = v->point();
        m.points.insert(m.points.end(), {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
      }
      m.cells.push_back(it->second);
    }
    m.regions.push_back(static_cast<Index>(c3t3.subdomain_index(c)));
  }
  if (m.cells.empty())
    throw EngineError("cgal3d: Mesh_3 produced no tetrahedra (is any voxel inside, and the criteria not too coarse?)");
  return m;
}

std::string run_image_mesh3(const volume::Volume& v, const ImageSettings& s) {
  CGAL::get_default_random() = CGAL::Random(0);
  const CGAL::Image_3 image = to_cgal_image(v);
  CGAL::Random rng(0);
  const Domain domain = s.grey
                            ? Domain::create_gray_image_mesh_domain(image, params::iso_value = s.isovalue,
                                                                    params::value_outside = 0.0, params::p_rng = &rng)
                            : Domain::create_labeled_image_mesh_domain(image, params::p_rng = &rng);
  std::string stopped;
  auto note = [&](CGAL::Mesh_optimization_return_code code, const char* what) {
    if (code == CGAL::TIME_LIMIT_REACHED) stopped += std::string(stopped.empty() ? "" : " and ") + what;
  };
  auto finish = [&](Complex& c3t3) {
    if (s.perturb) note(CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = s.time_limit), "perturb_mesh_3");
    if (s.exude) note(CGAL::exude_mesh_3(c3t3, params::time_limit = s.time_limit), "exude_mesh_3");
    return pack_reply({stopped}, complex_to_mesh(c3t3));
  };
  if (s.label_cell_size.empty()) {
    const Criteria criteria(params::facet_angle = s.facet_angle, params::facet_size = s.facet_size,
                            params::facet_distance = s.facet_distance, params::cell_radius_edge_ratio = s.radius_edge,
                            params::cell_size = s.cell_size);
    Complex c3t3 = CGAL::make_mesh_3<Complex>(domain, criteria, params::no_perturb(), params::no_exude());
    return finish(c3t3);
  }
  // A cell size per label: a sizing field by the subdomain of the point.
  struct Sizing {
    const std::map<int, double>* sizes;
    double fallback;
    double operator()(const Kernel::Point_3&, const int, const Domain::Index& index) const {
      const auto* sub = boost::get<Domain::Subdomain_index>(&index);
      if (!sub) return fallback;
      const auto it = sizes->find(static_cast<int>(*sub));
      return it == sizes->end() ? fallback : it->second;
    }
  };
  const Criteria criteria(params::facet_angle = s.facet_angle, params::facet_size = s.facet_size,
                          params::facet_distance = s.facet_distance, params::cell_radius_edge_ratio = s.radius_edge,
                          params::cell_size = Sizing{&s.label_cell_size, s.cell_size});
  Complex c3t3 = CGAL::make_mesh_3<Complex>(domain, criteria, params::no_perturb(), params::no_exude());
  return finish(c3t3);
}

// A lower bound of the cells the criteria ask for: the image's box over the largest cell of
// circumradius cell_size (the regular tetrahedron's 8 R^3 / (9 sqrt 3)).
void check_image_budget(const volume::Volume& v, const ImageSettings& s, const MeshRequest& request) {
  if (request.max_cells == 0) return;
  double smallest = s.cell_size;
  for (const auto& [label, size] : s.label_cell_size) smallest = std::min(smallest, size);
  const double box = v.voxel_volume() * static_cast<double>(v.voxel_count());
  const double cell = 8 * smallest * smallest * smallest / (9 * std::sqrt(3.0));
  // Only the inside is meshed: a tenth of the box is the least this estimate assumes is inside.
  const double cells = 0.1 * box / cell;
  if (cells > static_cast<double>(request.max_cells))
    throw InvalidArgumentError("cgal3d: cell_size " + number_text(smallest) + " asks for about " +
                                   number_text(std::round(cells)) + " cells (a tenth of the image's box), more than " +
                                   "the cell budget of " + std::to_string(request.max_cells),
                               Remedy::RaiseCellBudget);
}

}  // namespace

MeshResult cgal3d_mesh_volume(const Mesher& engine, const volume::Volume& image, const MeshRequest& request,
                              const CancelFlag* cancel) {
  if (!image.consistent()) throw InvalidArgumentError("cgal3d: the image's voxels do not match its size");
  const ImageSettings settings = image_settings(image, request);
  if (!in_worker()) {
    check_image_budget(image, settings, request);
    return volume_in_worker(engine.name(), image, request, cancel);
  }
  const auto start_time = std::chrono::steady_clock::now();
  MeshResult result = begin_result(engine, request);
  WorkerReply reply = unpack_reply(run_isolated([&] { return run_image_mesh3(image, settings); }, cancel, "cgal3d",
                                                memory_budget_for(request) + image.bytes.size() * 4),
                                   "cgal3d");
  if (reply.lines.size() != 1) throw EngineError("cgal3d: malformed reply from the worker process");
  result.mesh = std::move(reply.mesh);
  result.report.options = settings.text();
  if (!reply.lines.front().empty())
    result.report.warnings.push_back(reply.lines.front() + " stopped at the time limit of " +
                                     number_text(settings.time_limit) +
                                     " s: a second run may give a different mesh (time_limit=0 runs to the end)");
  finish_report(result, request, start_time);
  result.report.steiner_points = result.mesh.vertex_count();
  return result;
}

}  // namespace amesh::engines
