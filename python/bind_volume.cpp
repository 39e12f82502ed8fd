// 3D images: read_volume / volume_info (dimensions, spacing, labels) and mesh_volume (a file, a
// folder of slices, or a numpy array (z, y, x) with its spacing) -> (mesh, report).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/io/volume_io.h"
#include "core/volume/volume.h"
#include "core/volume/volume_mesher.h"
#include "python/bindings.h"

namespace amesh::python {
namespace {

// An array indexed [z][y][x] (numpy's C order of a stack of slices) as a volume.
volume::Volume volume_from_array(const py::array& array, const std::array<double, 3>& spacing,
                                 const std::array<double, 3>& origin) {
  if (array.ndim() != 3) throw InvalidArgumentError("volume: expected an array of shape (z, y, x)");
  volume::VoxelType type;
  if (py::isinstance<py::array_t<std::uint8_t>>(array))
    type = volume::VoxelType::U8;
  else if (py::isinstance<py::array_t<std::int8_t>>(array))
    type = volume::VoxelType::I8;
  else if (py::isinstance<py::array_t<std::uint16_t>>(array))
    type = volume::VoxelType::U16;
  else if (py::isinstance<py::array_t<std::int16_t>>(array))
    type = volume::VoxelType::I16;
  else if (py::isinstance<py::array_t<std::uint32_t>>(array))
    type = volume::VoxelType::U32;
  else if (py::isinstance<py::array_t<std::int32_t>>(array))
    type = volume::VoxelType::I32;
  else if (py::isinstance<py::array_t<float>>(array))
    type = volume::VoxelType::F32;
  else if (py::isinstance<py::array_t<double>>(array))
    type = volume::VoxelType::F64;
  else
    throw InvalidArgumentError("volume: dtype must be an 8-, 16- or 32-bit integer, float32 or float64");
  volume::Volume v = volume::make_volume({array.shape(2), array.shape(1), array.shape(0)}, type);
  v.source = "array";
  for (const double s : spacing)
    if (!(std::isfinite(s) && s > 0)) throw InvalidArgumentError("volume: spacing must be positive");
  for (const double o : origin)
    if (!std::isfinite(o)) throw InvalidArgumentError("volume: origin must be finite");
  v.spacing = spacing;
  v.origin = origin;
  const py::array contiguous = py::array::ensure(array, py::array::c_style);
  std::memcpy(v.bytes.data(), contiguous.data(), v.bytes.size());
  return v;
}

volume::Volume volume_of(const py::object& source, const std::optional<std::array<double, 3>>& spacing,
                         const std::array<double, 3>& origin, std::optional<std::int64_t> frame) {
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fsdecode")(source));
    io::VolumeReadOptions options;
    options.spacing = spacing;
    options.frame = frame;
    py::gil_scoped_release release;
    return io::read_volume(path, options);
  }
  return volume_from_array(source.cast<py::array>(), spacing.value_or(std::array<double, 3>{1, 1, 1}), origin);
}

py::dict report_dict(const volume::VolumeMeshReport& r) {
  py::dict d;
  d["method"] = r.method;
  d["engine"] = r.engine;
  d["options"] = r.options;
  d["refinement"] = r.refinement;
  d["vertices"] = r.vertices;
  d["cells"] = r.cells;
  py::list labels;
  for (const auto& f : r.labels) {
    py::dict l;
    l["label"] = f.label;
    l["voxels"] = f.voxels;
    l["voxel_volume"] = f.voxel_volume;
    l["mesh_volume"] = f.mesh_volume;
    l["relative_error"] = f.relative_error;
    l["dice"] = f.dice;
    labels.append(l);
  }
  d["labels"] = labels;
  d["outside_voxels_in_mesh"] = r.outside_probed;
  d["interface_distance"] =
      py::dict(py::arg("max_voxels") = r.interface.max, py::arg("mean_voxels") = r.interface.mean,
               py::arg("faces") = r.interface.faces, py::arg("beyond_radius") = r.interface.beyond_radius);
  py::dict seconds;
  for (const auto& [name, s] : r.stages) seconds[py::str(name)] = s;
  d["seconds"] = seconds;
  d["warnings"] = r.warnings;
  if (r.thesis) {
    py::dict t;
    t["threshold"] = r.thesis->threshold;
    t["tolerance"] = r.thesis->tolerance;
    t["important_voxels"] = r.thesis->important;
    t["boundary_voxels"] = r.thesis->boundary;
    t["kept_voxels"] = r.thesis->kept;
    t["thinning_rounds"] = r.thesis->thinning;
    t["dropped_cells"] = r.thesis->dropped_cells;
    if (r.thesis->psnr) {
      t["psnr"] = *r.thesis->psnr;
      t["psnr_voxels"] = r.thesis->psnr_voxels;
    }
    d["thesis"] = t;
  }
  return d;
}

}  // namespace

