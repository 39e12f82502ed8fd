#include "core/volume/volume_mesher.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/numbers.h"
#include "core/parallel.h"
#include "core/refine/refine.h"
#include "core/volume/conforming_method.h"
#include "core/volume/thesis_method.h"
#include "core/volume/voxel_raster.h"

#include <sstream>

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
    case VolumeMethod::Thesis:
      return "thesis";
    case VolumeMethod::Conforming:
      return "conforming";
  }
  return "?";
}

VolumeMethod method_from_name(std::string_view name) {
  if (name == "cgal") return VolumeMethod::Cgal;
  if (name == "thesis") return VolumeMethod::Thesis;
  if (name == "conforming") return VolumeMethod::Conforming;
  throw InvalidArgumentError("method \"" + std::string(name) +
                             "\": the methods are cgal (CGAL Mesh_3 on the labelled image), thesis (important "
                             "voxels, thinning, Delaunay) and conforming (the voxel faces between labels, TetGen)");
}

double default_min_dihedral(VolumeMethod method) { return method == VolumeMethod::Cgal ? 20.0 : 0.0; }

namespace {
constexpr double kConformingDihedral = 10.0;  // TetGen's dihedral bound in the conforming method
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
  for (const auto& [target, code] : code_of) out.label_of[code] = target;
  // Every value its own code (the common case: no selection, background 0): the image as it is.
  bool identity = v.type == type;
  for (const auto& [l, target] : final_label)
    identity = identity && ((target < 0 && l == 0) || (target >= 0 && code_of[target] == l));
  if (identity) {
    out.image = v;
    return out;
  }
  out.image = make_volume(v.dims, type);
  out.image.spacing = v.spacing;
  out.image.origin = v.origin;
  out.image.source = v.source;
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

Volume label_ranges(const Volume& v, const std::vector<std::pair<double, double>>& ranges) {
  if (ranges.empty()) throw InvalidArgumentError("no value range given");
  if (ranges.size() > 65535) throw InvalidArgumentError("more than 65535 value ranges");
  for (const auto& [lo, hi] : ranges)
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi))
      throw InvalidArgumentError("the value range " + number_text(lo) + ":" + number_text(hi) +
                                 " is not LOW:HIGH with LOW <= HIGH");
  Volume out = make_volume(v.dims, ranges.size() <= 255 ? VoxelType::U8 : VoxelType::U16);
  out.spacing = v.spacing;
  out.origin = v.origin;
  out.source = v.source;
  parallel_for_chunks(v.voxel_count(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const double x = v.at(i);
      for (std::size_t r = 0; r < ranges.size(); ++r)
        if (x >= ranges[r].first && x <= ranges[r].second) {
          set_voxel(out, i, static_cast<double>(r + 1));
          break;
        }
    }
  });
  return out;
}

