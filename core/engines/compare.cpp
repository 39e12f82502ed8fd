#include "core/engines/compare.h"

#include <algorithm>
#include <chrono>

#include "core/engines/remesh.h"
#include "core/evaluation.h"

namespace amesh::engines {

std::string_view outcome_name(EngineRow::Outcome outcome) {
  switch (outcome) {
    case EngineRow::Outcome::Meshed:
      return "meshed";
    case EngineRow::Outcome::Refused:
      return "refused";
    case EngineRow::Outcome::Failed:
      return "failed";
  }
  return "?";
}

namespace {

int input_dimension(const Mesh* input, const Plc* plc) {
  if (plc) return plc->dimension;
  return input->dimension == 2 ? 2 : 3;
}

// One engine's row: its run (a refusal or failure kept as the row's reason) and the measures.
EngineRow run_one(const std::string& engine_name, const Mesh* input, const Plc* plc, const CompareRequest& request,
                  const std::string& name, const CancelFlag* cancel) {
  EngineRow row;
  row.engine = engine_name;
  MeshRequest r = request.bounds;
  r.engine_options.clear();
  if (const auto it = request.engine_options.find(engine_name); it != request.engine_options.end())
    r.engine_options.insert(it->second.begin(), it->second.end());
  MeshResult result;
  const auto start = std::chrono::steady_clock::now();
  try {
    const std::unique_ptr<Mesher> engine = make_engine(engine_name);
    if (plc) {
      r.input = *plc;
      check_request(*engine, r);
      result = naming_input(name, [&] { return engine->mesh(r, cancel); });
    } else {  // (a plane triangle mesh too: its domain, holes and regions as amesh remesh keeps them)
      RemeshPlan plan = plan_remesh(*input, r, name);
      fit_plan(plan, *engine);
      check_request(*engine, plan.request);
      result = naming_input(name, [&] { return engine->mesh(plan.request, cancel); });
      finish_remesh(result, plan);
    }
  } catch (const Cancelled&) {
    throw;
  } catch (const InvalidArgumentError& e) {
    row.outcome = EngineRow::Outcome::Refused;
    row.why = e.what();
    return row;
  } catch (const InvalidMeshError& e) {
    row.outcome = EngineRow::Outcome::Refused;
    row.why = e.what();
    return row;
  } catch (const Error& e) {
    row.outcome = EngineRow::Outcome::Failed;
    row.why = e.what();
    return row;
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  row.peak_bytes = result.report.worker_peak_bytes;
  row.report = result.report;
  row.cells = result.mesh.cell_count();
  row.vertices = result.mesh.vertex_count();
  const CellEvaluation e = evaluate_cells(result.mesh);
  if (!e.min_angle.empty()) {
    row.min_angle = *std::min_element(e.min_angle.begin(), e.min_angle.end());
    row.max_angle = *std::max_element(e.max_angle.begin(), e.max_angle.end());
    row.min_shape = *std::min_element(e.shape.begin(), e.shape.end());
  }
  for (const ClassCount& c : class_counts(e.classification))
    if (c.cell_class != CellClass::Round) row.classes.push_back(c);
  row.mesh = std::make_shared<const Mesh>(std::move(result.mesh));
  return row;
}

}  // namespace

std::vector<EngineRow> compare_engines(const Mesh* input, const Plc* plc, const CompareRequest& request,
                                       const std::string& name, const CancelFlag* cancel, Progress* progress) {
  if (!input && !plc) throw InvalidArgumentError("compare_engines: no input");
  std::vector<std::string> names = request.engines;
  const int dimension = input_dimension(input, plc);
  if (names.empty())
    for (const std::string& n : engine_names())
      if (make_engine(n)->capabilities().dimension == dimension) names.push_back(n);
  for (const std::string& n : names) (void)make_engine(n);  // an unknown name: refused before any work
  std::vector<EngineRow> rows;
  for (std::size_t k = 0; k < names.size(); ++k) {
    check_cancel(cancel);
    if (progress) {
      progress->stage("meshing with " + names[k], static_cast<double>(k) / static_cast<double>(names.size()),
                      static_cast<double>(k + 1) / static_cast<double>(names.size()));
      progress->check();
    }
    rows.push_back(run_one(names[k], input, plc, request, name, cancel));
  }
  return rows;
}

}  // namespace amesh::engines