// The voxels as a numpy array (z, y, x) of their own type (a copy).
py::array to_array(const volume::Volume& v) {
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(v.dims[2]), static_cast<py::ssize_t>(v.dims[1]),
                                       static_cast<py::ssize_t>(v.dims[0])};
  auto make = [&](auto tag) -> py::array {
    using T = decltype(tag);
    py::array_t<T> a(shape);
    std::memcpy(a.mutable_data(), v.bytes.data(), v.bytes.size());
    return a;
  };
  switch (v.type) {
    case volume::VoxelType::U8:
      return make(std::uint8_t{});
    case volume::VoxelType::I8:
      return make(std::int8_t{});
    case volume::VoxelType::U16:
      return make(std::uint16_t{});
    case volume::VoxelType::I16:
      return make(std::int16_t{});
    case volume::VoxelType::U32:
      return make(std::uint32_t{});
    case volume::VoxelType::I32:
      return make(std::int32_t{});
    case volume::VoxelType::F32:
      return make(float{});
    case volume::VoxelType::F64:
      return make(double{});
  }
  return make(std::uint8_t{});
}

void bind_volume(py::module_& m) {
  m.def(
      "read_volume",
      [](const py::object& path, std::optional<std::array<double, 3>> spacing, std::optional<std::int64_t> frame) {
        const volume::Volume v = volume_of(path, spacing, {0, 0, 0}, frame);
        return py::make_tuple(to_array(v), py::dict(py::arg("spacing") = v.spacing, py::arg("origin") = v.origin,
                                                    py::arg("direction") = v.direction));
      },
      py::arg("path"), py::arg("spacing") = py::none(), py::arg("frame") = py::none(),
      R"(A 3D image file (as volume_info reads) as (array (z, y, x) of the file's type, {"spacing": (x, y, z),
"origin": (x, y, z), "direction": the 3x3 matrix row by row, whose columns are the axes' world
directions}). mesh_volume places its meshes in that world frame.)");
  m.def(
      "volume_info",
      [](const py::object& source, std::optional<std::array<double, 3>> spacing, std::optional<std::int64_t> frame) {
        const volume::Volume v = volume_of(source, spacing, {0, 0, 0}, frame);
        const volume::VolumeSummary s = volume::summarize(v);
        py::dict d;
        d["dims"] = s.dims;
        d["spacing"] = s.spacing;
        d["origin"] = s.origin;
        d["direction"] = s.direction;
        d["voxel_type"] = std::string(volume::voxel_type_name(s.type));
        d["min"] = s.min;
        d["max"] = s.max;
        py::list labels;
        for (const auto& l : s.labels) {
          py::dict e;
          e["label"] = l.label;
          e["voxels"] = l.voxels;
          e["volume"] = l.volume;
          labels.append(e);
        }
        d["labels"] = labels;
        return d;
      },
      py::arg("volume"), py::arg("spacing") = py::none(), py::arg("frame") = py::none(),
      R"(Dimensions (x, y, z), spacing, origin, voxel type, value range and, for integer images,
every label with its voxel count and volume, of a 3D image file (.inr[.gz], .nii[.gz], .mha, .mhd,
.nrrd, .nhdr, a folder of slices) or an array (z, y, x).)");
  m.def(
      "volume_fidelity",
      [](const py::object& source, const Mesh& mesh, std::optional<std::array<double, 3>> spacing,
         std::array<double, 3> origin) {
        const volume::Volume v = volume_of(source, spacing, origin, std::nullopt);
        std::vector<volume::LabelFidelity> labels;
        std::size_t outside = 0;
        {
          py::gil_scoped_release release;
          if (v.axis_aligned()) {
            labels = volume::label_fidelity(v, mesh, &outside);
          } else {  // a mesh in the file's world frame: measured in the axes' frame
            Mesh in_axes = mesh;
            volume::to_axis_frame(v, in_axes);
            labels = volume::label_fidelity(v, in_axes, &outside);
          }
        }
        volume::VolumeMeshReport r;
        r.labels = std::move(labels);
        r.outside_probed = outside;
        py::dict d = report_dict(r);
        return py::dict(py::arg("labels") = d["labels"], py::arg("outside_voxels_in_mesh") = outside);
      },
      py::arg("volume"), py::arg("mesh"), py::arg("spacing") = py::none(),
      py::arg("origin") = std::array<double, 3>{0, 0, 0},
      R"(The fidelity of any tetrahedral mesh whose regions are the labels of an integer 3D image (a
file or an array (z, y, x)): per label the voxels' volume, the mesh's, the relative error and the
Dice overlap with the mesh probed at every voxel centre (what mesh_volume reports).)");
  m.def(
      "mesh_volume",
      [](const py::object& source, std::optional<std::array<double, 3>> spacing, std::array<double, 3> origin,
         std::optional<std::int64_t> frame, const std::string& method, std::vector<std::int64_t> labels,
         std::vector<std::int64_t> ignore, std::vector<std::pair<std::int64_t, std::int64_t>> merge,
         std::int64_t background, std::optional<double> isovalue, double facet_angle, double facet_size,
         double facet_distance, double radius_edge, double cell_size, std::map<std::int64_t, double> label_cell_size,
         std::optional<bool> perturb, std::optional<bool> exude, double time_limit, std::optional<double> min_dihedral,
         std::vector<std::pair<double, double>> ranges, double threshold, int thinning, bool grey) {
        volume::VolumeMeshParams p;
        p.method = volume::method_from_name(method);
        const volume::Volume v = volume_of(source, spacing, origin, frame);
        p.threshold = threshold;  // mesh_volume checks the thesis method's options
        p.thinning = thinning;
        p.grey = grey;
        p.labels.keep = std::move(labels);
        p.labels.ignore = std::move(ignore);
        p.labels.merge = std::move(merge);
        p.labels.background = background;
        p.isovalue = isovalue;
        p.ranges = std::move(ranges);
        auto check = [](double x, double lo, double hi, const char* what) {
          if (!(x >= lo && x <= hi))
            throw InvalidArgumentError(std::string(what) + " must be between " + std::to_string(lo) + " and " +
                                       std::to_string(hi));
        };
        check(facet_angle, 1e-6, 30, "facet_angle");
        check(facet_size, 0, 1e300, "facet_size");
        check(facet_distance, 0, 1e300, "facet_distance");
        check(radius_edge, 1, 1e9, "radius_edge");
        check(cell_size, 0, 1e300, "cell_size");
        check(time_limit, 0, 1e9, "time_limit");
        if (min_dihedral) check(*min_dihedral, 0, 40, "min_dihedral");
        p.min_dihedral = min_dihedral;
        p.facet_angle = facet_angle;
        p.facet_size = facet_size;
        p.facet_distance = facet_distance;
        p.radius_edge = radius_edge;
        p.cell_size = cell_size;
        p.label_cell_size = std::move(label_cell_size);
        p.perturb = perturb;
        p.exude = exude;
        p.time_limit = time_limit;
        volume::VolumeMeshResult result;
        {
          py::gil_scoped_release release;
          result = volume::mesh_volume(v, p);
        }
        return std::make_pair(share(std::move(result.mesh)), report_dict(result.report));
      },
      py::arg("volume"), py::arg("spacing") = py::none(), py::arg("origin") = std::array<double, 3>{0, 0, 0},
      py::arg("frame") = py::none(), py::arg("method") = "cgal", py::arg("labels") = std::vector<std::int64_t>{},
      py::arg("ignore") = std::vector<std::int64_t>{},
      py::arg("merge") = std::vector<std::pair<std::int64_t, std::int64_t>>{}, py::arg("background") = 0,
      py::arg("isovalue") = py::none(), py::arg("facet_angle") = 30.0, py::arg("facet_size") = 0.0,
      py::arg("facet_distance") = 0.0, py::arg("radius_edge") = 3.0, py::arg("cell_size") = 0.0,
      py::arg("label_cell_size") = std::map<std::int64_t, double>{}, py::arg("perturb") = py::none(),
      py::arg("exude") = py::none(), py::arg("time_limit") = 0.0, py::arg("min_dihedral") = py::none(),
      py::arg("ranges") = std::vector<std::pair<double, double>>{}, py::arg("threshold") = 4.0, py::arg("thinning") = 0,
      py::arg("grey") = false,
      R"(Meshes a 3D image (a file as volume_info reads, or an array (z, y, x) with spacing (x, y, z)
and origin) into tetrahedra whose regions are the labels: method "cgal" (CGAL Mesh_3 on the
labelled image) or "thesis" (the voxels at label changes, or for grey values with a face neighbour
differing by more than threshold percent, thinned `thinning` rounds, a Delaunay tetrahedralisation
of their centres, each cell the label at its centroid; grey=True reads an integer image's values
as grey values; the report's "thesis" entry has the counts and, for grey values, the PSNR) or
"conforming" (the voxel faces between labels as the interfaces, TetGen inside: exact volumes and
Dice, many cells). For cgal: with isovalue=V a grey image, the domain where the value is above V; with
ranges=[(lo, hi), ...] the values in each range as labels 1, 2, ...). labels keeps
only these, ignore meshes labels as background, merge=[(a, b)] makes a part of b; the criteria are
in the image's units (0: the defaults of 8, 2 and 10 voxels). Returns (mesh, report): per label the
voxels' volume, the mesh's, the relative error and the Dice overlap at the voxel centres; the
seconds of each stage. min_dihedral=D (default 20 after cgal, none after thesis and conforming; 0: none) then refines the mesh (boundary and
interfaces kept) to that minimum dihedral angle, with Mesh_3's perturb and exude off unless asked for
(on without a target, as in CGAL's examples).)");
}

}  // namespace amesh::python
