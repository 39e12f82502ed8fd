// A refinement session without widgets: the input and the iterations so far (row 0 is the
// input), the meshes kept, the best by the core's rule, and how a running job's rows and result
// join the session. The Refinement panel shows it; tests drive it without clicking.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/document.h"
#include "core/refine/refine.h"

namespace amesh::app {

class RefineSession {
 public:
  // Whether two settings judge a session alike: the same target and boundary policy (the panel's
  // params() leaves the fields of the other kind of target at their defaults).
  static bool same_target(const refine::RefineParams& a, const refine::RefineParams& b);

  // Ends the session (no input).
  void clear();
  // A new session for `input`, judged by `params`' target: row 0 is the core's evaluate_target,
  // with the item's evaluation supplying the measure's values where it has them.
  void start(std::shared_ptr<const Mesh> input, std::shared_ptr<const MeshEvaluation> evaluation,
             const refine::RefineParams& params);
  bool empty() const { return rows_.empty(); }

  // The target the rows are judged by (a new target without a job changes it only by a restart).
  const refine::RefineParams& judged_by() const { return judged_by_; }
  void judge_by(const refine::RefineParams& params) { judged_by_ = params; }
  // The parameters of the last job (the rows after row 0 were made with them).
  const refine::RefineParams& job_params() const { return job_params_; }
  // The parameters that describe the rows: the last job's when there is one, else `current`.
  const refine::RefineParams& describing(const refine::RefineParams& current) const {
    return rows_.size() > 1 ? job_params_ : current;
  }

  // A job from the best mesh: the rows after the best are superseded. `from` is the mesh it
  // starts from (null: the input). False when the best mesh was not kept (too large).
  bool begin_job(const refine::RefineParams& params, std::shared_ptr<const Mesh>* from);
  // The job's iteration 0 (the mesh it starts from, judged by the core).
  void job_input(const refine::Iteration& row);
  // A further row of the job with its mesh; true when it is the new best. Meshes are kept while
  // the session's cells stay under a limit; beyond it only the input and the best stay.
  bool add(const refine::Iteration& row, std::shared_ptr<const Mesh> mesh);
  // The job's end. When auto's other run won (it did not stream), its history replaces the
  // streamed rows; only its best mesh is kept then (replaced() is true).
  void finish(const refine::RefineResult& result, const Mesh& input);

  const std::vector<refine::Iteration>& rows() const { return rows_; }
  const refine::Iteration& row(int k) const { return rows_[static_cast<std::size_t>(k)]; }
  int best() const { return best_; }
  int base() const { return base_; }  // the row the running job's iteration 0 stands for
  bool replaced() const { return replaced_; }
  // Whether the best is in the document (Add best, or a Run's end).
  bool best_added() const { return best_added_; }
  void set_best_added(bool added) { best_added_ = added; }
  std::shared_ptr<const Mesh> mesh(int k) const;
  // Row k's evaluation (computed on first use; null when its mesh was not kept).
  std::shared_ptr<const MeshEvaluation> evaluation(int k);
  // Row k's worst cell by shape (-1 when its mesh was not kept).
  Index worst_cell(int k);
  int cell_dimension() const { return meshes_.empty() || !meshes_.front() ? 3 : meshes_.front()->cell_dimension; }
  // The history as the CLI writes it (refine::history_csv).
  std::string history_csv() const;

 private:
  std::vector<refine::Iteration> rows_;
  std::vector<std::shared_ptr<const Mesh>> meshes_;  // meshes_[0] is the input; null: not kept
  std::vector<std::shared_ptr<const MeshEvaluation>> evaluations_;
  int base_ = 0;
  int best_ = 0;
  bool replaced_ = false;
  bool best_added_ = false;
  refine::RefineParams job_params_;
  refine::RefineParams judged_by_;
};

}  // namespace amesh::app
