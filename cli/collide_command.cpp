// amesh collide: inclusion / overlap tests of A against B moved along a path (core/collision).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/collide_command.h"

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/numbers.h"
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
      out.push_back(parse_real(item, option));
    } catch (const InvalidArgumentError&) {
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

// What the command line asks for (everything but the pivot's default, which needs B).
struct Request {
  std::string path_a, path_b;
  collision::Options options;
  collision::Path path;
  int chosen = 0;  // the step whose collision-free mesh -o writes
  std::optional<std::string> output, frames;
  int size = 800;
  bool merge = false, csv = false, json = false;
};

Request parse_request(const Args& args) {
  Request q;
  args.require_positional(2, "A B");
  q.path_a = args.positional()[0];
  q.path_b = args.positional()[1];
  if (auto m = args.value("--mode")) {
    try {
      q.options.mode = collision::parse_mode(*m);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  q.options.contact = args.flag("--contact");
  q.csv = args.flag("--csv");
  q.json = args.flag("--json");
  q.merge = args.flag("--merge");
  if (q.csv && q.json) throw UsageError("--csv and --json exclude each other");
  q.output = args.value("-o");
  refuse_overwrites({{"A", q.path_a}, {"B", q.path_b}}, given_files(args, {"-o"}));
  if (q.merge && !q.output) throw UsageError("--merge needs -o OUT");
  bool moving = false;
  if (auto v = args.value("--move")) {
    q.path.move = vec3(parse_numbers("--move", *v, 2, 3));
    moving = true;
  }
  if (auto v = args.value("--rotate")) {
    const auto r = parse_numbers("--rotate", *v, 1, 4);
    if (r.size() == 2 || r.size() == 3) throw UsageError("--rotate takes DEG or DEG,AX,AY,AZ");
    q.path.degrees = r[0];
    if (r.size() == 4) {
      q.path.axis = {r[1], r[2], r[3]};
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
      q.path.keyframes.push_back({{k[0], k[1], k[2]}, k.size() > 3 ? k[3] : 0.0});
    }
    if (q.path.keyframes.empty()) throw UsageError("--keyframes: no keyframe given");
    moving = true;
  }
  q.path.steps = args.integer("--steps", moving ? 1 : 0, 0, collision::kMaxSteps);
  if (q.path.steps > 0 && !moving) throw UsageError("--steps without a path: give --move, --rotate or --keyframes");
  q.chosen = args.integer("--step", q.path.steps, 0, q.path.steps);
  q.frames = args.value("--frames");
  if (q.frames) frame_name(*q.frames, 0);  // checks the pattern before any work
  q.size = args.integer("--size", 800, 16, 8192);
  return q;
}

// The pivot (given, or the centre of B's box), and the 2D rule for the path.
void place_pivot(const Args& args, Request& q, const Mesh& a, const Mesh& b) {
  const auto box_b = collision::mesh_box(b);
  if (auto v = args.value("--pivot")) {
    q.path.pivot = vec3(parse_numbers("--pivot", *v, 2, 3));
  } else {
    for (std::size_t k = 0; k < 3; ++k) q.path.pivot[k] = 0.5 * (box_b[k] + box_b[3 + k]);
  }
  if (std::max(a.dimension, b.dimension) == 2 &&
      (q.path.move[2] != 0 || (q.path.degrees != 0 && (q.path.axis[0] != 0 || q.path.axis[1] != 0))))
    throw UsageError("both meshes are 2D: move in x and y only and rotate about the z axis");
}

// The frame covering A and B at every step, so that the pictures do not jump.
std::array<double, 6> path_frame(const collision::Path& path, const Mesh& a, const Mesh& b) {
  const auto box_b = collision::mesh_box(b);
  std::array<double, 6> frame = collision::mesh_box(a);
  for (int k = 0; k <= path.steps; ++k) {
    const auto t = path.at_step(k).apply_to_box({box_b[0], box_b[3], box_b[1], box_b[4], box_b[2], box_b[5]});
    for (std::size_t i = 0; i < 3; ++i) {
      frame[i] = std::min(frame[i], t[2 * i]);
      frame[3 + i] = std::max(frame[3 + i], t[2 * i + 1]);
    }
  }
  return frame;
}

void write_frame(const Request& q, int k, const Mesh& a, const Mesh& b, const collision::StepResult& r,
                 const std::array<double, 6>& frame) {
  image::SceneLayer la, lb;
  la.mesh = &a;
  la.marked = &r.tagged;
  lb.mesh = &b;
  lb.placement = q.path.at_step(k);
  lb.colour = {60, 110, 210, 255};
  lb.opacity = 0.35;
  image::SceneOptions so;
  so.size = q.size;
  so.frame = frame;
  io::write_image(frame_name(*q.frames, k), image::render_scene({la, lb}, so));
}

// Every step's counts (their per-cell arrays dropped) and the chosen step's whole result.
struct Steps {
  std::vector<collision::StepResult> results;
  collision::StepResult kept;
};

Steps run_steps(const Request& q, const Mesh& a, const Mesh& b, collision::Collider& collider) {
  const std::array<double, 6> frame = path_frame(q.path, a, b);
  if (q.frames) {
    const std::filesystem::path dir = std::filesystem::path(frame_name(*q.frames, 0)).parent_path();
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) throw FileError(dir.string() + ": cannot create the frames directory: " + ec.message());
  }
  Steps s;
  Progress* progress = progress_line();
  const int steps = q.path.steps;
  for (int k = 0; k <= steps; ++k) {
    Progress part =
        progress_part(progress, static_cast<double>(k) / (steps + 1), static_cast<double>(k + 1) / (steps + 1));
    if (progress) part.stage("step " + std::to_string(k) + " of " + std::to_string(steps));
    collision::StepResult r = collider.run(q.path.at_step(k), Transform::identity(), progress ? &part : nullptr);
    if (q.frames) write_frame(q, k, a, b, r, frame);
    if (k == q.chosen) s.kept = r;
    r.tagged.clear();
    r.tagged.shrink_to_fit();
    r.involved.clear();
    r.involved.shrink_to_fit();
    r.holder.clear();
    r.holder.shrink_to_fit();
    s.results.push_back(std::move(r));
  }
  end_progress_line();
  return s;
}

double t_of(const Request& q, int k) { return q.path.steps > 0 ? static_cast<double>(k) / q.path.steps : 0.0; }

void print_json(std::ostream& out, const Request& q, const Mesh& a, const Mesh& b, const collision::Collider& collider,
                const Steps& s, std::size_t written_cells) {
  Json j;
  j.begin_object().key("a").value(q.path_a).key("b").value(q.path_b);
  j.key("mode").value(std::string(collision::mode_name(q.options.mode))).key("contact").value(q.options.contact);
  j.key("a_cells")
      .value(static_cast<unsigned long long>(a.cell_count()))
      .key("b_cells")
      .value(static_cast<unsigned long long>(b.cell_count()));
  j.key("tree_seconds").value(collider.build_seconds());
  j.key("steps").begin_array();
  for (std::size_t k = 0; k < s.results.size(); ++k) {
    const auto& r = s.results[k];
    j.begin_object().key("step").value(static_cast<int>(k)).key("t").value(t_of(q, static_cast<int>(k)));
    j.key("tagged")
        .value(static_cast<unsigned long long>(r.tagged_count))
        .key("involved")
        .value(static_cast<unsigned long long>(r.involved_count));
    j.key("vertices_inside").value(static_cast<unsigned long long>(r.vertices_inside));
    j.key("vertex_rule").value(static_cast<unsigned long long>(r.vertex_rule_count)).key("seconds").value(r.seconds);
    j.end_object();
  }
  j.end_array();
  if (q.output)
    j.key("output")
        .value(*q.output)
        .key("output_step")
        .value(q.chosen)
        .key("output_cells")
        .value(static_cast<unsigned long long>(written_cells));
  j.end_object();
  out << j.str() << '\n';
}

void print_csv(std::ostream& out, const Request& q, const Steps& s) {
  out << "step,t,tagged,involved,vertices_inside,vertex_rule,seconds\n";
  for (std::size_t k = 0; k < s.results.size(); ++k) {
    const auto& r = s.results[k];
    out << k << ',' << t_of(q, static_cast<int>(k)) << ',' << r.tagged_count << ',' << r.involved_count << ','
        << r.vertices_inside << ',' << r.vertex_rule_count << ',' << r.seconds << '\n';
  }
}

void print_text(std::ostream& out, const Request& q, const Mesh& a, const Mesh& b, const collision::Collider& collider,
                const Steps& s, std::size_t written_cells) {
  const bool overlap = q.options.mode == collision::Mode::Overlap;
  out << q.path_a << " (" << a.cell_count() << " " << cell_kind_plural(a.cell_dimension) << ") against " << q.path_b
      << " (" << b.cell_count() << " " << cell_kind_plural(b.cell_dimension) << "), mode "
      << collision::mode_name(q.options.mode) << (q.options.contact ? ", contact counts" : ", contact is not collision")
      << '\n';
  out << "  tree over B: " << collider.tree().node_count() << " nodes, built in " << std::fixed << std::setprecision(3)
      << collider.build_seconds() << " s\n"
      << std::defaultfloat;
  out << "  step      t   tagged in A   cells of B   A vertices in B" << (overlap ? "   by vertex rule" : "")
      << "      ms\n";
  for (std::size_t k = 0; k < s.results.size(); ++k) {
    const auto& r = s.results[k];
    out << "  " << std::setw(4) << k << "  " << std::setw(5) << std::fixed << std::setprecision(3)
        << t_of(q, static_cast<int>(k)) << std::defaultfloat << "  " << std::setw(12) << r.tagged_count << "  "
        << std::setw(11) << r.involved_count << "  " << std::setw(16) << r.vertices_inside;
    if (overlap) out << "  " << std::setw(15) << r.vertex_rule_count;
    out << "  " << std::setw(6) << std::fixed << std::setprecision(1) << r.seconds * 1000 << std::defaultfloat << '\n';
  }
  if (overlap) {
    const auto& r = s.kept;
    out << "  step " << q.chosen << ": the thesis' vertex test finds " << r.vertex_rule_count << " of the "
        << r.tagged_count << " colliding cells; " << (r.tagged_count - r.vertex_rule_count)
        << " are found only by the overlap test\n";
  }
  if (q.output) {
    out << "  -> " << *q.output << ": step " << q.chosen << ", " << written_cells << " cells (" << s.kept.tagged_count
        << " removed" << (q.merge ? ", B merged" : "") << ")\n";
  }
  if (q.frames)
    out << "  frames: " << frame_name(*q.frames, 0) << " .. " << frame_name(*q.frames, q.path.steps) << '\n';
}

}  // namespace

int run_collide(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--contact", "--merge", "--csv", "--json"},
                  {"-o", "--mode", "--move", "--rotate", "--pivot", "--keyframes", "--steps", "--step", "--frames",
                   "--size", "--format", "--to"});
  Request q = parse_request(args);
  const Mesh a = io::read_mesh(q.path_a, format_option(args, "--format"), progress_line());
  const Mesh b = io::read_mesh(q.path_b, format_option(args, "--format"), progress_line());
  place_pivot(args, q, a, b);
  collision::check_path(q.path);  // (the same rule as Python's)
  std::unique_ptr<collision::Collider> collider;
  try {
    collider = std::make_unique<collision::Collider>(a, b, q.options, progress_line());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(q.path_a + " / " + q.path_b + ": " + e.what(), e.remedy());
  }
  const Steps s = run_steps(q, a, b, *collider);
  std::size_t written_cells = 0;
  if (q.output) {
    Mesh free = collision::collision_free(a, s.kept);
    if (q.merge) free = collision::merge_with(free, b, q.path.at_step(q.chosen));
    io::write_mesh(free, *q.output, format_option(args, "--to"));
    written_cells = free.cell_count();
  }
  if (q.json) {
    print_json(out, q, a, b, *collider, s, written_cells);
  } else if (q.csv) {
    print_csv(out, q, s);
  } else {
    print_text(out, q, a, b, *collider, s, written_cells);
  }
  return 0;
}

}  // namespace amesh::cli
