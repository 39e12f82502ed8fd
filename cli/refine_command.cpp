// amesh refine: quality refinement that never makes the worst cell worse (core/refine).
#include "cli/refine_command.h"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "cli/args.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/numbers.h"
#include "core/errors.h"
#include "core/evaluation.h"
#include "core/io/mesh_io.h"
#include "core/refine/refine.h"
#include "core/refine/refine_report.h"

namespace amesh::cli {

const char* const kRefineHelp =
    "usage: amesh refine IN -o OUT [--measure M] [--below Q | --class C[,C...] [--min-degree P]]\n"
    "                   [--also M=Q[,M=Q...]] [--boundary keep|shape|free] [--strategy S] [--engine E]\n"
    "                   [--max-iterations N] [--time-limit S] [--max-growth F] [--no-insertion]\n"
    "                   [--history H.csv] [--json]\n"
    "  Improves the cells that miss a target, worst first, and writes the best mesh seen: its worst\n"
    "  cell is never worse than the input's (when nothing helps, the input is written unchanged\n"
    "  and the reason is printed). Triangles in the plane or tetrahedra.\n"
    "  --measure M      shape (default), radius-ratio, min-angle (min-dihedral), max-angle,\n"
    "                   radius-edge: the target's measure and the objective of the operations\n"
    "  --below Q        cells worse than Q miss the target (default: shape 0.3, radius-ratio 0.3,\n"
    "                   min-angle 30, max-angle 140, radius-edge 2)\n"
    "  --also M=Q,...   further bounds every cell must meet as well (a measure target only), e.g.\n"
    "                   --measure min-dihedral --below 30 --also max-dihedral=140,shape=0.3; the\n"
    "                   objective is then the lowest value relative to its bound (1: all met)\n"
    "  --class C        instead: cells of these classes (e.g. sliver,cap) at --min-degree P %\n"
    "                   and above miss the target; the objective is then shape\n"
    "  --boundary keep  (default) boundary vertices and faces, region interfaces, every region's\n"
    "                   volume exactly as given; shape: boundary vertices may slide within flat\n"
    "                   facets and along straight edges; free: they may move anywhere\n"
    "  --strategy auto     (default) improve, the result if it meets the target, otherwise\n"
    "                      also combined and the better result; triangles: combined first,\n"
    "                      then improve (under --boundary keep: improve)\n"
    "             improve  smoothing, flips, edge removal and vertex insertion (boundary edges\n"
    "                      and faces split under --boundary shape)\n"
    "             combined the engine refines the mesh first, then improve from its result\n"
    "             engine   the engine refines the mesh itself. Tetrahedra: TetGen's -r with\n"
    "                      -q1.4/15 -O9/7 -o/135 (-Y under keep and shape); triangles: CGAL's\n"
    "                      Delaunay refinement at 30 degrees (vertices stay, boundary and\n"
    "                      interface edges split at midpoints: not under keep); the target's\n"
    "                      angle or radius-edge bound where it has one\n"
    "             thesis   the thesis' method: barycentres of the tagged cells inserted and the\n"
    "                      domain remeshed by --engine (cgal2d / tetgen) with the boundary kept\n"
    "  --max-iterations N (default 50), --time-limit S (0: none), --max-growth F (at most F x the\n"
    "                   input's cells, default 3), --no-insertion (improve: no new vertices)\n"
    "  --history H.csv  one row per iteration: worst, cells missing the target, class counts,\n"
    "                   cells, vertices, seconds\n"
    "  --json           the before/after report and the history as JSON\n";

namespace {

std::vector<CellClass> parse_classes(const std::string& text) {
  std::vector<CellClass> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    try {
      out.push_back(parse_cell_class(item));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(std::string("--class: ") + e.what());
    }
  }
  if (out.empty()) throw UsageError("--class needs at least one class name, e.g. --class sliver");
  return out;
}

// "max-dihedral=140,shape=0.3".
std::vector<refine::Bound> parse_bounds(const std::string& text) {
  std::vector<refine::Bound> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw UsageError("--also: '" + item + "' is not MEASURE=VALUE (e.g. --also max-dihedral=140,shape=0.3)");
    refine::Bound b;
    try {
      b.measure = parse_measure(item.substr(0, eq));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(std::string("--also: ") + e.what());
    }
    try {
      b.threshold = parse_real(item.substr(eq + 1), "--also " + item.substr(0, eq));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e.what());
    }
    for (const refine::Bound& earlier : out)
      if (earlier.measure == b.measure)
        throw UsageError("--also: " + std::string(measure_name(b.measure)) + " is given twice");
    out.push_back(b);
  }
  if (out.empty()) throw UsageError("--also needs at least one MEASURE=VALUE, e.g. --also shape=0.3");
  return out;
}

