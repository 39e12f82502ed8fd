#include "app/refine_session.h"

#include <algorithm>

#include "core/refine/refine_report.h"

namespace amesh::app {
namespace {

// The session's meshes are kept up to this many cells in all (about 2 GB of tetrahedra); beyond,
// the input and the best are kept.
constexpr std::size_t kKeptCells = 40'000'000;

}  // namespace

bool RefineSession::same_target(const refine::RefineParams& a, const refine::RefineParams& b) {
  return a.target.measure == b.target.measure && a.target.threshold == b.target.threshold &&
         a.target.classes == b.target.classes && a.target.min_degree == b.target.min_degree &&
         a.target.also == b.target.also && a.boundary == b.boundary;
}

void RefineSession::clear() {
  rows_.clear();
  meshes_.clear();
  evaluations_.clear();
  base_ = best_ = 0;
  replaced_ = best_added_ = false;
}

void RefineSession::start(std::shared_ptr<const Mesh> input, std::shared_ptr<const MeshEvaluation> evaluation,
                          const refine::RefineParams& params) {
  clear();
  judged_by_ = params;
  if (!input) return;
  const std::vector<double>* values = nullptr;
  if (evaluation && params.target.also.empty() && params.target.classes.empty()) {
    const CellEvaluation& e = evaluation->cells;
    values = params.target.measure == QualityMeasure::Shape      ? &e.shape
             : params.target.measure == QualityMeasure::MinAngle ? &e.min_angle
             : params.target.measure == QualityMeasure::MaxAngle ? &e.max_angle
                                                                 : nullptr;
  }
  refine::Iteration row = refine::evaluate_target(*input, params.target, values);
  row.note = "input";
  rows_.push_back(row);
  meshes_.push_back(std::move(input));
  evaluations_.push_back(std::move(evaluation));
}

bool RefineSession::begin_job(const refine::RefineParams& params, std::shared_ptr<const Mesh>* from) {
  job_params_ = params;
  judged_by_ = params;
  base_ = best_;
  *from = best_ > 0 ? mesh(best_) : nullptr;
  if (best_ > 0 && !*from) return false;
  rows_.resize(static_cast<std::size_t>(best_) + 1);
  meshes_.resize(rows_.size());
  evaluations_.resize(rows_.size());
  return true;
}

void RefineSession::job_input(const refine::Iteration& row) {
  if (base_ == 0 && !rows_.empty()) rows_.front() = row;
}

bool RefineSession::add(const refine::Iteration& row, std::shared_ptr<const Mesh> mesh) {
  refine::Iteration r = row;
  r.iteration = base_ + row.iteration;
  rows_.push_back(r);
  std::size_t kept = 0;
  for (const auto& m : meshes_)
    if (m) kept += m->cell_count();
  meshes_.push_back(kept + (mesh ? mesh->cell_count() : 0) <= kKeptCells ? mesh : nullptr);
  evaluations_.push_back(nullptr);
  // The best so far, by the core's rule (a better worst value or lowest relative value; on a tie,
  // fewer cells missing the target).
  if (!refine::better_iteration(rows_.back(), rows_[static_cast<std::size_t>(best_)], job_params_.target)) return false;
  best_ = static_cast<int>(rows_.size()) - 1;
  meshes_.back() = std::move(mesh);
  best_added_ = false;
  return true;
}

void RefineSession::finish(const refine::RefineResult& result, const Mesh& input) {
  if (result.strategy_used == refine::streamed_strategy(job_params_, input)) return;
  rows_.resize(static_cast<std::size_t>(base_) + 1);
  meshes_.resize(rows_.size());
  evaluations_.resize(rows_.size());
  best_ = base_;
  for (std::size_t k = 1; k < result.history.size(); ++k) {
    refine::Iteration r = result.history[k];
    r.iteration = base_ + static_cast<int>(k);
    rows_.push_back(r);
    const bool is_best = result.changed && k == result.best_iteration;
    meshes_.push_back(is_best ? std::make_shared<const Mesh>(result.mesh) : nullptr);
    evaluations_.push_back(nullptr);
    if (is_best) best_ = r.iteration;
  }
  best_added_ = false;
  replaced_ = true;
}

std::shared_ptr<const Mesh> RefineSession::mesh(int k) const {
  return k >= 0 && k < static_cast<int>(meshes_.size()) ? meshes_[static_cast<std::size_t>(k)] : nullptr;
}

std::shared_ptr<const MeshEvaluation> RefineSession::evaluation(int k) {
  if (!mesh(k)) return nullptr;
  auto& e = evaluations_[static_cast<std::size_t>(k)];
  if (!e) e = evaluate_mesh(*meshes_[static_cast<std::size_t>(k)]);
  return e;
}

Index RefineSession::worst_cell(int k) {
  const auto e = evaluation(k);
  if (!e || e->cells.shape.empty()) return -1;
  return static_cast<Index>(std::min_element(e->cells.shape.begin(), e->cells.shape.end()) - e->cells.shape.begin());
}

std::string RefineSession::history_csv() const { return refine::history_csv(rows_, cell_dimension()); }

}  // namespace amesh::app
