#include "cli/image_commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli/args.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/image/image_mesher.h"
#include "core/image/render.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"

namespace amesh::cli {

const char* const kImageHelp =
    "usage: amesh image IN -o OUT [--threshold PCT] [--ignore '#RRGGBB[AA]~TOL%']... [--auto-background]\n"
    "                  [--keep-transparent] [--thin K] [--mode fill|holes] [--min-angle DEG] [--max-area A]\n"
    "                  [--classes N] [--engine E] [--mask MASK.png] [--json]\n"
    "       amesh image IN --sweep FROM:TO:STEP [--csv] [same options]\n"
    "  Meshes an image (any format OpenImageIO reads): vertices where the colour changes by more than\n"
    "  PCT % of 256 in any RGBA channel (default 4), thinned K times (default 0; the thesis used 3), remeshed by a\n"
    "  constrained Delaunay engine (default cgal2d). Coordinates are pixels, y up.\n"
    "  --ignore           a colour layer to ignore (repeatable); without AA only RGB is compared\n"
    "  --auto-background  ignore the border colour when the whole border has one colour\n"
    "  --keep-transparent do not ignore fully transparent pixels\n"
    "  --mode             fill (default): one mesh over the whole image; holes: leave ignored areas out\n"
    "  --min-angle, --max-area  quality bounds for the engine (square pixels)\n"
    "  --classes N        k-means colour classes of the triangles become region ids 1..N\n"
    "  --mask MASK.png    also writes the important vertices (white) as an image\n"
    "  --sweep            one report row per threshold, e.g. 4:10:2 (the thesis' Table 5.1); no -o needed\n"
    "  Writes the mesh (.vtu keeps the vertex and triangle colours) and prints the report.\n";

const char* const kRenderHelp =
    "usage: amesh render MESH -o OUT.png [--size N] [--edges] [--color-by auto|color|region|quality|solid]\n"
    "  Draws a 2D triangle mesh into an image, N pixels along its longer side (default 1024).\n"
    "  A 3D mesh (tetrahedra, or a surface) is drawn as its boundary, flat shaded, seen from an\n"
    "  oblique direction (--edges and --color-by apply to 2D meshes only).\n";

namespace {

const std::set<std::string> kImageFlags{"--auto-background", "--keep-transparent", "--json", "--csv"};
const std::set<std::string> kImageValued{"-o", "--threshold", "--ignore", "--thin", "--mode", "--min-angle", "--max-area",
                                         "--classes", "--engine", "--mask", "--sweep", "--to"};

image::ImageMeshParams parse_params(const Args& args) {
  image::ImageMeshParams p;
  if (auto t = args.value("--threshold")) {
    p.threshold_percent = args.real("--threshold", 4.0, -1e300, 1e300);
    if (!(p.threshold_percent >= 0 && p.threshold_percent <= 100)) throw UsageError("--threshold must lie in 0..100 (percent), not " + *t);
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
      throw UsageError(e.what());
    }
  }
  p.remesh.min_angle = args.real("--min-angle", 0.0, 0.0, 60.0);
  p.remesh.max_area = args.real("--max-area", 0.0, 0.0, 1e300);
  p.remesh.classes = args.integer("--classes", 0, 0, 256);
  p.remesh.engine = args.value("--engine").value_or("cgal2d");
  return p;
}

std::string colour_text(const image::Rgba& c) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X%02X", static_cast<int>(std::lround(c[0])), static_cast<int>(std::lround(c[1])),
                static_cast<int>(std::lround(c[2])), static_cast<int>(std::lround(c[3])));
  return buffer;
}