std::vector<LabelFidelity> label_fidelity(const Volume& labels, const Mesh& mesh, std::size_t* outside_probed) {
  if (!is_integer(labels.type)) throw InvalidArgumentError("label_fidelity needs an integer image");
  if (mesh.dimension != 3 || mesh.cell_dimension != 3) throw InvalidMeshError("label_fidelity needs tetrahedra in 3D");
  const std::size_t n = labels.voxel_count();
  const std::vector<detail::RasterCell> cells = detail::raster_cells(labels, mesh);
  // The largest label (of the image and of the mesh's regions): the size of the dense counters,
  // and whether a byte per voxel holds the probe.
  std::int64_t top = 0;
  double lowest = 0;
  if (labels.type == VoxelType::U8) {
    top = 255;
  } else {
    const VolumeSummary summary = summarize(labels);
    lowest = summary.min;
    top = static_cast<std::int64_t>(summary.max);
  }
  for (std::size_t c = 0; c < mesh.cell_count() && mesh.has_regions(); ++c) {
    top = std::max<std::int64_t>(top, mesh.regions[c]);
    lowest = std::min<double>(lowest, static_cast<double>(mesh.regions[c]));
  }
  if (lowest < 0 || top > (1 << 24))
    throw InvalidArgumentError("label_fidelity: labels must lie in 0.." + std::to_string(1 << 24));
  const auto size = static_cast<std::size_t>(top) + 1;
  struct Counts {
    std::vector<std::size_t> voxels, probed, both;
    std::size_t outside = 0;
  };
  std::mutex merge;
  Counts total{std::vector<std::size_t>(size), std::vector<std::size_t>(size), std::vector<std::size_t>(size), 0};
  // The probe: the region of the cell holding each voxel centre (`none`: no cell; the first cell
  // in order where a centre lies on a shared face), rasterised in slabs of z that run in parallel;
  // then the counts.
  auto run = [&](auto tag) {
    using P = decltype(tag);
    const P none = std::numeric_limits<P>::max();
    std::vector<P> probe(n, none);
    detail::scan_cells(labels, cells, [&](std::size_t c, std::size_t v, double, double, double) {
      P& slot = probe[v];
      if (slot == none) slot = static_cast<P>(mesh.has_regions() ? mesh.regions[c] : 1);
    });
    parallel_for_chunks(
        n,
        [&](std::size_t begin, std::size_t end) {
          Counts mine{std::vector<std::size_t>(size), std::vector<std::size_t>(size), std::vector<std::size_t>(size),
                      0};
          const bool bytes = labels.type == VoxelType::U8;
          for (std::size_t v = begin; v < end; ++v) {
            const auto label =
                bytes ? static_cast<std::size_t>(labels.bytes[v]) : static_cast<std::size_t>(labels.at(v));
            ++mine.voxels[label];
            const P p = probe[v];
            if (p != none) {
              ++mine.probed[static_cast<std::size_t>(p)];
              if (static_cast<std::size_t>(p) == label) ++mine.both[label];
              if (label == 0) ++mine.outside;
            }
          }
          std::lock_guard<std::mutex> lock(merge);
          for (std::size_t k = 0; k < size; ++k) {
            total.voxels[k] += mine.voxels[k];
            total.probed[k] += mine.probed[k];
            total.both[k] += mine.both[k];
          }
          total.outside += mine.outside;
        },
        1 << 22);
  };
  if (top < 255)
    run(std::uint8_t{});
  else
    run(std::int32_t{});
  std::vector<double> mesh_volume(size, 0.0);
  std::vector<char> in_mesh(size, 0);
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const auto region = static_cast<std::size_t>(mesh.has_regions() ? mesh.regions[c] : 1);
    mesh_volume[region] += std::abs(cell_measure(mesh, c));
    in_mesh[region] = 1;
  }
  std::vector<LabelFidelity> out;
  for (std::size_t label = 1; label < size; ++label) {
    if (!total.voxels[label] && !in_mesh[label] && !total.probed[label]) continue;
    LabelFidelity f;
    f.label = static_cast<std::int64_t>(label);
    f.voxels = total.voxels[label];
    f.probed = total.probed[label];
    f.voxel_volume = static_cast<double>(f.voxels) * labels.voxel_volume();
    f.mesh_volume = mesh_volume[label];
    f.relative_error = f.voxel_volume > 0 ? f.mesh_volume / f.voxel_volume - 1 : 0;
    const double sum = static_cast<double>(f.voxels + f.probed);
    f.dice = sum > 0 ? 2.0 * static_cast<double>(total.both[label]) / sum : 1.0;
    out.push_back(f);
  }
  if (outside_probed) *outside_probed = total.outside;
  return out;
}