void write_history(const std::string& path, const refine::RefineResult& r, int cell_dimension) {
  const std::string csv = refine::history_csv(r.history, cell_dimension);
  io::write_file(path, csv);
}

// The command line's target, boundary policy, strategy and limits.
refine::RefineParams parse_params(const Args& args) {
  refine::RefineParams params;
  try {
    if (auto m = args.value("--measure")) params.target.measure = parse_measure(*m);
    if (auto b = args.value("--boundary")) params.boundary = refine::parse_boundary_policy(*b);
    if (auto s = args.value("--strategy")) params.strategy = refine::parse_strategy(*s);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
  if (args.value("--class")) {
    if (args.value("--below")) throw UsageError("--below and --class exclude each other");
    if (args.value("--measure"))
      throw UsageError("--class targets use shape as the objective; --measure does not apply");
    params.target.classes = parse_classes(*args.value("--class"));
    params.target.min_degree = args.real("--min-degree", 0.0, 0.0, 100.0);
  } else if (args.value("--min-degree")) {
    throw UsageError("--min-degree needs --class");
  }
  if (auto a = args.value("--also")) {
    if (args.value("--class")) throw UsageError("--also goes with a measure target, not with --class");
    params.target.also = parse_bounds(*a);
  }
  if (args.value("--below")) params.target.threshold = args.real("--below", 0.0, -1e300, 1e300);
  if (params.target.classes.empty() && params.target.threshold < 0 && args.value("--below"))
    throw UsageError("--below must not be negative");
  params.max_iterations = args.integer("--max-iterations", params.max_iterations, 0, 100000);
  params.time_limit = args.real("--time-limit", 0.0, 0.0, 1e9);
  params.max_growth = args.real("--max-growth", params.max_growth, 1.0, 1000.0);
  params.insertion = !args.flag("--no-insertion");
  if (auto e = args.value("--engine")) {
    if (params.strategy == refine::Strategy::Improve) throw UsageError("--engine does not apply to --strategy improve");
    params.engine = *e;
  }

  return params;
}

// The cells missing the target, in words ("shape below 0.3, or max-angle above 140").
std::string target_text(const refine::Target& t) {
  std::ostringstream target;
  const QualityMeasure measure = refine::target_measure(t);
  if (t.classes.empty()) {
    target << measure_name(measure) << (lower_is_worse(measure) ? " below " : " above ") << refine::target_threshold(t);
    for (const auto& b : t.also)
      target << ", or " << measure_name(b.measure) << (lower_is_worse(b.measure) ? " below " : " above ")
             << b.threshold;
  } else {
    for (std::size_t k = 0; k < t.classes.size(); ++k) target << (k ? "," : "") << class_name(t.classes[k]);
    target << " of " << t.min_degree << " % and above";
  }
  return target.str();
}

void print_before_after(std::ostream& out, const refine::RefineResult& result, const refine::MeshFigures& before,
                        const refine::MeshFigures& after, QualityMeasure measure, bool tets) {
  out << "\n                        before        after\n";
  auto row = [&](const std::string& label, const std::string& a, const std::string& b) {
    out << "  " << std::left << std::setw(20) << label << std::right << std::setw(10) << a << "  " << std::setw(11) << b
        << '\n';
  };
  row("worst " + std::string(measure_name(measure)), fixed(before.worst), fixed(after.worst));
  row("mean " + std::string(measure_name(measure)), fixed(before.mean), fixed(after.mean));
  if (!std::isnan(result.history.front().relative)) {
    // (1: every cell meets the target and the further bounds exactly.)
    const double first = result.history.front().relative;
    const double last = result.changed ? result.history[result.best_iteration].relative : first;
    row("worst relative", fixed(first), fixed(last));
  }
  row("missing the target", std::to_string(before.below), std::to_string(after.below));
  row("min shape", fixed(before.min_shape), fixed(after.min_shape));
  row(tets ? "min dihedral (deg)" : "min angle (deg)", fixed(before.min_angle, 2), fixed(after.min_angle, 2));
  row(tets ? "max dihedral (deg)" : "max angle (deg)", fixed(before.max_angle, 2), fixed(after.max_angle, 2));
  row("cells", std::to_string(before.cells), std::to_string(after.cells));
  row("vertices", std::to_string(before.vertices), std::to_string(after.vertices));
  const auto cb = class_counts(before.classes), ca = class_counts(after.classes);
  for (std::size_t k = 0; k < cb.size(); ++k)
    row(std::string(class_name(cb[k].cell_class)), std::to_string(cb[k].count), std::to_string(ca[k].count));
}

void print_text(std::ostream& out, const std::string& path, const std::string& output, const Mesh& input,
                const refine::RefineParams& params, const refine::RefineResult& result,
                const refine::MeshFigures& before, const refine::MeshFigures& after) {
  const QualityMeasure measure = refine::target_measure(params.target);
  const bool tets = input.cell_dimension == 3;
  out << mesh_headline(path, input) << '\n';
  out << "refine: strategy " << refine::strategy_name(params.strategy) << ", boundary "
      << refine::boundary_policy_name(params.boundary) << ", cells missing the target: " << target_text(params.target)
      << '\n';
  for (const auto& w : result.warnings) out << "  warning: " << w << '\n';
  print_before_after(out, result, before, after, measure, tets);
  out << "\n  iterations: " << result.history.size() - 1 << " (best: " << result.best_iteration << "), "
      << fixed(result.seconds, 2) << " s; " << result.reason << '\n';
  if (!std::isnan(result.boundary_bound)) {
    out << "  the boundary allows at best " << measure_name(measure) << ' ' << fixed(result.boundary_bound) << " (face";
    for (Index v : result.bound_face) out << ' ' << v;
    out << ": no apex gives a better cell on it)\n";
  }
  // (The angle bound speaks of angles: only for an angle target or bound.)
  const bool angle_target = refine::bounds_min_angle(params.target);
  if (angle_target && !std::isnan(result.angle_bound)) {
    out << "  the boundary allows a minimum " << (tets ? "dihedral " : "") << "angle of at most "
        << fixed(result.angle_bound, 2) << " deg (" << result.angle_bound_reason;
    for (Index v : result.angle_bound_at) out << ' ' << v;
    out << ")\n";
  }
  if (angle_target && !std::isnan(result.fan_limit)) {
    out << "  these cells allow a minimum " << (tets ? "dihedral " : "") << "angle of at most "
        << fixed(result.fan_limit, 2) << " deg: " << result.fan_limit_cells << " cells share the domain's "
        << fixed(result.fan_limit_angle, 2) << " deg at " << (tets ? "edge" : "vertex");
    for (Index v : result.fan_limit_at) out << ' ' << v;
    out << " (fewer cells there would be needed)\n";
  }
  out << "  -> " << output << (result.changed ? "" : " (the input, unchanged)") << '\n';
}

}  // namespace