void report_json(Json& j, const image::ImageMeshReport& r) {
  using ull = unsigned long long;
  j.key("width").value(r.width).key("height").value(r.height).key("pixels").value(static_cast<ull>(r.pixels));
  j.key("kept_pixels").value(static_cast<ull>(r.kept_pixels)).key("raw_vertices").value(static_cast<ull>(r.kept_pixels));
  j.key("raw_triangles").value(static_cast<ull>(r.raw_triangles)).key("boundary_vertices").value(static_cast<ull>(r.boundary_vertices));
  j.key("important_before_thinning").value(static_cast<ull>(r.important_before));
  j.key("important_after_thinning").value(static_cast<ull>(r.important_after));
  j.key("engine_points").value(static_cast<ull>(r.input_points)).key("constraints").value(static_cast<ull>(r.constraints));
  j.key("vertices").value(static_cast<ull>(r.vertices)).key("triangles").value(static_cast<ull>(r.triangles));
  j.key("steiner_points").value(static_cast<ull>(r.steiner_points));
  j.key("min_angle").value(r.min_angle).key("shape_min").value(r.quality.min).key("shape_mean").value(r.quality.mean);
  j.key("worst_cell").value(static_cast<ull>(r.quality.worst_cell));
  j.key("psnr_db").value(r.fidelity.psnr_db).key("compared_pixels").value(static_cast<ull>(r.fidelity.compared_pixels));
  j.key("uncovered_pixels").value(static_cast<ull>(r.fidelity.uncovered_pixels));
  j.key("compression").value(r.compression);
  if (r.background) j.key("auto_background").value(colour_text(*r.background));
  j.key("engine").value(r.engine.engine).key("engine_options").value(r.engine.options);
  j.key("seconds").begin_object();
  j.key("classify").value(r.times.classify).key("importance").value(r.times.importance).key("thinning").value(r.times.thinning);
  j.key("remesh").value(r.times.remesh).key("engine").value(r.engine.seconds).key("colour_and_fidelity").value(r.times.colour);
  j.end_object();
  j.key("warnings").begin_array();
  for (const auto& w : r.warnings) j.value(w);
  j.end_array();
}

void print_report(std::ostream& out, const image::ImageMeshReport& r, double decode_seconds) {
  auto ms = [](double s) { return fixed(1000.0 * s, 1) + " ms"; };
  out << "  image      " << r.width << " x " << r.height << " = " << r.pixels << " pixels, " << r.kept_pixels << " kept (raw mesh: "
      << r.kept_pixels << " vertices, " << r.raw_triangles << " triangles)\n";
  if (r.background) out << "  background " << colour_text(*r.background) << " ignored (auto)\n";
  out << "  important  " << r.important_before << " vertices, " << r.important_after << " after thinning (" << r.boundary_vertices
      << " on the boundary)\n";
  out << "  engine     " << r.engine.engine << ": " << r.input_points << " points, " << r.constraints << " boundary segments; "
      << r.engine.options << '\n';
  out << "  result     " << r.vertices << " vertices, " << r.triangles << " triangles, " << r.steiner_points << " Steiner points; "
      << "compression " << fixed(r.compression, 1) << " pixels per vertex\n";
  out << "  quality    min angle " << fixed(r.min_angle, 2) << " deg; shape min " << fixed(r.quality.min, 4) << " (cell "
      << r.quality.worst_cell << "), mean " << fixed(r.quality.mean, 4) << '\n';
  out << "  fidelity   PSNR " << (std::isfinite(r.fidelity.psnr_db) ? fixed(r.fidelity.psnr_db, 2) + " dB" : std::string("inf (exact)"))
      << " over " << r.fidelity.compared_pixels << " pixels";
  if (r.fidelity.uncovered_pixels) out << " (" << r.fidelity.uncovered_pixels << " kept pixels lie in no triangle)";
  out << '\n';
  out << "  time       decode " << ms(decode_seconds) << ", classify " << ms(r.times.classify) << ", importance " << ms(r.times.importance)
      << ", thinning " << ms(r.times.thinning) << ", remesh " << ms(r.times.remesh) << " (engine " << ms(r.engine.seconds)
      << "), colour and fidelity " << ms(r.times.colour) << '\n';
  for (const auto& w : r.warnings) out << "  warning: " << w << '\n';
}

}  // namespace

