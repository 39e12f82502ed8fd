// amesh collide: inclusion / overlap tests of A against B moved along a path (core/collision).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "cli/collide_command.h"

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/collision/collision.h"
#include "core/errors.h"
#include "core/image/render.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"

namespace amesh::cli {

const char* const kCollideHelp =
    "usage: amesh collide A B [-o OUT] [--mode vertex|overlap] [--contact] [--move DX,DY[,DZ]]\n"
    "                     [--rotate DEG[,AX,AY,AZ]] [--pivot X,Y[,Z]] [--keyframes DX,DY,DZ,DEG;...]\n"
    "                     [--steps N] [--step K] [--merge] [--frames DIR/frame_%03d.png] [--size PX]\n"
    "                     [--csv] [--json]\n"
    "  Tags the cells of A that collide with B while B moves along a path in N steps (positions\n"
    "  0..N; without a path only position 0) and writes the collision-free mesh of step K\n"
    "  (default: the last) to OUT: A without its tagged cells, with --merge together with the moved\n"
    "  B (regions of A, then B's after them; cell attribute part = 0 / 1).\n"
    "  --mode vertex   (default, the thesis) a cell is tagged when one of its vertices lies\n"
    "                  strictly inside a cell of B; B must be a volume mesh\n"
    "  --mode overlap  a cell is tagged when its interior meets the interior of a cell of B (also\n"
    "                  crossings with no vertex inside); B may be a surface\n"
    "  --contact       touching (shared faces, edges, vertices) counts as collision\n"
    "  --move, --rotate, --pivot   the path: B is rotated by DEG about the axis (default 0,0,1)\n"
    "                  through the pivot (default: the centre of B's box) and moved by DX,DY,DZ,\n"
    "                  both in proportion along the way; --keyframes gives positions and angles\n"
    "                  reached at equal intervals instead (the first is the start)\n"
    "  --frames P      renders every step to P (one %d in the name), the colliding cells of A in\n"
    "                  red, B translucent; --size sets the longer side in pixels (default 800)\n"
    "  --csv / --json  the per-step counts as CSV or JSON\n";

namespace {

std::vector<double> parse_numbers(const std::string& option, const std::string& text, std::size_t min,
                                  std::size_t max) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + item + "' is not a number (expected " + text +
                       " to be numbers separated by commas)");
    }
  }
  if (out.size() < min || out.size() > max)
    throw UsageError(option + " takes " +
                     (min == max ? std::to_string(min) : std::to_string(min) + " to " + std::to_string(max)) +
                     " numbers separated by commas, got '" + text + "'");
  return out;
}

std::array<double, 3> vec3(const std::vector<double>& v) { return {v[0], v[1], v.size() > 2 ? v[2] : 0.0}; }

// The frame file name of step k from a printf pattern with exactly one integer conversion.
std::string frame_name(const std::string& pattern, int k) {
  std::string out;
  bool used = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j >= pattern.size() || pattern[j] != 'd' || used || j - i > 4)
      throw UsageError("--frames needs a file name with one %d (or %03d), e.g. frames/frame_%03d.png; got '" + pattern +
                       "'");
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, pattern.substr(i, j - i + 1).c_str(), k);
    out += buffer;
    used = true;
    i = j;
  }
  if (!used)
    throw UsageError("--frames needs a file name with one %d (or %03d), e.g. frames/frame_%03d.png; got '" + pattern +
                     "'");
  return out;
}

}  // namespace