int run_refine(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--json", "--no-insertion"},
                  {"-o", "--measure", "--below", "--also", "--class", "--min-degree", "--boundary", "--strategy",
                   "--engine", "--max-iterations", "--time-limit", "--max-growth", "--history", "--format", "--to"});
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  const auto output = args.value("-o");
  if (!output) throw UsageError("missing -o OUT");
  refuse_overwrites({{"IN", path}}, given_files(args, {"-o", "--history"}));
  const refine::RefineParams params = parse_params(args);
  const Mesh input = io::read_mesh(path, format_option(args, "--format"), progress_line());
  refine::RefineResult result;
  try {
    result = refine::refine(input, params, progress_line(), path);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
  end_progress_line();
  io::write_mesh(result.mesh, *output, format_option(args, "--to"));
  if (auto h = args.value("--history")) write_history(*h, result, input.cell_dimension);
  const refine::MeshFigures before = refine::mesh_figures(input, params.target);
  const refine::MeshFigures after = refine::mesh_figures(result.mesh, params.target);
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("output").value(*output);
    j.members(refine::report_node(params, result, before, after)).end_object();
    out << j.str() << '\n';
  } else {
    print_text(out, path, *output, input, params, result, before, after);
  }
  return 0;
}

}  // namespace amesh::cli
