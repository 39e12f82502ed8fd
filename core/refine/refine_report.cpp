#include "core/refine/refine_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/evaluation.h"

namespace amesh::refine {

QualityMeasure target_measure(const Target& target) {
  return target.classes.empty() ? target.measure : QualityMeasure::Shape;
}

double target_threshold(const Target& target) {
  return target.threshold >= 0 ? target.threshold : default_threshold(target.measure);
}

bool bounds_min_angle(const Target& target) {
  return target_measure(target) == QualityMeasure::MinAngle ||
         std::any_of(target.also.begin(), target.also.end(),
                     [](const Bound& b) { return b.measure == QualityMeasure::MinAngle; });
}

MeshFigures mesh_figures(const Mesh& mesh, const Target& target) {
  MeshFigures s;
  const QualityMeasure measure = target_measure(target);
  const QualitySummary q = quality_summary(cell_quality(mesh, measure), measure);
  s.worst = q.worst;
  s.mean = q.mean;
  const CellEvaluation e = evaluate_cells(mesh);
  if (mesh.cell_count() > 0) {
    s.min_angle = *std::min_element(e.min_angle.begin(), e.min_angle.end());
    s.max_angle = *std::max_element(e.max_angle.begin(), e.max_angle.end());
    s.min_shape = *std::min_element(e.shape.begin(), e.shape.end());
  }
  s.below = evaluate_target(mesh, target).below;
  s.cells = mesh.cell_count();
  s.vertices = mesh.vertex_count();
  s.classes = e.classification;
  return s;
}

report::Node iteration_node(const Iteration& row) {
  using report::Node;
  Node n = Node::map();
  n.set("iteration", row.iteration).set("worst", row.worst);
  if (!std::isnan(row.relative)) n.set("relative", row.relative);
  if (!row.also_worst.empty()) n.set("also_worst", Node::reals(row.also_worst));
  n.set("below", row.below).set("cells", row.cells).set("vertices", row.vertices);
  n.set("classes", report::class_counts_node(row.classes));
  n.set("seconds", row.seconds).set("operations", row.operations).set("note", row.note);
  return n;
}

namespace {

report::Node figures_node(const MeshFigures& s) {
  report::Node n = report::Node::map();
  n.set("worst", s.worst).set("mean", s.mean).set("below", s.below);
  n.set("min_shape", s.min_shape).set("min_angle", s.min_angle).set("max_angle", s.max_angle);
  n.set("cells", s.cells).set("vertices", s.vertices);
  n.set("classes", report::class_counts_node(class_counts(s.classes)));
  n.set("degenerate", degenerate_count(s.classes));
  return n;
}

}  // namespace

report::Node report_node(const RefineParams& params, const RefineResult& result, const MeshFigures& before,
                         const MeshFigures& after) {
  using report::Node;
  Node n = Node::map();
  n.set("strategy", strategy_name(params.strategy)).set("strategy_used", strategy_name(result.strategy_used));
  n.set("boundary", boundary_policy_name(params.boundary));
  n.set("measure", measure_name(target_measure(params.target)));
  if (params.target.classes.empty()) {
    n.set("threshold", target_threshold(params.target));
    Node also = Node::list();
    for (const Bound& b : params.target.also) {
      Node one = Node::map();
      one.set("measure", measure_name(b.measure)).set("threshold", b.threshold);
      also.push(std::move(one));
    }
    n.set("also", std::move(also));
  } else {
    Node classes = Node::list();
    for (CellClass c : params.target.classes) classes.push(class_name(c));
    n.set("classes", std::move(classes)).set("min_degree", params.target.min_degree);
  }
  n.set("changed", result.changed).set("target_met", result.target_met);
  n.set("stop", stop_reason_name(result.stop)).set("reason", result.reason);
  n.set("boundary_bound", result.boundary_bound).set("angle_bound", result.angle_bound);
  n.set("angle_bound_reason", result.angle_bound_reason);
  if (!std::isnan(result.fan_limit)) {
    Node at = Node::list();
    for (Index v : result.fan_limit_at) at.push(static_cast<double>(v));
    n.set("fan_limit", result.fan_limit).set("fan_limit_cells", static_cast<double>(result.fan_limit_cells));
    n.set("fan_limit_angle", result.fan_limit_angle).set("fan_limit_at", std::move(at));
  }
  n.set("flipped_input", result.flipped_input).set("seconds", result.seconds);
  n.set("best_iteration", result.best_iteration);
  n.set("before", figures_node(before)).set("after", figures_node(after));
  Node history = Node::list();
  for (const Iteration& row : result.history) history.push(iteration_node(row));
  n.set("history", std::move(history));
  n.set("warnings", Node(result.warnings));
  return n;
}

std::string history_csv(const std::vector<Iteration>& rows, int cell_dimension) {
  std::ostringstream f;
  const bool relative = !rows.empty() && !std::isnan(rows.front().relative);
  const std::vector<CellClass> classes = classes_for_dimension(cell_dimension);
  f << "iteration,worst," << (relative ? "relative," : "") << "below,cells,vertices,seconds,operations";
  for (CellClass c : classes) f << ',' << class_name(c);
  f << ",note\n" << std::setprecision(10);
  for (const auto& row : rows) {
    f << row.iteration << ',' << row.worst << ',';
    if (relative) f << row.relative << ',';
    f << row.below << ',' << row.cells << ',' << row.vertices << ',' << row.seconds << ',' << row.operations;
    for (std::size_t k = 0; k < classes.size(); ++k) {
      f << ',';
      if (k < row.classes.size()) f << row.classes[k].count;
    }
    std::string note = row.note;  // (a quoted field: its quotes doubled)
    for (std::size_t i = note.find('"'); i != std::string::npos; i = note.find('"', i + 2)) note.insert(i, 1, '"');
    f << ",\"" << note << "\"\n";
  }
  return f.str();
}

}  // namespace amesh::refine
