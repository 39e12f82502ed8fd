#include "cli/image_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli/args.h"
#include "cli/json.h"
#include "core/numbers.h"
#include "core/image/image_report.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/image/error_driven.h"
#include "core/image/image_mesher.h"
#include "core/image/render.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"

namespace amesh::cli {

const char* const kImageHelp =
    "usage: amesh image IN -o OUT [--threshold PCT] [--ignore '#RRGGBB[AA]~TOL%']... [--auto-background]\n"
    "                  [--keep-transparent] [--thin K] [--mode fill|holes] [--min-angle DEG] [--max-area A]\n"
    "                  [--classes N] [--engine E] [--mask MASK.png] [--json]\n"
    "       amesh image IN -o OUT --strategy error (--vertices N | --psnr DB) [--colours auto|sampled|fitted] [same "
    "options]\n"
    "       amesh image IN --sweep FROM:TO:STEP [--csv] [same options]\n"
    "       amesh image IN --strategy error --sweep-vertices FROM:TO:xFACTOR|+STEP [--csv] [same options]\n"
    "  Meshes an image (any format OpenImageIO reads). Strategy threshold (default, the thesis' method):\n"
    "  vertices where the colour changes by more than PCT % of 256 in any RGBA channel (default 4), thinned K\n"
    "  times (default 0; the thesis used 3). Strategy error: greedy insertion of the worst-reproduced pixel up to\n"
    "  N vertices in all, or the fewest vertices whose mesh reaches DB dB PSNR, with least-squares vertex colours.\n"
    "  Both remesh with a 2D engine (--engine: cgal2d, the default, a constrained Delaunay triangulation of\n"
    "  the chosen vertices; gmsh2d keeps them and adds its own; netgen2d meshes the outlines only).\n"
    "  Coordinates are pixels, y up.\n"
    "  --ignore           a colour layer to ignore (repeatable); without AA only RGB is compared\n"
    "  --auto-background  ignore the border colour when the whole border has one colour\n"
    "  --keep-transparent do not ignore fully transparent pixels\n"
    "  --mode             fill (default): one mesh over the whole image; holes: leave ignored areas out\n"
    "  --min-angle, --max-area  quality bounds for the engine (square pixels)\n"
    "  --classes N        k-means colour classes of the triangles become region ids 1..N\n"
    "  --mask MASK.png    also writes the important vertices (white) as an image\n"
    "  --sweep            one report row per threshold, e.g. 4:10:2 (the thesis' Table 5.1); no -o needed\n"
    "  --sweep-vertices   one row per vertex budget, e.g. 1000:64000:x2 or 1000:5000:+1000 (rate-distortion)\n"
    "  --no-flips         error strategy: the engine's Delaunay triangulation of the chosen pixels instead of the\n"
    "                     greedy triangulation improved by data-dependent edge flips; under quality bounds the "
    "engine's\n"
    "                     quality mesh as it is, without moving its vertices and flipping edges within the bounds\n"
    "  --colours          vertex colours: sampled at the vertices or fitted by least squares (auto: sampled for\n"
    "                     threshold, fitted for error); the PSNR is that of the colours written\n"
    "  Writes the mesh (.vtu keeps the vertex and triangle colours) and prints the report.\n";

const char* const kRenderHelp =
    "usage: amesh render MESH -o OUT.png [--size N] [--edges] [--color-by auto|color|region|quality|solid]\n"
    "  Draws a 2D triangle mesh into an image, N pixels along its longer side (default 1024).\n"
    "  A 3D mesh (tetrahedra, or a surface) is drawn as its boundary, flat shaded, seen from an\n"
    "  oblique direction (--edges and --color-by apply to 2D meshes only).\n";

namespace {

const std::set<std::string> kImageFlags{"--auto-background", "--keep-transparent", "--json", "--csv", "--no-flips"};
const std::set<std::string> kImageValued{
    "-o",         "--threshold", "--ignore", "--thin",    "--mode",          "--min-angle",
    "--max-area", "--classes",   "--engine", "--mask",    "--sweep",         "--to",
    "--strategy", "--vertices",  "--psnr",   "--colours", "--sweep-vertices"};

image::ImageMeshParams parse_params(const Args& args) {
  image::ImageMeshParams p;
  if (auto t = args.value("--threshold")) {
    p.threshold_percent = args.real("--threshold", 4.0, -1e300, 1e300);
    if (!(p.threshold_percent >= 0 && p.threshold_percent <= 100))
      throw UsageError("--threshold must lie in 0..100 (percent), not " + *t);
  }
  for (const std::string& s : args.values("--ignore")) {
    try {
      p.layers.ignore.push_back(image::parse_ignore_layer(s));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(std::string("--ignore: ") + e.what());
    }
  }
  p.layers.auto_background = args.flag("--auto-background");
  p.layers.ignore_transparent = !args.flag("--keep-transparent");
  p.thinning_iterations = args.integer("--thin", 0, 0, 1000);
  if (auto m = args.value("--mode")) {
    try {
      p.remesh.mode = image::parse_fill_mode(*m);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  p.remesh.min_angle = args.real("--min-angle", 0.0, 0.0, 60.0);
  p.remesh.max_area = args.real("--max-area", 0.0, 0.0, 1e300);
  p.remesh.classes = args.integer("--classes", 0, 0, 256);
  p.remesh.engine = args.value("--engine").value_or("cgal2d");
  try {
    if (auto v = args.value("--strategy")) p.strategy = image::parse_strategy(*v);
    if (auto v = args.value("--colours")) p.remesh.colours = image::parse_vertex_colours(*v);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
  const bool threshold_options = args.value("--threshold") || args.value("--thin") || args.value("--sweep");
  const bool error_options = args.value("--vertices") || args.value("--psnr") || args.value("--sweep-vertices");
  if (p.strategy == image::Strategy::Threshold && error_options)
    throw UsageError("--vertices, --psnr and --sweep-vertices belong to --strategy error");
  if (p.strategy == image::Strategy::Error) {
    if (threshold_options) throw UsageError("--threshold, --thin and --sweep belong to --strategy threshold");
    const int given =
        (args.value("--vertices") ? 1 : 0) + (args.value("--psnr") ? 1 : 0) + (args.value("--sweep-vertices") ? 1 : 0);
    if (given != 1)
      throw UsageError("--strategy error needs exactly one of --vertices N, --psnr DB and --sweep-vertices");
    if (args.value("--vertices")) p.vertices = static_cast<std::size_t>(args.integer("--vertices", 0, 3, 2000000000));
    if (args.value("--psnr")) p.psnr_db = args.real("--psnr", 0.0, 1.0, 200.0);
    p.flips = !args.flag("--no-flips");
  } else if (args.flag("--no-flips")) {
    throw UsageError("--no-flips belongs to --strategy error");
  }
  return p;
}

// FROM:TO:xFACTOR or FROM:TO:+STEP (vertex budgets).
std::vector<std::size_t> vertex_budgets(const std::string& text) {
  long long from = 0, to = 0;
  double step = 0;
  char kind = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%lld:%lld:%c%lf%c", &from, &to, &kind, &step, &tail) != 4 ||
      (kind != 'x' && kind != '+') || from < 3 || to < from || (kind == 'x' && !(step > 1.0)) ||
      (kind == '+' && !(step >= 1.0)) || to > 2000000000)
    throw UsageError(
        "--sweep-vertices needs FROM:TO:xFACTOR (FACTOR > 1) or FROM:TO:+STEP with 3 <= FROM <= TO, not '" + text +
        "'");
  std::vector<std::size_t> out;
  for (double n = static_cast<double>(from); n <= static_cast<double>(to) + 1e-9 && out.size() < 10000;
       n = kind == 'x' ? n * step : n + step)
    out.push_back(static_cast<std::size_t>(std::llround(n)));
  return out;
}

using image::colour_text;

void print_report(std::ostream& out, const image::ImageMeshReport& r, double decode_seconds) {
  auto ms = [](double s) { return fixed(1000.0 * s, 1) + " ms"; };
  out << "  image      " << r.width << " x " << r.height << " = " << r.pixels << " pixels, " << r.kept_pixels
      << " kept (raw mesh: " << r.kept_pixels << " vertices, " << r.raw_triangles << " triangles)\n";
  if (r.background) out << "  background " << colour_text(*r.background) << " ignored (auto)\n";
  if (r.strategy == image::Strategy::Error) {
    if (r.quality_insertion) {
      out << "  strategy   error-driven, judged on the quality mesh, ";
      if (r.budget)
        out << "budget " << r.budget << " vertices with Steiner points";
      else
        out << "target " << fixed(r.psnr_target, 2) << " dB";
      out << " (" << r.search_meshes << " meshes made); " << r.greedy_initial << " pixels on the boundary, "
          << r.important_before - r.greedy_initial << " inserted\n";
    } else {
      out << "  strategy   error-driven (greedy insertion), ";
      if (r.budget)
        out << "budget " << r.budget << " vertices";
      else
        out << "target " << fixed(r.psnr_target, 2) << " dB (" << r.search_meshes << " meshes searched)";
      out << "; " << r.greedy_initial << " vertices on the boundary, " << r.important_before - r.greedy_initial
          << " inserted; greedy PSNR with sampled colours " << fixed(r.greedy_psnr, 2) << " dB\n";
    }
  } else {
    out << "  important  " << r.important_before << " vertices, " << r.important_after << " after thinning ("
        << r.boundary_vertices << " on the boundary)\n";
  }
  out << "  engine     " << r.engine.engine << ": " << r.input_points << " points, " << r.constraints
      << " boundary segments; " << r.engine.options << '\n';
  out << "  result     " << r.vertices << " vertices, " << r.triangles << " triangles";
  if (r.ignored_triangles)
    out << " (" << r.ignored_triangles << " of them fill ignored areas: flagged '" << kIgnoredAttribute
        << "', drawn as background)";
  out << ", " << r.steiner_points << " Steiner points; compression " << fixed(r.compression, 1)
      << " pixels per vertex\n";
  out << "  quality    min angle " << fixed(r.min_angle, 2) << " deg; shape min " << fixed(r.quality.min, 4)
      << " (cell " << r.quality.worst_cell << "), mean " << fixed(r.quality.mean, 4) << '\n';
  out << "  fidelity   PSNR "
      << (std::isfinite(r.fidelity.psnr_db) ? fixed(r.fidelity.psnr_db, 2) + " dB" : std::string("inf (exact)"))
      << " over " << r.fidelity.compared_pixels
      << (r.kept_pixels < r.pixels ? " kept pixels (of " + std::to_string(r.pixels) + ")" : std::string(" pixels"))
      << ", " << image::vertex_colours_name(r.colours) << " vertex colours";
  if (r.fidelity.uncovered_pixels) out << " (" << r.fidelity.uncovered_pixels << " kept pixels lie in no triangle)";
  out << '\n';
  out << "  time       decode " << ms(decode_seconds) << ", classify " << ms(r.times.classify)
      << (r.strategy == image::Strategy::Threshold ? ", importance " + ms(r.times.importance) : std::string())
      << (r.strategy == image::Strategy::Error ? ", insertion " + ms(r.times.importance)
                                               : ", thinning " + ms(r.times.thinning))
      << ", remesh " << ms(r.times.remesh) << " (engine " << ms(r.engine.seconds) << "), colour and fidelity "
      << ms(r.times.colour) << '\n';
  for (const auto& w : r.warnings) out << "  warning: " << w << '\n';
}

// --sweep-vertices: one row per vertex budget (rate-distortion).
void sweep_vertices_table(std::ostream& out, const std::string& path, image::ImagePipeline& pipeline,
                          image::ImageMeshParams params, const std::vector<std::size_t>& budgets, bool csv) {
  if (csv) {
    out << "vertices_budget,vertices,triangles,steiner_points,psnr_db,greedy_psnr_sampled_db,compression,seconds\n";
  } else {
    out << path << ": " << pipeline.image().width << " x " << pipeline.image().height << " pixels, error-driven, "
        << (params.remesh.colours == image::VertexColours::Sampled ? "sampled" : "fitted") << " vertex colours\n";
    out << "    budget  vertices  triangles  Steiner   PSNR dB  sampled dB  pixels/vertex   seconds\n";
  }
  // Budgets below the boundary's vertices (under quality bounds: its quality mesh's) become that
  // count (once): the smallest mesh there is.
  for (const std::size_t n : image::sweep_budgets(budgets, pipeline.smallest_budget(params))) {
    params.vertices = n;
    const auto start = std::chrono::steady_clock::now();
    const image::ImageMeshResult r = pipeline.run(params, nullptr, progress_line());
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& rep = r.report;
    char line[256];
    if (csv) {
      std::snprintf(line, sizeof line, "%zu,%zu,%zu,%zu,%.3f,%.3f,%.3f,%.4f\n", n, rep.vertices, rep.triangles,
                    rep.steiner_points, rep.fidelity.psnr_db, rep.greedy_psnr, rep.compression, took);
    } else {
      // (The greedy run's sampled PSNR does not exist under quality bounds: "-".)
      char sampled[16] = "         -";
      if (!std::isnan(rep.greedy_psnr)) std::snprintf(sampled, sizeof sampled, "%10.2f", rep.greedy_psnr);
      std::snprintf(line, sizeof line, "  %8zu  %8zu  %9zu  %7zu  %8.2f  %s  %13.1f  %8.3f\n", n, rep.vertices,
                    rep.triangles, rep.steiner_points, rep.fidelity.psnr_db, sampled, rep.compression, took);
    }
    out << line;
    if (image::sweep_exhausted(rep, n)) break;
  }
}

// --sweep: one row per threshold (the thesis' Table 5.1).
void sweep_thresholds_table(std::ostream& out, const std::string& path, image::ImagePipeline& pipeline,
                            image::ImageMeshParams params, const std::string& sweep, bool csv) {
  double from = 0, to = 0, step = 0;
  char tail = 0;
  if (std::sscanf(sweep.c_str(), "%lf:%lf:%lf%c", &from, &to, &step, &tail) != 3 || !(step > 0) || !(from <= to) ||
      from < 0 || to > 100)
    throw UsageError("--sweep needs FROM:TO:STEP with 0 <= FROM <= TO <= 100 and STEP > 0, not '" + sweep + "'");
  constexpr double kMaxRows = 1000;  // (a mesh per row)
  if ((to - from) / step + 1 > kMaxRows)
    throw UsageError("--sweep " + sweep + " makes " + number_text(std::floor((to - from) / step) + 1) +
                     " rows, at most 1000 (a larger STEP)");
  if (csv) {
    out << "threshold,pixels,kept_pixels,important_before,important_after,vertices,triangles,steiner_points,psnr_db,"
           "compression,seconds\n";
  } else {
    out << path << ": " << pipeline.image().width << " x " << pipeline.image().height << " pixels\n";
    out << "  threshold  important  thinned  vertices  triangles  Steiner   PSNR dB  pixels/vertex\n";
  }
  for (int k = 0;; ++k) {
    const double t = from + k * step;
    if (t > to + 1e-9) break;
    params.threshold_percent = t;
    const image::ImageMeshResult r = pipeline.run(params, nullptr, progress_line());
    const auto& rep = r.report;
    char line[256];
    if (csv) {
      std::snprintf(line, sizeof line, "%g,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.3f,%.3f,%.4f\n", t, rep.pixels,
                    rep.kept_pixels, rep.important_before, rep.important_after, rep.vertices, rep.triangles,
                    rep.steiner_points, rep.fidelity.psnr_db, rep.compression, rep.times.after_decoding());
    } else {
      std::snprintf(line, sizeof line, "  %8g %%  %9zu  %7zu  %8zu  %9zu  %7zu  %8.2f  %13.1f\n", t,
                    rep.important_before, rep.important_after, rep.vertices, rep.triangles, rep.steiner_points,
                    rep.fidelity.psnr_db, rep.compression);
    }
    out << line;
  }
}

// One mesh: written, its mask, the report (JSON or text).
void mesh_once(std::ostream& out, const Args& args, const std::string& path, const std::string& output,
               image::ImagePipeline& pipeline, const image::ImageMeshParams& params, double decode) {
  const image::ImageMeshResult result = pipeline.run(params, nullptr, progress_line());
  io::write_mesh(result.mesh, output, format_option(args, "--to"));
  if (auto mask = args.value("--mask")) {
    const auto& m = pipeline.last_mask();
    std::vector<std::uint8_t> bytes(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) bytes[i] = m[i] ? 255 : 0;
    io::write_image(*mask, pipeline.image().width, pipeline.image().height, 1, bytes);
  }
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("output").value(output);
    if (params.strategy == image::Strategy::Threshold)
      j.key("threshold").value(params.threshold_percent).key("thinning").value(params.thinning_iterations);
    j.key("mode").value(std::string(image::fill_mode_name(params.remesh.mode)));
    j.key("decode_seconds").value(decode);
    j.members(image::report_node(result.report));
    j.end_object();
    out << j.str() << '\n';
    return;
  }
  out << path << " -> " << output << " (";
  if (params.strategy == image::Strategy::Threshold)
    out << "threshold " << params.threshold_percent << " %, thinning " << params.thinning_iterations;
  else if (params.vertices)
    out << "error-driven, " << params.vertices << " vertices";
  else
    out << "error-driven, " << params.psnr_db << " dB";
  out << ", mode " << image::fill_mode_name(params.remesh.mode) << ")\n";
  print_report(out, result.report, decode);
}

}  // namespace

int run_image(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, kImageFlags, kImageValued);
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  image::ImageMeshParams params = parse_params(args);
  const auto output = args.value("-o");
  refuse_overwrites({{"IN", path}}, given_files(args, {"-o", "--mask"}));
  const auto sweep = args.value("--sweep");
  const auto sweep_vertices = args.value("--sweep-vertices");
  if (!output && !sweep && !sweep_vertices) throw UsageError("missing -o OUT");
  if ((sweep || sweep_vertices) && output) throw UsageError("a sweep prints a table and writes no mesh; leave out -o");
  const std::vector<std::size_t> budgets =
      sweep_vertices ? vertex_budgets(*sweep_vertices) : std::vector<std::size_t>{};
  const auto decode_start = std::chrono::steady_clock::now();
  image::ImagePipeline pipeline(io::read_image(path));
  const double decode = std::chrono::duration<double>(std::chrono::steady_clock::now() - decode_start).count();
  if (sweep_vertices)
    sweep_vertices_table(out, path, pipeline, params, budgets, args.flag("--csv"));
  else if (sweep)
    sweep_thresholds_table(out, path, pipeline, params, *sweep, args.flag("--csv"));
  else
    mesh_once(out, args, path, *output, pipeline, params, decode);
  return 0;
}

int run_render(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--edges"}, {"-o", "--size", "--color-by", "--format"});
  args.require_positional(1, "MESH");
  const auto output = args.value("-o");
  if (!output) throw UsageError("missing -o OUT.png");
  refuse_overwrites({{"MESH", args.positional()[0]}}, {{"-o", *output}});
  image::RenderOptions options;
  options.size = args.integer("--size", 1024, 16, 16384);
  options.edges = args.flag("--edges");
  if (auto c = args.value("--color-by")) {
    try {
      options.colouring = image::parse_colouring(*c);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  const Mesh mesh = io::read_mesh(args.positional()[0], format_option(args, "--format"), progress_line());
  image::Image picture;
  if (mesh.dimension == 3 && (mesh.cell_dimension == 2 || mesh.cell_dimension == 3)) {
    if (options.edges || args.value("--color-by"))
      throw UsageError("--edges and --color-by apply to 2D meshes; this one is 3D");
    image::SceneLayer layer;
    layer.mesh = &mesh;
    image::SceneOptions scene;
    scene.size = options.size;
    picture = image::render_scene({layer}, scene);
  } else {
    picture = image::render_mesh(mesh, options);
  }
  io::write_image(*output, picture);
  out << args.positional()[0] << " -> " << *output << " (" << picture.width << " x " << picture.height << " pixels)\n";
  return 0;
}

}  // namespace amesh::cli
