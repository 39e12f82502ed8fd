#include "core/volume/volume_mesher.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>

#include "core/errors.h"
#include "core/geometry.h"

namespace amesh::volume {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string label_list(const std::set<std::int64_t>& labels) {
  std::string out;
  std::size_t shown = 0;
  for (const std::int64_t l : labels) {
    if (shown++ == 12) return out + ", ...";
    out += (out.empty() ? "" : ", ") + std::to_string(l);
  }
  return out;
}

}  // namespace

std::string_view method_name(VolumeMethod method) {
  switch (method) {
    case VolumeMethod::Cgal:
      return "cgal";
  }
  return "?";
}

PreparedLabels prepare_labels(const Volume& v, const LabelSelection& s) {
  if (!is_integer(v.type))
    throw InvalidArgumentError(v.source + ": a " + std::string(voxel_type_name(v.type)) +
                               " image has no labels: give an isovalue (the domain is where the value is above it)");
  const VolumeSummary summary = summarize(v);
  std::set<std::int64_t> present;
  for (const LabelCount& l : summary.labels) present.insert(l.label);
  auto require = [&](std::int64_t label, const char* role) {
    if (!present.count(label))
      throw InvalidArgumentError(v.source + ": " + role + " " + std::to_string(label) +
                                 " is not in the image (its labels: " + label_list(present) + ")");
  };
  for (const std::int64_t l : s.keep) require(l, "label");
  for (const std::int64_t l : s.ignore) require(l, "the ignored label");
  std::map<std::int64_t, std::int64_t> into;
  for (const auto& [from, to] : s.merge) {
    require(from, "the merged label");
    require(to, "the label merged into");
    into[from] = to;
  }
  // The label each value ends up as (-1: outside).
  std::map<std::int64_t, std::int64_t> final_label;
  const std::set<std::int64_t> keep(s.keep.begin(), s.keep.end()), ignore(s.ignore.begin(), s.ignore.end());
  for (const std::int64_t l : present) {
    std::int64_t target = l;
    for (int hops = 0; into.count(target) && hops < 64; ++hops) target = into[target];
    const bool outside = l == s.background || target == s.background || ignore.count(l) || ignore.count(target) ||
                         (!keep.empty() && !keep.count(l) && !keep.count(target));
    final_label[l] = outside ? -1 : target;
  }
  // Codes: the label itself where it is a positive value below 2^31, else the next free code.
  std::map<std::int64_t, std::int64_t> code_of;
  std::set<std::int64_t> used;
  for (const auto& [l, target] : final_label)
    if (target >= 1 && target < (std::int64_t{1} << 31) && !code_of.count(target)) {
      code_of[target] = target;
      used.insert(target);
    }
  std::int64_t next = 1;
  for (const auto& [l, target] : final_label)
    if (target >= 0 && !code_of.count(target)) {
      while (used.count(next)) ++next;
      code_of[target] = next;
      used.insert(next);
    }
  if (code_of.empty())
    throw InvalidArgumentError(v.source + ": no label is left to mesh (the labels are " + label_list(present) +
                               "; the background is " + std::to_string(s.background) + ")");
  PreparedLabels out;
  const std::int64_t top = *used.rbegin();
  const VoxelType type = top <= 255 ? VoxelType::U8 : top <= 65535 ? VoxelType::U16 : VoxelType::U32;
  out.image = make_volume(v.dims, type);
  out.image.spacing = v.spacing;
  out.image.origin = v.origin;
  out.image.source = v.source;
  for (const auto& [target, code] : code_of) out.label_of[code] = target;
  std::map<std::int64_t, std::int64_t> value_code;
  for (const auto& [l, target] : final_label) value_code[l] = target < 0 ? 0 : code_of[target];
  const std::size_t n = v.voxel_count();
  if (v.type == VoxelType::U8 && type == VoxelType::U8) {
    std::array<std::uint8_t, 256> table{};
    for (const auto& [l, code] : value_code) table[static_cast<std::size_t>(l)] = static_cast<std::uint8_t>(code);
    for (std::size_t i = 0; i < n; ++i) out.image.bytes[i] = table[v.bytes[i]];
  } else {
    for (std::size_t i = 0; i < n; ++i)
      set_voxel(out.image, i, static_cast<double>(value_code[static_cast<std::int64_t>(v.at(i))]));
  }
  return out;
}