int run_collide(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--contact", "--merge", "--csv", "--json"},
                  {"-o", "--mode", "--move", "--rotate", "--pivot", "--keyframes", "--steps", "--step", "--frames",
                   "--size", "--format", "--to"});
  args.require_positional(2, "A B");
  const std::string path_a = args.positional()[0], path_b = args.positional()[1];
  collision::Options options;
  if (auto m = args.value("--mode")) {
    try {
      options.mode = collision::parse_mode(*m);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  options.contact = args.flag("--contact");
  if (args.flag("--csv") && args.flag("--json")) throw UsageError("--csv and --json exclude each other");
  const auto output = args.value("-o");
  if (args.flag("--merge") && !output) throw UsageError("--merge needs -o OUT");

  collision::Path path;
  bool moving = false;
  if (auto v = args.value("--move")) {
    path.move = vec3(parse_numbers("--move", *v, 2, 3));
    moving = true;
  }
  if (auto v = args.value("--rotate")) {
    const auto r = parse_numbers("--rotate", *v, 1, 4);
    if (r.size() == 2 || r.size() == 3) throw UsageError("--rotate takes DEG or DEG,AX,AY,AZ");
    path.degrees = r[0];
    if (r.size() == 4) {
      path.axis = {r[1], r[2], r[3]};
      if (r[1] == 0 && r[2] == 0 && r[3] == 0) throw UsageError("--rotate: the axis 0,0,0 has no direction");
    }
    moving = true;
  }
  if (auto v = args.value("--keyframes")) {
    if (args.value("--move")) throw UsageError("--keyframes replaces --move; give one of them");
    std::stringstream in(*v);
    std::string item;
    while (std::getline(in, item, ';')) {
      if (item.empty()) continue;
      const auto k = parse_numbers("--keyframes", item, 3, 4);
      path.keyframes.push_back({{k[0], k[1], k[2]}, k.size() > 3 ? k[3] : 0.0});
    }
    if (path.keyframes.empty()) throw UsageError("--keyframes: no keyframe given");
    moving = true;
  }
  path.steps = args.integer("--steps", moving ? 1 : 0, 0, 100000);
  if (path.steps > 0 && !moving) throw UsageError("--steps without a path: give --move, --rotate or --keyframes");
  const int chosen = args.integer("--step", path.steps, 0, path.steps);
  const auto frames = args.value("--frames");
  if (frames) frame_name(*frames, 0);  // checks the pattern before any work
  const int size = args.integer("--size", 800, 16, 8192);

  const Mesh a = io::read_mesh(path_a, format_option(args, "--format"), progress_line());
  const Mesh b = io::read_mesh(path_b, format_option(args, "--format"), progress_line());
  const auto box_b = collision::mesh_box(b);
  if (auto v = args.value("--pivot")) {
    path.pivot = vec3(parse_numbers("--pivot", *v, 2, 3));
  } else {
    for (std::size_t k = 0; k < 3; ++k) path.pivot[k] = 0.5 * (box_b[k] + box_b[3 + k]);
  }
  if (std::max(a.dimension, b.dimension) == 2 &&
      (path.move[2] != 0 || (path.degrees != 0 && (path.axis[0] != 0 || path.axis[1] != 0))))
    throw UsageError("both meshes are 2D: move in x and y only and rotate about the z axis");

  std::unique_ptr<collision::Collider> collider;
  try {
    collider = std::make_unique<collision::Collider>(a, b, options, progress_line());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path_a + " / " + path_b + ": " + e.what());
  }

  // The frame covers A and B at every step, so that the pictures do not jump.
  std::array<double, 6> frame = collision::mesh_box(a);
  for (int k = 0; k <= path.steps; ++k) {
    const auto t = path.at_step(k).apply_to_box({box_b[0], box_b[3], box_b[1], box_b[4], box_b[2], box_b[5]});
    for (std::size_t i = 0; i < 3; ++i) {
      frame[i] = std::min(frame[i], t[2 * i]);
      frame[3 + i] = std::max(frame[3 + i], t[2 * i + 1]);
    }
  }
  if (frames) {
    const std::filesystem::path dir = std::filesystem::path(frame_name(*frames, 0)).parent_path();
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) throw FileError(dir.string() + ": cannot create the frames directory: " + ec.message());
  }

  std::vector<collision::StepResult> results;
  collision::StepResult kept;
  Progress* progress = progress_line();
  for (int k = 0; k <= path.steps; ++k) {
    Progress part = progress_part(progress, static_cast<double>(k) / (path.steps + 1),
                                  static_cast<double>(k + 1) / (path.steps + 1));
    if (progress) part.stage("step " + std::to_string(k) + " of " + std::to_string(path.steps));
    collision::StepResult r = collider->run(path.at_step(k), Transform::identity(), progress ? &part : nullptr);
    if (frames) {
      image::SceneLayer la, lb;
      la.mesh = &a;
      la.marked = &r.tagged;
      lb.mesh = &b;
      lb.placement = path.at_step(k);
      lb.colour = {60, 110, 210, 255};
      lb.opacity = 0.35;
      image::SceneOptions so;
      so.size = size;
      so.frame = frame;
      io::write_image(frame_name(*frames, k), image::render_scene({la, lb}, so));
    }
    if (k == chosen) kept = r;
    r.tagged.clear();
    r.tagged.shrink_to_fit();
    r.involved.clear();
    r.involved.shrink_to_fit();
    r.holder.clear();
    r.holder.shrink_to_fit();
    results.push_back(std::move(r));
  }
  end_progress_line();

  std::size_t written_cells = 0;
  if (output) {
    Mesh free = collision::collision_free(a, kept);
    if (args.flag("--merge")) free = collision::merge_with(free, b, path.at_step(chosen));
    io::write_mesh(free, *output, format_option(args, "--to"));
    written_cells = free.cell_count();
  }

  const bool overlap = options.mode == collision::Mode::Overlap;
  auto t_of = [&](int k) { return path.steps > 0 ? static_cast<double>(k) / path.steps : 0.0; };
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("a").value(path_a).key("b").value(path_b);
    j.key("mode").value(std::string(collision::mode_name(options.mode))).key("contact").value(options.contact);
    j.key("a_cells")
        .value(static_cast<unsigned long long>(a.cell_count()))
        .key("b_cells")
        .value(static_cast<unsigned long long>(b.cell_count()));
    j.key("tree_seconds").value(collider->build_seconds());
    j.key("steps").begin_array();
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto& r = results[k];
      j.begin_object().key("step").value(static_cast<int>(k)).key("t").value(t_of(static_cast<int>(k)));
      j.key("tagged")
          .value(static_cast<unsigned long long>(r.tagged_count))
          .key("involved")
          .value(static_cast<unsigned long long>(r.involved_count));
      j.key("vertices_inside").value(static_cast<unsigned long long>(r.vertices_inside));
      j.key("vertex_rule").value(static_cast<unsigned long long>(r.vertex_rule_count)).key("seconds").value(r.seconds);
      j.end_object();
    }
    j.end_array();
    if (output)
      j.key("output")
          .value(*output)
          .key("output_step")
          .value(chosen)
          .key("output_cells")
          .value(static_cast<unsigned long long>(written_cells));
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  if (args.flag("--csv")) {
    out << "step,t,tagged,involved,vertices_inside,vertex_rule,seconds\n";
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto& r = results[k];
      out << k << ',' << t_of(static_cast<int>(k)) << ',' << r.tagged_count << ',' << r.involved_count << ','
          << r.vertices_inside << ',' << r.vertex_rule_count << ',' << r.seconds << '\n';
    }
    return 0;
  }
  out << path_a << " (" << a.cell_count() << " " << cell_kind_plural(a.cell_dimension) << ") against " << path_b << " ("
      << b.cell_count() << " " << cell_kind_plural(b.cell_dimension) << "), mode " << collision::mode_name(options.mode)
      << (options.contact ? ", contact counts" : ", contact is not collision") << '\n';
  out << "  tree over B: " << collider->tree().node_count() << " nodes, built in " << std::fixed << std::setprecision(3)
      << collider->build_seconds() << " s\n"
      << std::defaultfloat;
  out << "  step      t   tagged in A   cells of B   A vertices in B" << (overlap ? "   by vertex rule" : "")
      << "      ms\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    out << "  " << std::setw(4) << k << "  " << std::setw(5) << std::fixed << std::setprecision(3)
        << t_of(static_cast<int>(k)) << std::defaultfloat << "  " << std::setw(12) << r.tagged_count << "  "
        << std::setw(11) << r.involved_count << "  " << std::setw(16) << r.vertices_inside;
    if (overlap) out << "  " << std::setw(15) << r.vertex_rule_count;
    out << "  " << std::setw(6) << std::fixed << std::setprecision(1) << r.seconds * 1000 << std::defaultfloat << '\n';
  }
  if (overlap) {
    const auto& r = kept;
    out << "  step " << chosen << ": the thesis' vertex test finds " << r.vertex_rule_count << " of the "
        << r.tagged_count << " colliding cells; " << (r.tagged_count - r.vertex_rule_count)
        << " are found only by the overlap test\n";
  }
  if (output) {
    out << "  -> " << *output << ": step " << chosen << ", " << written_cells << " cells (" << kept.tagged_count
        << " removed" << (args.flag("--merge") ? ", B merged" : "") << ")\n";
  }
  if (frames) out << "  frames: " << frame_name(*frames, 0) << " .. " << frame_name(*frames, path.steps) << '\n';
  return 0;
}

}  // namespace amesh::cli