VolumeMeshResult mesh_volume(const Volume& volume, const VolumeMeshParams& params, const engines::CancelFlag* cancel,
                             Progress* progress) {
  if (!volume.consistent()) throw InvalidArgumentError(volume.source + ": the voxels do not match the image's size");
  VolumeMeshResult result;
  VolumeMeshReport& report = result.report;
  report.method = std::string(method_name(params.method));
  auto t = Clock::now();
  const bool thesis = params.method == VolumeMethod::Thesis;
  const double min_dihedral = params.min_dihedral.value_or(default_min_dihedral(params.method));
  // The bar's share of each stage: labels 5 %, the method up to 75 % (90 % without a
  // refinement), the refinement to 90 %, the fidelity the rest. Engines that report nothing
  // while they run (Mesh_3, TetGen) show a busy bar in their stage.
  Progress root = progress ? *progress : Progress(Progress::Listener{}, cancel);
  const double method_end = min_dihedral > 0 ? 0.75 : 0.9;
  root.part(0, 1).stage("choosing the labels");
  // Grey values: a float image, or an integer image declared grey, unless ranges make labels.
  const bool grey = params.ranges.empty() && (params.grey || !is_integer(volume.type));
  // The image the engine meshes: coded labels, or the grey values themselves (cgal with an
  // isovalue); `domain`: the voxels meshed as region 1 of a grey image (above the isovalue, or all).
  PreparedLabels prepared;
  Volume domain;
  if (!params.ranges.empty() && params.isovalue) throw InvalidArgumentError("an isovalue or value ranges, not both");
  if (params.isovalue && !std::isfinite(*params.isovalue)) throw InvalidArgumentError("the isovalue must be finite");
  if (grey || params.isovalue) {
    if (!params.isovalue && params.method == VolumeMethod::Cgal)
      throw InvalidArgumentError(volume.source +
                                 ": the cgal method meshes a grey image where it is above an isovalue: "
                                 "give one (or value ranges)");
    domain = make_volume(volume.dims, VoxelType::U8);
    domain.spacing = volume.spacing;
    domain.origin = volume.origin;
    domain.source = volume.source;
    const double iso = params.isovalue.value_or(-HUGE_VAL);
    parallel_for_chunks(volume.voxel_count(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) domain.bytes[i] = volume.at(i) > iso ? 1 : 0;
    });
    prepared.image = params.method == VolumeMethod::Cgal ? volume : domain;
    prepared.label_of[1] = 1;
  } else if (!params.ranges.empty()) {
    prepared = prepare_labels(label_ranges(volume, params.ranges), params.labels);
  } else {
    prepared = prepare_labels(volume, params.labels);
  }
  report.stages.emplace_back("labels", seconds_since(t));
  if (thesis) {
    if (!(params.threshold >= 0 && params.threshold <= 100))
      throw InvalidArgumentError("threshold " + number_text(params.threshold) + " % is outside 0..100 %");
    if (params.thinning < 0) throw InvalidArgumentError("thinning rounds must be >= 0");
    const bool contrast_by_value = grey || params.isovalue.has_value();
    ThesisInput input{&prepared.image, contrast_by_value ? &volume : nullptr,
                      contrast_by_value ? grey_tolerance(volume, params.threshold) : 0.0};
    Progress part = root.part(0.05, method_end);
    ThesisMesh made = thesis_mesh(input, params.thinning, params.max_cells, params.time_limit, cancel, &part);
    report.stages.insert(report.stages.end(), made.stages.begin(), made.stages.end());
    ThesisStats stats;
    stats.threshold = params.threshold;
    stats.tolerance = input.tolerance;
    stats.important = made.important;
    stats.boundary = made.boundary;
    stats.kept = made.kept;
    stats.thinning = made.thinning;
    stats.dropped_cells = made.dropped_cells;
    if (input.grey) {
      stats.psnr = made.psnr;
      stats.psnr_voxels = made.psnr_voxels;
    }
    report.thesis = stats;
    report.engine = "tetgen";
    std::ostringstream what;
    what.precision(4);
    what << "important voxels " << (input.grey ? "by a contrast above " : "at label changes");
    if (input.grey) what << input.tolerance;
    what << ", " << params.thinning << " thinning rounds, Delaunay";
    report.options = what.str();
    result.mesh = std::move(made.mesh);
  } else if (params.method == VolumeMethod::Conforming) {
    // TetGen's bounds: radius-edge 2 (or the request's, if tighter) and 10 degrees. On liver.inr.gz
    // 18 degrees took 99 s and 3.8 M cells where 10 take 33 s and 1.5 M; the refinement reaches 20
    // with the interfaces kept (136 s there) when min_dihedral asks for it.
    Progress part = root.part(0.05, method_end);
    ConformingMesh made = conforming_mesh(prepared.image, std::min(params.radius_edge, 2.0), kConformingDihedral,
                                          params.max_cells, params.time_limit, cancel, &part);
    report.stages.insert(report.stages.end(), made.stages.begin(), made.stages.end());
    report.engine = "tetgen";
    report.options = std::to_string(made.interface_squares) + " interface squares, TetGen " + made.options;
    report.warnings = made.warnings;
    result.mesh = std::move(made.mesh);
  } else {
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
    const bool optimise = !(min_dihedral > 0);
    request.engine_options["perturb"] = params.perturb.value_or(optimise) ? 1 : 0;
    request.engine_options["exude"] = params.exude.value_or(optimise) ? 1 : 0;
    for (const auto& [label, size] : params.label_cell_size) {
      std::int64_t code = -1;
      for (const auto& [c, l] : prepared.label_of)
        if (l == label) code = c;
      if (code < 0)
        throw InvalidArgumentError("a cell size for label " + std::to_string(label) + ", which is not meshed");
      request.engine_options["label_cell_size_" + std::to_string(code)] = size;
    }
    t = Clock::now();
    Progress part = root.stage("meshing (CGAL Mesh_3)", 0.05, method_end);
    part.stage_of_unknown_length("meshing (CGAL Mesh_3)");
    const auto engine = engines::make_engine("cgal3d");
    engines::MeshResult meshed = engine->mesh_volume(prepared.image, request, cancel);
    report.stages.emplace_back("meshing", seconds_since(t));
    report.engine = meshed.report.engine;
    report.options = meshed.report.options;
    report.warnings = meshed.report.warnings;
    result.mesh = std::move(meshed.mesh);
  }
  if (min_dihedral > 0) {
    t = Clock::now();
    Progress part = root.stage("refining to a minimum dihedral angle of " + number_text(min_dihedral), method_end, 0.9);
    refine::RefineParams rp;
    rp.target.measure = QualityMeasure::MinAngle;
    rp.target.threshold = min_dihedral;
    rp.boundary = refine::BoundaryPolicy::Keep;  // the hull and every label interface stay
    rp.time_limit = params.time_limit;
    rp.publish = false;
    refine::RefineResult refined = refine::refine(result.mesh, rp, &part, "the image's mesh");
    std::ostringstream what;
    what << "min dihedral " << number_text(min_dihedral)
         << " with the interfaces kept: " << (refined.target_met ? "met" : "not met (" + refined.reason + ")") << " in "
         << refined.history.size() - 1 << " iterations";
    report.refinement = what.str();
    for (const std::string& w : refined.warnings) report.warnings.push_back("refinement: " + w);
    result.mesh = std::move(refined.mesh);
    report.stages.emplace_back("refinement", seconds_since(t));
  }
  t = Clock::now();
  Progress measuring = root.stage("measuring the fidelity", 0.9, 1.0);
  // Grey images: against the voxels meshed (above the isovalue, or all: label 1).
  const Volume& against = domain.voxel_count() ? domain : prepared.image;
  report.labels = label_fidelity(against, result.mesh, &report.outside_probed);
  measuring.set(0.5);
  check_cancel(cancel);
  report.interface = interface_distance(against, result.mesh);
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
  // Measured in the axes' frame; the file's rotation, if any, last (volumes and angles stay).
  place_in_world(volume, result.mesh);
  report.vertices = result.mesh.vertex_count();
  report.cells = result.mesh.cell_count();
  return result;
}

}  // namespace amesh::volume