std::vector<LabelFidelity> label_fidelity(const Volume& labels, const Mesh& mesh, std::size_t* outside_probed) {
  if (!is_integer(labels.type)) throw InvalidArgumentError("label_fidelity needs an integer image");
  if (mesh.dimension != 3 || mesh.cell_dimension != 3) throw InvalidMeshError("label_fidelity needs tetrahedra in 3D");
  // The region of the cell holding each voxel centre (-1: none), the cells rasterised one by one
  // over their bounding boxes in voxel index space.
  const std::size_t n = labels.voxel_count();
  std::vector<std::int64_t> probe(n, -1);
  const auto& o = labels.origin;
  const auto& h = labels.spacing;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    std::array<std::array<double, 3>, 4> p;
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d)
        p[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] =
            mesh.points[3 * static_cast<std::size_t>(mesh.cells[4 * c + static_cast<std::size_t>(k)]) +
                        static_cast<std::size_t>(d)];
    // Barycentric coordinates: solve [p1-p0 p2-p0 p3-p0] l = x - p0.
    double m[3][3];
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < 3; ++k)
        m[d][k] = p[static_cast<std::size_t>(k + 1)][static_cast<std::size_t>(d)] - p[0][static_cast<std::size_t>(d)];
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!(std::abs(det) > 0)) continue;
    double inv[3][3];
    inv[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
    inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
    inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
    inv[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
    inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
    inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
    inv[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
    inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
    inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
    std::array<std::int64_t, 3> lo{}, hi{};
    for (std::size_t d = 0; d < 3; ++d) {
      double a = p[0][d], b = p[0][d];
      for (std::size_t k = 1; k < 4; ++k) {
        a = std::min(a, p[k][d]);
        b = std::max(b, p[k][d]);
      }
      lo[d] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((a - o[d]) / h[d])));
      hi[d] = std::min<std::int64_t>(labels.dims[d] - 1, static_cast<std::int64_t>(std::floor((b - o[d]) / h[d])));
    }
    const std::int64_t region = mesh.has_regions() ? mesh.regions[c] : 1;
    constexpr double kTolerance = -1e-12;
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
          const double x[3] = {o[0] + static_cast<double>(i) * h[0] - p[0][0],
                               o[1] + static_cast<double>(j) * h[1] - p[0][1],
                               o[2] + static_cast<double>(k) * h[2] - p[0][2]};
          const double l1 = inv[0][0] * x[0] + inv[0][1] * x[1] + inv[0][2] * x[2];
          const double l2 = inv[1][0] * x[0] + inv[1][1] * x[1] + inv[1][2] * x[2];
          const double l3 = inv[2][0] * x[0] + inv[2][1] * x[1] + inv[2][2] * x[2];
          if (l1 < kTolerance || l2 < kTolerance || l3 < kTolerance || 1 - l1 - l2 - l3 < kTolerance) continue;
          std::int64_t& slot = probe[labels.index(i, j, k)];
          if (slot < 0) slot = region;
        }
  }
  std::map<std::int64_t, LabelFidelity> by_label;
  std::map<std::int64_t, std::size_t> both;
  std::size_t outside = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const auto label = static_cast<std::int64_t>(labels.at(v));
    if (label != 0) ++by_label[label].voxels;
    if (probe[v] >= 0) {
      ++by_label[probe[v]].probed;
      if (probe[v] == label) ++both[label];
      if (label == 0) ++outside;
    }
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const std::int64_t region = mesh.has_regions() ? mesh.regions[c] : 1;
    by_label[region].mesh_volume += std::abs(cell_measure(mesh, c));
  }
  std::vector<LabelFidelity> out;
  for (auto& [label, f] : by_label) {
    f.label = label;
    f.voxel_volume = static_cast<double>(f.voxels) * labels.voxel_volume();
    f.relative_error = f.voxel_volume > 0 ? f.mesh_volume / f.voxel_volume - 1 : 0;
    const double sum = static_cast<double>(f.voxels + f.probed);
    f.dice = sum > 0 ? 2.0 * static_cast<double>(both[label]) / sum : 1.0;
    out.push_back(f);
  }
  if (outside_probed) *outside_probed = outside;
  return out;
}

