// 3D images to tetrahedral meshes (issue 29): the labels chosen (kept, ignored, merged, the
// background), a method behind one interface (today: cgal, CGAL Mesh_3 on the labelled image, in
// the worker), every cell's region its label, and the fidelity of the result per label: the
// voxels' volume against the mesh's, and the Dice overlap of the label image with the mesh probed
// at every voxel centre.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/engines/mesher.h"
#include "core/mesh.h"
#include "core/progress.h"
#include "core/volume/interface_distance.h"
#include "core/volume/volume.h"

namespace amesh::volume {

struct LabelSelection {
  std::vector<std::int64_t> keep;                            // empty: every label but the ignored
  std::vector<std::int64_t> ignore;                          // meshed as background
  std::vector<std::pair<std::int64_t, std::int64_t>> merge;  // (label, into): one region
  std::int64_t background = 0;                               // the outside
};

// The image an engine meshes: the chosen labels coded (the background and ignored labels 0,
// merged labels their target's code), in the smallest unsigned type that holds the codes;
// `label_of` maps a code back to its label (the region id of the mesh).
struct PreparedLabels {
  Volume image;
  std::map<std::int64_t, std::int64_t> label_of;
};
// Throws InvalidArgumentError for a selection that names labels the image lacks or keeps none.
PreparedLabels prepare_labels(const Volume& volume, const LabelSelection& selection);
// The label image of value ranges: voxel = 1 + the index of the first range [lo, hi] holding its
// value, 0 in none. Throws InvalidArgumentError for an empty or inverted range, or none at all.
Volume label_ranges(const Volume& volume, const std::vector<std::pair<double, double>>& ranges);

// cgal: CGAL Mesh_3 on the labelled image (in the worker); thesis: the thesis' method in 3D
// (core/volume/thesis_method.h: important voxels, thinning, Delaunay of the kept voxel centres).
// conforming: the voxel faces between labels as the interfaces, TetGen inside
// (core/volume/conforming_method.h).
enum class VolumeMethod { Cgal, Thesis, Conforming };
std::string_view method_name(VolumeMethod method);
// The method of a name ("cgal", "thesis", "conforming"); InvalidArgumentError naming the methods otherwise.
VolumeMethod method_from_name(std::string_view name);
// The refinement target a method gets unless one is given: 20 degrees after cgal (its slivers go
// in 0.3 s with the interfaces kept), none after thesis (its cells stand on the voxel grid, and
// its boundary, kept, bounds what a refinement can reach) and after conforming (TetGen's own bound,
// 10 degrees, is met; 20 costs minutes on a CT segmentation's million cells).
double default_min_dihedral(VolumeMethod method);

struct VolumeMeshParams {
  VolumeMethod method = VolumeMethod::Cgal;
  LabelSelection labels;
  std::optional<double> isovalue;  // grey images: the domain is where the value is above it
  // Grey images (or any): value ranges [lo, hi] as labels 1, 2, ... (the first range holding a
  // value wins; values in none are outside), then meshed like a label image.
  std::vector<std::pair<double, double>> ranges;
  // CGAL's criteria (0: the engine's default, in voxels).
  double facet_angle = 30, facet_size = 0, facet_distance = 0, radius_edge = 3, cell_size = 0;
  std::map<std::int64_t, double> label_cell_size;  // per label (original ids)
  // After Mesh_3: the project's refinement (core/refine, the boundary and the label interfaces
  // kept) to this minimum dihedral angle, degrees; 0: none. With a target Mesh_3's own sliver
  // optimisers are off unless asked for: the refinement removes the slivers faster and further
  // (liver.inr.gz: 20 degrees in 0.3 s, where perturb and exude take 1 s to reach 12.4).
  std::optional<double> min_dihedral;  // unset: default_min_dihedral(method)
  std::optional<bool> perturb, exude;  // Mesh_3's optimisers (each up to 30 s); default: on without min_dihedral
  // The thesis method: the contrast threshold (percent, grey_tolerance's scale) and the rounds of
  // thinning; `grey`: an integer image's values are grey values, not labels (float images always
  // are): the whole image is meshed (or the part above the isovalue), one region.
  double threshold = 4.0;
  int thinning = 0;
  bool grey = false;
  double time_limit = 0;  // seconds for the whole engine call (0: none)
  std::size_t max_cells = engines::MeshRequest::kDefaultMaxCells;
};

struct LabelFidelity {
  std::int64_t label = 0;
  std::size_t voxels = 0;     // of the label in the (selected) image
  double voxel_volume = 0;    // voxels * voxel volume
  double mesh_volume = 0;     // of the cells of this region
  double relative_error = 0;  // mesh_volume / voxel_volume - 1
  std::size_t probed = 0;     // voxel centres inside cells of this region
  double dice = 0;            // 2 |image ∩ mesh| / (|image| + |mesh|) over voxel centres
};

// What the thesis method did (the counts before thinning, what thinning left).
struct ThesisStats {
  double threshold = 0;                     // percent
  double tolerance = 0;                     // in the image's values (grey images)
  std::size_t important = 0, boundary = 0;  // voxels
  std::size_t kept = 0;                     // voxels after thinning
  int thinning = 0;                         // rounds that removed something
  std::size_t dropped_cells = 0;            // Delaunay cells outside the meshed voxels
  std::optional<double> psnr;               // grey images: dB of the interpolated values
  std::size_t psnr_voxels = 0;
};

struct VolumeMeshReport {
  std::string method, engine, options;
  std::string refinement;  // what the refinement to min_dihedral did (empty: none asked)
  std::size_t vertices = 0, cells = 0;
  std::vector<LabelFidelity> labels;
  std::size_t outside_probed = 0;                      // voxel centres of the background inside some cell
  InterfaceDistance interface;                         // the mesh's interfaces against the image's (in voxels)
  std::vector<std::pair<std::string, double>> stages;  // seconds per stage
  std::vector<std::string> warnings;
  std::optional<ThesisStats> thesis;  // the thesis method's figures
};

struct VolumeMeshResult {
  Mesh mesh;  // tetrahedra, regions = labels
  VolumeMeshReport report;
};

// Per label: the volumes and Dice of `mesh` (regions = the image's values) against `labels`
// (integer image; value 0 outside). Uses all cores.
std::vector<LabelFidelity> label_fidelity(const Volume& labels, const Mesh& mesh,
                                          std::size_t* outside_probed = nullptr);

VolumeMeshResult mesh_volume(const Volume& volume, const VolumeMeshParams& params,
                             const engines::CancelFlag* cancel = nullptr, Progress* progress = nullptr);

}  // namespace amesh::volume