int run_image(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, kImageFlags, kImageValued);
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  image::ImageMeshParams params = parse_params(args);
  const auto output = args.value("-o");
  const auto sweep = args.value("--sweep");
  if (!output && !sweep) throw UsageError("missing -o OUT");
  if (sweep && output) throw UsageError("--sweep prints a table and writes no mesh; leave out -o");
  const auto decode_start = std::chrono::steady_clock::now();
  image::ImagePipeline pipeline(io::read_image(path));
  const double decode = std::chrono::duration<double>(std::chrono::steady_clock::now() - decode_start).count();

  if (sweep) {
    double from = 0, to = 0, step = 0;
    char tail = 0;
    if (std::sscanf(sweep->c_str(), "%lf:%lf:%lf%c", &from, &to, &step, &tail) != 3 || !(step > 0) || !(from <= to) || from < 0 || to > 100)
      throw UsageError("--sweep needs FROM:TO:STEP with 0 <= FROM <= TO <= 100 and STEP > 0, not '" + *sweep + "'");
    const bool csv = args.flag("--csv");
    if (csv) {
      out << "threshold,pixels,kept_pixels,important_before,important_after,vertices,triangles,steiner_points,psnr_db,compression,seconds\n";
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
        std::snprintf(line, sizeof line, "%g,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.3f,%.3f,%.4f\n", t, rep.pixels, rep.kept_pixels, rep.important_before,
                      rep.important_after, rep.vertices, rep.triangles, rep.steiner_points, rep.fidelity.psnr_db, rep.compression,
                      rep.times.after_decoding());
      } else {
        std::snprintf(line, sizeof line, "  %8g %%  %9zu  %7zu  %8zu  %9zu  %7zu  %8.2f  %13.1f\n", t, rep.important_before, rep.important_after,
                      rep.vertices, rep.triangles, rep.steiner_points, rep.fidelity.psnr_db, rep.compression);
      }
      out << line;
    }
    return 0;
  }

  const image::ImageMeshResult result = pipeline.run(params, nullptr, progress_line());
  io::write_mesh(result.mesh, *output, format_option(args, "--to"));
  if (auto mask = args.value("--mask")) {
    const auto& m = pipeline.important(params);
    std::vector<std::uint8_t> bytes(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) bytes[i] = m[i] ? 255 : 0;
    io::write_image(*mask, pipeline.image().width, pipeline.image().height, 1, bytes);
  }
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("output").value(*output);
    j.key("threshold").value(params.threshold_percent).key("thinning").value(params.thinning_iterations);
    j.key("mode").value(std::string(image::fill_mode_name(params.remesh.mode)));
    j.key("decode_seconds").value(decode);
    report_json(j, result.report);
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << path << " -> " << *output << " (threshold " << params.threshold_percent << " %, thinning " << params.thinning_iterations << ", mode "
      << image::fill_mode_name(params.remesh.mode) << ")\n";
  print_report(out, result.report, decode);
  return 0;
}

int run_render(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--edges"}, {"-o", "--size", "--color-by", "--format"});
  args.require_positional(1, "MESH");
  const auto output = args.value("-o");
  if (!output) throw UsageError("missing -o OUT.png");
  image::RenderOptions options;
  options.size = args.integer("--size", 1024, 16, 16384);
  options.edges = args.flag("--edges");
  if (auto c = args.value("--color-by")) {
    try {
      options.colouring = image::parse_colouring(*c);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e.what());
    }
  }
  const Mesh mesh = io::read_mesh(args.positional()[0], format_option(args, "--format"), progress_line());
  image::Image picture;
  if (mesh.dimension == 3 && (mesh.cell_dimension == 2 || mesh.cell_dimension == 3)) {
    if (options.edges || args.value("--color-by")) throw UsageError("--edges and --color-by apply to 2D meshes; this one is 3D");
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
