#include "cli/volume_commands.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "cli/json.h"
#include "cli/report.h"
#include "cli/args.h"
#include "core/errors.h"
#include "core/numbers.h"
#include "core/volume/volume.h"
#include "core/volume/volume_mesher.h"
#include "cli/progress_line.h"
#include "core/evaluation.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "core/numbers.h"

namespace amesh::cli {
namespace {

std::string thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

// Six significant digits: what a reader compares (the JSON keeps every digit).
std::string sig(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

}  // namespace

namespace {

std::int64_t label_value(const std::string& text, const std::string& option) {
  try {
    return parse_whole(text, option);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
}

// "A:B" as two labels.
std::pair<std::int64_t, std::int64_t> label_pair(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError(option + " " + text + ": LABEL:VALUE expected");
  return {label_value(text.substr(0, colon), option), label_value(text.substr(colon + 1), option)};
}

volume::VolumeMeshParams volume_params(const Args& args) {
  volume::VolumeMeshParams p;
  if (const auto m = args.value("--method")) {
    try {
      p.method = volume::method_from_name(*m);
    } catch (const InvalidArgumentError& e) {
      throw UsageError("--method " + std::string(e.what()).substr(std::string("method ").size()));
    }
  }
  if (p.method != volume::VolumeMethod::Thesis)
    for (const char* o : {"--threshold", "--thin"})
      if (args.value(o)) throw UsageError(std::string(o) + " is an option of --method thesis");
  if (p.method != volume::VolumeMethod::Cgal) {
    for (const char* o : {"--facet-angle", "--facet-size", "--facet-distance", "--cell-size", "--label-cell-size"})
      if (args.value(o)) throw UsageError(std::string(o) + " is one of Mesh_3's criteria (--method cgal)");
    for (const char* o : {"--perturb", "--no-perturb", "--exude", "--no-exude"})
      if (args.flag(o)) throw UsageError(std::string(o) + " is one of Mesh_3's optimisers (--method cgal)");
  }
  p.threshold = args.real("--threshold", 4.0, 0, 100);
  p.thinning = args.integer("--thin", 0, 0, 1000);
  p.grey = args.flag("--grey");
  for (const std::string& list : args.values("--labels")) {
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) p.labels.keep.push_back(label_value(item, "--labels"));
  }
  for (const std::string& l : args.values("--ignore-label"))
    p.labels.ignore.push_back(label_value(l, "--ignore-label"));
  for (const std::string& m : args.values("--merge")) p.labels.merge.push_back(label_pair(m, "--merge"));
  if (const auto b = args.value("--background")) p.labels.background = label_value(*b, "--background");
  if (args.value("--isovalue")) p.isovalue = args.real("--isovalue", 0, -1e300, 1e300);
  for (const std::string& r : args.values("--range")) {
    const auto colon = r.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("");
      std::size_t used = 0;
      const double lo = std::stod(r.substr(0, colon), &used);
      if (used != colon) throw std::invalid_argument("");
      const double hi = std::stod(r.substr(colon + 1), &used);
      if (used != r.size() - colon - 1) throw std::invalid_argument("");
      p.ranges.emplace_back(lo, hi);
    } catch (const std::exception&) {
      throw UsageError("--range " + r + ": LOW:HIGH expected (two numbers)");
    }
    if (!(std::isfinite(p.ranges.back().first) && std::isfinite(p.ranges.back().second) &&
          p.ranges.back().first <= p.ranges.back().second))
      throw UsageError("--range " + r + ": LOW must not be above HIGH, both finite");
  }
  p.facet_angle = args.real("--facet-angle", 30, 1e-6, 30);
  p.facet_size = args.real("--facet-size", 0, 0, 1e300);
  p.facet_distance = args.real("--facet-distance", 0, 0, 1e300);
  p.radius_edge = args.real("--radius-edge", 3, 1, 1e9);
  p.cell_size = args.real("--cell-size", 0, 0, 1e300);
  for (const std::string& s : args.values("--label-cell-size")) {
    const auto colon = s.find(':');
    if (colon == std::string::npos) throw UsageError("--label-cell-size " + s + ": LABEL:SIZE expected");
    double size = 0;
    try {
      size = std::stod(s.substr(colon + 1));
    } catch (const std::exception&) {
      throw UsageError("--label-cell-size " + s + ": the size is not a number");
    }
    if (!(size > 0 && size < 1e300)) throw UsageError("--label-cell-size " + s + ": the size must be positive");
    p.label_cell_size[label_value(s.substr(0, colon), "--label-cell-size")] = size;
  }
  p.time_limit = args.real("--time-limit", 0, 0, 1e9);
  if (args.value("--min-dihedral")) p.min_dihedral = args.real("--min-dihedral", 0, 0, 40);
  if (args.flag("--no-perturb")) p.perturb = false;
  if (args.flag("--no-exude")) p.exude = false;
  if (args.flag("--perturb")) p.perturb = true;
  if (args.flag("--exude")) p.exude = true;
  p.max_cells =
      static_cast<std::size_t>(args.whole("--max-cells", static_cast<std::int64_t>(p.max_cells), 1, 2'000'000'000));
  return p;
}

}  // namespace

const char* const kVolumeHelp =
    "usage: amesh volume IN -o OUT [--method cgal|thesis|conforming] [--labels L,...] [--ignore-label L]... [--merge "
    "A:B]...\n"
    "                    [--background L] [--isovalue V | --range LOW:HIGH...] [--facet-angle DEG]\n"
    "                    [--facet-size S] [--facet-distance D] [--radius-edge R] [--cell-size S]\n"
    "                    [--label-cell-size L:S]... [--min-dihedral DEG] [--[no-]perturb] [--[no-]exude]\n"
    "                    [--spacing X[,Y,Z]] [--frame N] [--time-limit SEC] [--max-cells N] [--to FORMAT] [--json]\n"
    "  Meshes a 3D image (.inr, .inr.gz, .nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr, or a folder of slices) into\n"
    "  tetrahedra, each cell in one label (its region id). Lengths are in the image's units (its spacing).\n"
    "  --method cgal        CGAL Mesh_3 on the labelled image (the default)\n"
    "  --method thesis      the thesis' method in 3D: the voxels at a label change (or, for grey values, with a\n"
    "                       face neighbour differing by more than --threshold PCT, default 4, of 256 for 8-bit\n"
    "                       images, of the value range otherwise), --thin N rounds of symmetric thinning\n"
    "                       (default 0), a Delaunay tetrahedralisation of their centres and the box's corners,\n"
    "                       each cell the label at its centroid; grey images report the PSNR of the values\n"
    "  --method conforming  the voxel faces between labels (and to the outside) as the interfaces, exactly, then\n"
    "                       TetGen inside (radius-edge 2, dihedral angles >= 10 degrees); each cell the label of\n"
    "                       its centroid's voxel: volumes and Dice exact, many cells (a face per voxel face)\n"
    "  --grey               the values of an integer image are grey values, not labels (thesis: one region,\n"
    "                       the whole image or the part above --isovalue; float images always are)\n"
    "  --labels L,...       mesh only these labels; --ignore-label L: mesh L as background (repeatable)\n"
    "  --merge A:B          label A becomes part of B (repeatable); --background L: the outside (default 0)\n"
    "  --isovalue V         a grey image: the domain is where the value is above V\n"
    "  --range LOW:HIGH     values in [LOW, HIGH] as label 1, the next --range as label 2, ... (repeatable)\n"
    "  --facet-angle, --facet-size, --facet-distance, --radius-edge, --cell-size: Mesh_3's criteria\n"
    "                       (defaults 30 degrees, 8, 2 and 10 voxels, 3); --label-cell-size L:S per label\n"
    "  --min-dihedral DEG   then refine (amesh refine, boundary and interfaces kept) to this minimum dihedral\n"
    "                       angle (default 20 after cgal, none after thesis and conforming; 0: none); Mesh_3's own "
    "sliver optimisers "
    "are then off unless\n"
    "                       --perturb / --exude (without a target they are on, as in CGAL's examples)\n"
    "  --no-perturb, --no-exude  skip Mesh_3's sliver optimisers (each stops after 30 s)\n"
    "  Prints per label the voxels' volume, the mesh's, their relative error and the Dice overlap of\n"
    "  the label image with the mesh probed at every voxel centre; the quality and the time of each stage.\n";

int run_volume(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--json", "--no-perturb", "--no-exude", "--perturb", "--exude", "--grey"},
                  {"-o",
                   "--method",
                   "--labels",
                   "--ignore-label",
                   "--merge",
                   "--background",
                   "--isovalue",
                   "--facet-angle",
                   "--facet-size",
                   "--facet-distance",
                   "--radius-edge",
                   "--cell-size",
                   "--label-cell-size",
                   "--spacing",
                   "--frame",
                   "--time-limit",
                   "--max-cells",
                   "--to",
                   "--min-dihedral",
                   "--range",
                   "--threshold",
                   "--thin"});
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  const auto output = args.value("-o");
  if (!output) throw UsageError("missing -o OUT");
  refuse_overwrites({{"IN", path}}, given_files(args, {"-o"}));
  const auto to = format_option(args, "--to");
  const volume::VolumeMeshParams params = volume_params(args);
  const io::VolumeReadOptions read_options = volume_options(args);
  const auto start = std::chrono::steady_clock::now();
  Progress* progress = progress_line();
  if (progress) progress->stage_of_unknown_length("reading " + path);
  const volume::Volume image = io::read_volume(path, read_options);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  volume::VolumeMeshResult result = volume::mesh_volume(image, params, nullptr, progress);
  auto t = std::chrono::steady_clock::now();
  if (progress) progress->stage_of_unknown_length("evaluating the quality");
  const CellEvaluation e = evaluate_cells(result.mesh);
  HistogramOptions h;
  h.cell_dimension = 3;
  const QualitySummary shape = quality_summary(e.shape, QualityMeasure::Shape, h);
  const QualitySummary min_dihedral = quality_summary(e.min_angle, QualityMeasure::MinAngle, h);
  const QualitySummary max_dihedral = quality_summary(e.max_angle, QualityMeasure::MaxAngle, h);
  const double quality_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  t = std::chrono::steady_clock::now();
  if (progress) progress->stage_of_unknown_length("writing " + *output);
  io::write_mesh(result.mesh, *output, to);
  const double write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  end_progress_line();
  const volume::VolumeMeshReport& r = result.report;
  std::vector<std::pair<std::string, double>> stages{{"read", read_seconds}};
  stages.insert(stages.end(), r.stages.begin(), r.stages.end());
  stages.emplace_back("quality", quality_seconds);
  stages.emplace_back("write", write_seconds);
  double total = 0;
  for (const auto& [name, s] : stages) total += s;
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("output").value(*output).key("method").value(r.method);
    j.key("engine").value(r.engine).key("options").value(r.options).key("refinement").value(r.refinement);
    j.key("vertices")
        .value(static_cast<unsigned long long>(r.vertices))
        .key("cells")
        .value(static_cast<unsigned long long>(r.cells));
    j.key("min_dihedral")
        .value(min_dihedral.min)
        .key("max_dihedral")
        .value(max_dihedral.max)
        .key("min_shape")
        .value(shape.min);
    j.key("labels").begin_array();
    for (const auto& f : r.labels)
      j.begin_object()
          .key("label")
          .value(static_cast<long long>(f.label))
          .key("voxels")
          .value(static_cast<unsigned long long>(f.voxels))
          .key("voxel_volume")
          .value(f.voxel_volume)
          .key("mesh_volume")
          .value(f.mesh_volume)
          .key("relative_error")
          .value(f.relative_error)
          .key("dice")
          .value(f.dice)
          .end_object();
    j.end_array().key("outside_voxels_in_mesh").value(static_cast<unsigned long long>(r.outside_probed));
    j.key("interface_distance")
        .begin_object()
        .key("max_voxels")
        .value(r.interface.max)
        .key("mean_voxels")
        .value(r.interface.mean)
        .key("faces")
        .value(static_cast<unsigned long long>(r.interface.faces))
        .key("beyond_radius")
        .value(static_cast<unsigned long long>(r.interface.beyond_radius))
        .end_object();
    if (r.thesis) {
      const volume::ThesisStats& th = *r.thesis;
      j.key("thesis")
          .begin_object()
          .key("threshold")
          .value(th.threshold)
          .key("tolerance")
          .value(th.tolerance)
          .key("important_voxels")
          .value(static_cast<unsigned long long>(th.important))
          .key("boundary_voxels")
          .value(static_cast<unsigned long long>(th.boundary))
          .key("kept_voxels")
          .value(static_cast<unsigned long long>(th.kept))
          .key("thinning_rounds")
          .value(th.thinning)
          .key("dropped_cells")
          .value(static_cast<unsigned long long>(th.dropped_cells));
      if (th.psnr)
        j.key("psnr").value(*th.psnr).key("psnr_voxels").value(static_cast<unsigned long long>(th.psnr_voxels));
      j.end_object();
    }
    j.key("seconds").begin_object();
    for (const auto& [name, s] : stages) j.key(name).value(s);
    j.key("total").value(total).end_object();
    j.key("warnings").begin_array();
    for (const auto& w : r.warnings) j.value(w);
    j.end_array().end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << path << " -> " << *output << ": " << r.cells << " tetrahedra, " << r.vertices << " vertices (" << r.method
      << ": " << r.options << ")\n";
  if (r.thesis) {
    const volume::ThesisStats& th = *r.thesis;
    out << "  important voxels " << thousands(th.important) << " + " << thousands(th.boundary) << " on the boundary, "
        << thousands(th.kept) << " kept after " << th.thinning << " thinning rounds; " << thousands(th.dropped_cells)
        << " cells outside dropped\n";
    if (th.psnr)
      out << "  PSNR " << fixed(*th.psnr, 2) << " dB over " << thousands(th.psnr_voxels)
          << " voxels (values interpolated linearly)\n";
  }
  if (!r.refinement.empty()) out << "  refinement: " << r.refinement << '\n';
  out << "  dihedral angles " << fixed(min_dihedral.min, 2) << " .. " << fixed(max_dihedral.max, 2)
      << " deg, min shape " << fixed(shape.min, 3) << '\n';
  out << "  label      voxels   voxel volume    mesh volume   error     Dice\n";
  for (const auto& f : r.labels) {
    std::ostringstream line;
    line << "  " << std::left << std::setw(7) << f.label << std::right << std::setw(10) << f.voxels << std::setw(15)
         << sig(f.voxel_volume) << std::setw(15) << sig(f.mesh_volume) << std::setw(8)
         << fixed(100 * f.relative_error, 2) << " %" << std::setw(8) << fixed(f.dice, 4);
    out << line.str() << '\n';
  }
  if (r.outside_probed) out << "  " << r.outside_probed << " background voxel centres lie inside cells\n";
  out << "  interfaces: " << r.interface.faces << " faces, distance to the voxel boundary max "
      << fixed(r.interface.max, 2) << (r.interface.beyond_radius ? "+" : "") << " voxels, mean "
      << fixed(r.interface.mean, 2) << " (at " << sig(r.interface.max_at[0]) << ", " << sig(r.interface.max_at[1])
      << ", " << sig(r.interface.max_at[2]) << ")\n";
  out << "  seconds:";
  for (const auto& [name, s] : stages) out << ' ' << name << ' ' << fixed(s, 2);
  out << " (total " << fixed(total, 2) << ")\n";
  for (const auto& w : r.warnings) out << "  warning: " << w << '\n';
  return 0;
}

io::VolumeReadOptions volume_options(const Args& args) {
  io::VolumeReadOptions o;
  if (const auto s = args.value("--spacing")) {
    std::vector<double> parts;
    std::stringstream in(*s);
    for (std::string item; std::getline(in, item, ',');) {
      try {
        std::size_t used = 0;
        const double x = std::stod(item, &used);
        if (used != item.size()) throw std::invalid_argument("");
        parts.push_back(x);
      } catch (const std::exception&) {
        throw UsageError("--spacing " + *s + ": \"" + item + "\" is not a number");
      }
    }
    if (parts.size() != 1 && parts.size() != 3) throw UsageError("--spacing takes one number or three (X,Y,Z)");
    for (const double x : parts)
      if (!(std::isfinite(x) && x > 0 && x < 1e300)) throw UsageError("--spacing " + *s + ": sizes must be positive");
    o.spacing = parts.size() == 1 ? std::array<double, 3>{parts[0], parts[0], parts[0]}
                                  : std::array<double, 3>{parts[0], parts[1], parts[2]};
  }
  if (args.value("--frame")) o.frame = args.integer("--frame", 0, 0, 1'000'000'000);
  return o;
}

int print_volume_info(std::ostream& out, const std::string& path, const io::VolumeReadOptions& options, bool json) {
  const volume::Volume v = io::read_volume(path, options);
  const volume::VolumeSummary s = volume::summarize(v);
  const std::string format = io::volume_format(path);
  if (json) {
    Json j;
    j.begin_object().key("file").value(path).key("kind").value("volume").key("format").value(format);
    j.key("dims").begin_array();
    for (const auto d : s.dims) j.value(static_cast<long long>(d));
    j.end_array().key("spacing").begin_array();
    for (const double x : s.spacing) j.value(x);
    j.end_array().key("origin").begin_array();
    for (const double x : s.origin) j.value(x);
    j.end_array().key("direction").begin_array();
    for (const double x : s.direction) j.value(x);
    j.end_array();
    j.key("voxel_type").value(std::string(volume::voxel_type_name(s.type)));
    j.key("voxels").value(static_cast<unsigned long long>(v.voxel_count()));
    j.key("min").value(s.min).key("max").value(s.max);
    j.key("non_finite").value(static_cast<unsigned long long>(s.non_finite));
    if (volume::is_integer(s.type)) {
      j.key("labels").begin_array();
      for (const auto& l : s.labels)
        j.begin_object()
            .key("label")
            .value(static_cast<long long>(l.label))
            .key("voxels")
            .value(static_cast<unsigned long long>(l.voxels))
            .key("volume")
            .value(l.volume)
            .end_object();
      j.end_array().key("labels_truncated").value(s.labels_truncated);
    }
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << path << ": 3D image (" << format << "), " << s.dims[0] << " x " << s.dims[1] << " x " << s.dims[2]
      << " voxels of " << volume::voxel_type_name(s.type) << '\n';
  out << "  spacing   " << sig(s.spacing[0]) << " " << sig(s.spacing[1]) << " " << sig(s.spacing[2]) << '\n';
  out << "  origin    " << sig(s.origin[0]) << " " << sig(s.origin[1]) << " " << sig(s.origin[2]) << '\n';
  if (!v.axis_aligned()) {
    // The axes' world directions (columns of the matrix), where the file turns the grid.
    out << "  axes     ";
    for (std::size_t a = 0; a < 3; ++a)
      out << " "
          << "xyz"[a] << " (" << sig(s.direction[a]) << ", " << sig(s.direction[3 + a]) << ", "
          << sig(s.direction[6 + a]) << ")";
    out << "; meshes are placed in this frame\n";
  }
  out << "  extent    " << sig(s.spacing[0] * static_cast<double>(s.dims[0])) << " x "
      << sig(s.spacing[1] * static_cast<double>(s.dims[1])) << " x "
      << sig(s.spacing[2] * static_cast<double>(s.dims[2])) << " (voxel volume " << sig(v.voxel_volume()) << ")\n";
  out << "  values    " << sig(s.min) << " .. " << sig(s.max);
  if (s.non_finite) out << " (" << s.non_finite << " voxels NaN or infinite)";
  out << '\n';
  if (volume::is_integer(s.type)) {
    out << "  labels    " << s.labels.size() << (s.labels_truncated ? "+ (only the first are listed)" : "") << '\n';
    for (const auto& l : s.labels)
      out << "    " << l.label << ": " << thousands(l.voxels) << " voxels, volume " << sig(l.volume) << " ("
          << fixed(100.0 * static_cast<double>(l.voxels) / static_cast<double>(v.voxel_count()), 2) << " %)\n";
  }
  return 0;
}

}  // namespace amesh::cli