VolumeMeshResult mesh_volume(const Volume& volume, const VolumeMeshParams& params, const engines::CancelFlag* cancel,
                             Progress* progress) {
  if (!volume.consistent()) throw InvalidArgumentError(volume.source + ": the voxels do not match the image's size");
  VolumeMeshResult result;
  VolumeMeshReport& report = result.report;
  report.method = std::string(method_name(params.method));
  auto t = Clock::now();
  if (progress) progress->stage("choosing the labels");
  // The image the engine meshes: coded labels, or the grey values themselves.
  PreparedLabels prepared;
  if (params.isovalue) {
    if (!std::isfinite(*params.isovalue)) throw InvalidArgumentError("the isovalue must be finite");
    prepared.image = volume;
    prepared.label_of[1] = 1;
  } else {
    prepared = prepare_labels(volume, params.labels);
  }
  report.stages.emplace_back("labels", seconds_since(t));
  engines::MeshRequest request;
  request.radius_edge = params.radius_edge;
  request.max_cells = params.max_cells;
  request.time_limit = params.time_limit;
  auto set = [&](const char* name, double value) {
    if (value > 0) request.engine_options[name] = value;
  };
  set("facet_angle", params.facet_angle);
  set("facet_size", params.facet_size);
  set("facet_distance", params.facet_distance);
  set("cell_size", params.cell_size);
  if (params.isovalue) request.engine_options["isovalue"] = *params.isovalue;
  request.engine_options["perturb"] = params.perturb ? 1 : 0;
  request.engine_options["exude"] = params.exude ? 1 : 0;
  for (const auto& [label, size] : params.label_cell_size) {
    std::int64_t code = -1;
    for (const auto& [c, l] : prepared.label_of)
      if (l == label) code = c;
    if (code < 0)
      throw InvalidArgumentError("a cell size for label " + std::to_string(label) + ", which is not meshed");
    request.engine_options["label_cell_size_" + std::to_string(code)] = size;
  }
  t = Clock::now();
  if (progress) progress->stage_of_unknown_length("meshing (CGAL Mesh_3)");
  const auto engine = engines::make_engine("cgal3d");
  engines::MeshResult meshed = engine->mesh_volume(prepared.image, request, cancel);
  report.stages.emplace_back("meshing", seconds_since(t));
  report.engine = meshed.report.engine;
  report.options = meshed.report.options;
  report.warnings = meshed.report.warnings;
  result.mesh = std::move(meshed.mesh);
  t = Clock::now();
  if (progress) progress->stage_of_unknown_length("measuring the fidelity");
  if (!params.isovalue) {
    report.labels = label_fidelity(prepared.image, result.mesh, &report.outside_probed);
  } else {
    // Grey images: the domain is the voxels above the isovalue (label 1).
    Volume inside = make_volume(volume.dims, VoxelType::U8);
    inside.spacing = volume.spacing;
    inside.origin = volume.origin;
    for (std::size_t i = 0; i < volume.voxel_count(); ++i) inside.bytes[i] = volume.at(i) > *params.isovalue ? 1 : 0;
    report.labels = label_fidelity(inside, result.mesh, &report.outside_probed);
  }
  report.stages.emplace_back("fidelity", seconds_since(t));
  // Codes back to labels: the regions and the report.
  for (Index& r : result.mesh.regions) {
    const auto it = prepared.label_of.find(r);
    if (it != prepared.label_of.end()) r = static_cast<Index>(it->second);
  }
  for (LabelFidelity& f : report.labels) {
    const auto it = prepared.label_of.find(f.label);
    if (it != prepared.label_of.end()) f.label = it->second;
  }
  report.vertices = result.mesh.vertex_count();
  report.cells = result.mesh.cell_count();
  return result;
}

}  // namespace amesh::volume
