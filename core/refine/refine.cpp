#include "core/refine/refine.h"

#include "core/engines/worker_process.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/refine/improve.h"
#include "core/refine/refine_detail.h"
#include "core/refine/transfer.h"
#include "core/topology.h"

namespace amesh::refine {

using namespace detail;

std::string_view stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::TargetMet:
      return "target-met";
    case StopReason::InputMeetsTarget:
      return "input-meets-target";
    case StopReason::IterationLimit:
      return "iteration-limit";
    case StopReason::TimeLimit:
      return "time-limit";
    case StopReason::GrowthLimit:
      return "growth-limit";
    case StopReason::NoOperation:
      return "no-operation";
    case StopReason::Stalled:
      return "stalled";
    case StopReason::EngineUnusable:
      return "engine-unusable";
    case StopReason::EngineFailed:
      return "engine-failed";
    case StopReason::EngineNoGain:
      return "engine-no-gain";
  }
  return "?";
}

std::string_view boundary_policy_name(BoundaryPolicy policy) {
  switch (policy) {
    case BoundaryPolicy::Keep:
      return "keep";
    case BoundaryPolicy::Shape:
      return "shape";
    case BoundaryPolicy::Free:
      return "free";
  }
  return "keep";
}

BoundaryPolicy parse_boundary_policy(std::string_view name) {
  if (name == "keep") return BoundaryPolicy::Keep;
  if (name == "shape") return BoundaryPolicy::Shape;
  if (name == "free") return BoundaryPolicy::Free;
  throw InvalidArgumentError("unknown boundary policy '" + std::string(name) + "' (keep, shape or free)");
}

std::string_view strategy_name(Strategy strategy) {
  switch (strategy) {
    case Strategy::Improve:
      return "improve";
    case Strategy::Thesis:
      return "thesis";
    case Strategy::Engine:
      return "engine";
    case Strategy::Combined:
      return "combined";
    case Strategy::Auto:
      return "auto";
  }
  return "improve";
}

Strategy parse_strategy(std::string_view name) {
  if (name == "improve") return Strategy::Improve;
  if (name == "thesis") return Strategy::Thesis;
  if (name == "engine") return Strategy::Engine;
  if (name == "combined") return Strategy::Combined;
  if (name == "auto") return Strategy::Auto;
  throw InvalidArgumentError("unknown refinement strategy '" + std::string(name) +
                             "' (auto, improve, combined, engine or thesis)");
}

std::vector<std::uint8_t> cells_missing(const Mesh& mesh, const Target& target) {
  return evaluate(mesh, target).missing;
}
Iteration evaluate_target(const Mesh& mesh, const Target& target, const std::vector<double>* values) {
  return evaluate(mesh, target, values).row;
}
bool better_iteration(const Iteration& a, const Iteration& b, const Target& target) {
  return better(a, b, target_measure(target));
}

namespace {

// The input's checks: the kind of mesh, its cells, the strategy against the boundary policy, the
// orientation. Returns whether every cell is negatively oriented (it is then refined as its mirror).
bool check_input(const Mesh& input, const RefineParams& params, const std::string& name) {
  validate(input, name);
  check_params(params);
  if (!((input.dimension == 2 && input.cell_dimension == 2) || (input.dimension == 3 && input.cell_dimension == 3)))
    throw InvalidMeshError(name + ": refinement needs triangles in the plane or tetrahedra (this mesh has " +
                           std::string(cell_kind_plural(input.cell_dimension)) + " in R^" +
                           std::to_string(input.dimension) + ")");
  if (input.cell_count() == 0) throw InvalidMeshError(name + ": the mesh has no cells");
  const bool uses_engine = params.strategy == Strategy::Engine || params.strategy == Strategy::Combined;
  if (uses_engine && input.dimension == 2 && params.boundary == BoundaryPolicy::Keep)
    throw InvalidArgumentError(
        "refine: the " + std::string(strategy_name(params.strategy)) +
        " strategy in 2D (CGAL's Delaunay refinement) splits boundary edges, which the boundary policy keep forbids; "
        "use the policy shape (the domain's geometry stays) or free");
  const OrientationCount orientation = count_orientations(input);
  if (orientation.mixed()) {
    std::size_t first = 0;
    const bool minority_negative = orientation.negative <= orientation.positive;
    for (std::size_t c = 0; c < input.cell_count(); ++c) {
      const int o = cell_orientation(input, c);
      if ((minority_negative && o < 0) || (!minority_negative && o > 0)) {
        first = c;
        break;
      }
    }
    throw InvalidMeshError(name + ": " + std::to_string(std::min(orientation.negative, orientation.positive)) + " of " +
                           std::to_string(input.cell_count()) + " cells are inverted (cell " + std::to_string(first) +
                           " is the first); refinement needs a consistently oriented mesh");
  }
  return orientation.consistently_flipped();
}

// One run of refinement's loop with one strategy: evaluate, apply the strategy's operation to the
// cells missing the target, evaluate again, keep the best mesh seen, until the target is met or
// a limit or a stall ends it.
class Run {
 public:
  // `engine_or_nothing`: auto's second run, after local improvement alone: an engine pass that
  // cannot be used ends it (what would follow is the first run again).
  Run(const Mesh& input, const RefineParams& params, Progress* progress, bool flipped, Clock::time_point start,
      bool engine_or_nothing = false)
      : engine_or_nothing_(engine_or_nothing),
        input_(input),
        params_(params),
        target_(params.target),
        progress_(progress),
        start_(start),
        measure_(target_measure(params.target)),
        max_cells_(static_cast<std::size_t>(std::ceil(params.max_growth * static_cast<double>(input.cell_count())))),
        cancel_(progress ? progress->cancel_flag() : nullptr),
        strategy_(params.strategy),
        bounds_(bounds_of(params.target)),
        work_(input) {
    result_.strategy_used = params.strategy;
    if (flipped) {
      flip_cells(work_);
      result_.flipped_input = true;
      result_.warnings.push_back(
          "every cell is negatively oriented: refined as its mirror, returned with the input's orientation");
    }
    // Dihedral-angle targets on tetrahedra: local improvement with the shape objective first, the
    // target's angle from its best mesh once that stalls. The angle alone is a poor guide from a
    // bad mesh (it sees one edge of a cell; the shape sees all of it): on the shared elephant, min
    // dihedral 30 as the objective throughout reached 16.3 degrees, shape first then the angle 23.9.
    const bool shape_first = input.dimension == 3 && target_.classes.empty() && measure_info(target_.measure).angle;
    // With further bounds the objective is the lowest value relative to them all (1: all met).
    objective_ = shape_first ? QualityMeasure::Shape : measure_;
    requeue_ = requeue_for(objective_);
  }

  RefineResult run() {
    progress_stage(progress_, "evaluating the input");
    current_ = evaluate(work_, target_);
    current_.row.iteration = 0;
    current_.row.note = "input";
    current_.row.seconds = seconds_since(start_);
    result_.history.push_back(current_.row);
    if (params_.on_iteration) params_.on_iteration(current_.row, nullptr);
    best_row_ = current_.row;
    best_ = work_;
    if (strategy_ == Strategy::Improve) improver_ = make_improver(work_);
    stop(result_, StopReason::IterationLimit, "the iteration limit was reached");
    for (int it = 1; it <= params_.max_iterations; ++it)
      if (!iteration(it)) break;
    if (current_.row.below == 0 && best_row_.below == 0) stop(result_, StopReason::TargetMet, "the target is met");
    finish();
    return std::move(result_);
  }

 private:
  // What one iteration made: the new mesh, how many operations, a note for the history.
  struct Made {
    Mesh next;
    std::size_t operations = 0;
    std::string note;
  };

  bool time_up() const { return params_.time_limit > 0.0 && seconds_since(start_) >= params_.time_limit; }
  // Seconds an engine may still take (0: no limit; a small positive number once the time is up).
  double time_left() const {
    return params_.time_limit > 0.0 ? std::max(1e-3, params_.time_limit - seconds_since(start_)) : 0.0;
  }

  std::unique_ptr<detail::Improver> make_improver(const Mesh& m) const {
    return detail::Improver::make(m, objective_, params_.boundary, params_.insertion, max_cells_,
                                  objective_ == measure_ ? bounds_ : std::vector<Bound>{});
  }

  double requeue_for(QualityMeasure o) const {
    if (!target_.classes.empty() || o != measure_) return -HUGE_VAL;
    return bounds_.empty() ? detail::Improver::to_objective(measure_, target_threshold(target_)) : 1.0;
  }

  // Iteration `it`; false when the loop ends (result_'s reason set).
  bool iteration(int it) {
    // (A restart's forced operation may meet the target by itself: its mesh is judged first, as
    // this iteration's.)
    if (current_.row.below == 0 && restart_note_.empty()) {
      stop(result_, StopReason::TargetMet, "the target is met");
      return false;
    }
    progress_check(progress_);
    if (time_up()) {
      stop(result_, StopReason::TimeLimit, "the time limit was reached");
      return false;
    }
    if (progress_)
      progress_->stage("iteration " + std::to_string(it) + "/" + std::to_string(std::max(1, params_.max_iterations)) +
                       ": " + describe(current_.row, measure_));
    const auto t0 = Clock::now();
    Made made;
    // Combined: the engine's pass first, local improvement from the better of its result and the input.
    const bool engine_pass = strategy_ == Strategy::Engine || (strategy_ == Strategy::Combined && !improver_);
    if (engine_pass) {
      if (!engine_operation(made)) return false;
    } else if (strategy_ == Strategy::Thesis) {
      if (!thesis_operation(it, made)) return false;
    } else {
      improve_operation(made);
    }
    return judge(it, std::move(made), engine_pass, t0);
  }

  bool engine_operation(Made& made) {
    try {
      try {
        made.next = engine_step(work_, params_, max_cells_, cancel_, &made.note, time_left());
      } catch (const InvalidMeshError& e) {
        // (An engine that cannot take this mesh, e.g. cgal2d refusing features too small to
        // refine to, is as unusable as one that fails.)
        throw engines::EngineError(e.what());
      }
      made.operations = made.next.cell_count() != work_.cell_count() || made.next.points != work_.points ? 1 : 0;
    } catch (const engines::TimeLimitError&) {
      stop(result_, StopReason::TimeLimit, "the time limit was reached in the engine's pass (the engine was stopped)");
      return false;
    } catch (const engines::WorkerError&) {
      throw;  // (the worker could not run or was stopped from outside: not the engine's verdict on the mesh)
    } catch (const engines::EngineError& e) {
      if (strategy_ == Strategy::Engine || engine_or_nothing_) {
        stop(result_, StopReason::EngineUnusable, std::string("the engine's pass is not usable: ") + e.what());
        if (engine_or_nothing_) result_.warnings.push_back(result_.reason);
        return false;
      }
      result_.warnings.push_back(std::string("the engine's pass is not usable, local improvement only: ") + e.what());
      made.next = work_;
      made.operations = 1;  // not an end: the improvement follows
      made.note = "engine pass failed";
    }
    return true;
  }

  bool thesis_operation(int it, Made& made) {
    try {
      made.next = thesis_step(work_, current_.missing, params_.engine, cancel_, time_left());
    } catch (const engines::TimeLimitError&) {
      stop(result_, StopReason::TimeLimit,
           "the time limit was reached in the engine's remeshing (the engine was stopped)");
      return false;
    } catch (const engines::WorkerError&) {
      throw;
    } catch (const engines::EngineError& e) {
      // The engine may fail on the inserted points (TetGen with points close to the facets):
      // the best mesh so far stands.
      stop(result_, StopReason::EngineFailed, "the engine failed in iteration " + std::to_string(it) + ": " + e.what());
      return false;
    }
    made.operations = current_.row.below;
    made.note = "inserted " + std::to_string(current_.row.below) + " barycentres, remeshed";
    return true;
  }

  void improve_operation(Made& made) {
    const auto stats =
        improver_->pass(current_.missing, requeue_, [&] { return (cancel_ && cancel_->load()) || time_up(); });
    progress_check(progress_);
    made.operations = stats.operations() + (restart_note_.empty() ? 0 : 1);
    made.note = restart_note_.empty() ? stats.note() : restart_note_ + "; " + stats.note();
    restart_note_.clear();
    made.next = improver_->mesh();
  }

  // The iteration's row into the history, the best kept, the next mesh to work on; false when
  // the loop ends.
  bool judge(int it, Made made, bool engine_pass, Clock::time_point t0) {
    Evaluated e = evaluate(made.next, target_);
    e.row.iteration = it;
    e.row.seconds = seconds_since(t0);
    e.row.operations = made.operations;
    e.row.note = made.note;
    result_.history.push_back(e.row);
    if (progress_) progress_->set(static_cast<double>(it) / std::max(1, params_.max_iterations));
    const bool publish = params_.publish && progress_ && progress_->wants_results();
    if (publish || params_.on_iteration) {
      auto shared = std::make_shared<const Mesh>(made.next);
      if (publish) progress_->publish("iteration " + std::to_string(it), shared);
      if (params_.on_iteration) params_.on_iteration(e.row, shared);
    }
    const bool improved = better(e.row, best_row_, measure_);
    if (improved) {
      best_row_ = e.row;
      best_ = made.next;
      result_.best_iteration = static_cast<std::size_t>(it);
    }
    if (strategy_ == Strategy::Thesis) {
      // The thesis' method goes on from its own result, better or not.
      work_ = std::move(made.next);
    } else if (engine_pass) {
      if (improved) work_ = std::move(made.next);
      if (strategy_ == Strategy::Engine && !improved) {
        stop(result_, StopReason::EngineNoGain, "another engine pass does not improve the mesh");
        current_ = std::move(e);
        return false;
      }
      if (strategy_ == Strategy::Combined) {
        // Go on from the better of the two, whichever it is.
        improver_ = make_improver(work_);
        current_ = improved ? std::move(e) : evaluate(work_, target_);
        return true;
      }
    }
    current_ = std::move(e);
    return decide(it, made.operations, engine_pass);
  }

  // After an iteration of local improvement (or the thesis' or engine's): the next phase, or an end.
  bool decide(int it, std::size_t operations, bool engine_pass) {
    // The shape phase ends when it stalls (nothing to do, three iterations without a better mesh,
    // or a stall by the rules below): the target's own measure goes on from the best mesh.
    // (Going back to shape when the angle stalls, up to five times, gained nothing there.)
    if (objective_ != measure_ && improver_ &&
        (operations == 0 || static_cast<std::size_t>(it) >= result_.best_iteration + 3) && next_phase(it))
      return true;
    if (operations == 0) {
      if (restart(it)) return true;
      stop(result_, StopReason::NoOperation, "no operation improves the cells that miss the target");
      return false;
    }
    // Operations that lift neither the worst cell nor the count missing the target for this
    // many iterations end the run (the two-region cylinder at shape 0.6 ran 49 iterations past
    // its best). Not for the engine's passes, each of which is judged on its own. A restart (see
    // restart) that has not yet gained gets fewer: its gains came within 1 to 8 iterations.
    const std::size_t window =
        restarts_ > 0 && result_.best_iteration <= phase_start_ ? kRestartIterations : kStallIterations;
    if (!engine_pass && strategy_ != Strategy::Thesis &&
        static_cast<std::size_t>(it) >= std::max(result_.best_iteration, phase_start_) + window) {
      if (next_phase(it) || restart(it)) return true;
      std::string why = "the last " + std::to_string(window) +
                        " iterations improved neither the worst cell nor the count missing the target";
      if (restarts_ > 0) why += " (after " + std::to_string(restarts_) + " restarts from the best mesh)";
      stop(result_, StopReason::Stalled, why);
      return false;
    }
    // Nor do iterations that creep: better each time, yet by little (a house-shaped mesh under keep
    // crept from 29.9999 to 30.0000 degrees in 25 iterations, 12 s, until the iteration limit).
    if (!engine_pass && strategy_ != Strategy::Thesis &&
        static_cast<std::size_t>(it) >= phase_start_ + kStallIterations) {
      const Iteration* then = nullptr;
      for (auto row = result_.history.rbegin(); row != result_.history.rend() && !then; ++row)
        if (row->iteration == it - static_cast<int>(kStallIterations)) then = &*row;
      if (then && !progressed(current_.row, *then, target_)) {
        if (next_phase(it) || restart(it)) return true;
        std::ostringstream s;
        s << "the last " << kStallIterations << " iterations took the worst cell less than "
          << static_cast<int>(kStallProgress * 100) << " % of the way to the target and the cells missing it "
          << "down by less than " << static_cast<int>(kStallProgress * 100) << " %";
        if (restarts_ > 0) s << " (after " << restarts_ << " restarts from the best mesh)";
        stop(result_, StopReason::Stalled, s.str());
        return false;
      }
    }
    if (current_.row.cells >= max_cells_) {
      stop(result_, StopReason::GrowthLimit, "the cell growth limit was reached");
      return false;
    }
    return true;
  }

  // Local improvement has stalled (or ended) in the shape phase: the target's own measure goes on
  // from the best mesh (true), or there is no next phase (false). (A stall there used to end the
  // run without trying the target's measure: the slanted prism under keep stopped at 13.82
  // degrees, 22.49 with it.)
  bool next_phase(int it) {
    if (!improver_ || objective_ == measure_ || time_up()) return false;
    objective_ = measure_;
    requeue_ = requeue_for(objective_);
    phase_start_ = static_cast<std::size_t>(it);
    work_ = best_;
    improver_ = make_improver(work_);
    current_ = evaluate(work_, target_);
    return true;
  }

  // Local improvement has stalled in the target's own measure (an angle, on tetrahedra): it goes
  // on from the best mesh with one operation at its worst cells forced, worse at once (an
  // interior vertex contracted or a face flipped: Improver::force_operation), and only a mesh
  // better than the best counts. A restart that gains nothing is followed by the next option from
  // the same best mesh, up to kTriesPerBest of them; a run restarts at most kRestarts times, and
  // only while at most kFewMissing cells miss the target: one vertex is what holds a few cells
  // back, not hundreds (the slanted prism under keep stalls with 818 missing; three restarts
  // there cost 12 s and gained nothing). Measured: the shared elephant under keep at 35 degrees
  // with max 140 and shape 0.3 stalled at 33.16, and one contraction of the vertex in the fan at
  // its worst boundary edge took it to 34.94 at once, a later one to 35; the slanted prism under
  // shape at 38 stalled at 37.98, two cells too many at two edges, and met it.
  static constexpr std::size_t kRestartIterations = 8;
  bool restart(int it) {
    constexpr int kRestarts = 20, kTriesPerBest = 6;
    constexpr std::size_t kFewMissing = 50;
    if (!improver_ || objective_ != measure_ || strategy_ == Strategy::Thesis || time_up() || restarts_ >= kRestarts ||
        !bounds_min_angle(target_) || best_row_.below > kFewMissing || best_row_.below == 0 ||
        it >= params_.max_iterations || best_.dimension != 3 || best_.cell_dimension != 3)
      return false;
    if (result_.best_iteration != restarted_from_) {
      restarted_from_ = result_.best_iteration;
      tries_ = 0;
    } else if (++tries_ >= kTriesPerBest) {
      return false;
    }
    auto fresh = make_improver(best_);
    std::string what;
    if (!fresh->force_operation(static_cast<std::size_t>(tries_), &what)) return false;
    ++restarts_;
    improver_ = std::move(fresh);
    phase_start_ = static_cast<std::size_t>(it);
    current_ = evaluate(improver_->mesh(), target_);
    restart_note_ = "restart from iteration " + std::to_string(result_.best_iteration) + ": " + what;
    return true;
  }

  // The bounds the kept boundary sets, the result's mesh and its reason.
  void finish() {
    if (improver_ && params_.boundary == BoundaryPolicy::Keep) {
      // (The bounds in the target's measure: an improver of the shape phase judges by shape.)
      if (objective_ != measure_ || !bounds_.empty())
        improver_ = detail::Improver::make(best_, measure_, params_.boundary, params_.insertion, max_cells_);
      const double bound = improver_->face_bound(&result_.bound_face);
      if (bound < HUGE_VAL) result_.boundary_bound = lower_is_worse(measure_) ? bound : -bound;
      const double angle = improver_->angle_bound(&result_.angle_bound_at, &result_.angle_bound_reason);
      if (angle < HUGE_VAL) result_.angle_bound = angle;
    }
    if (bounds_min_angle(target_) && best_row_.below > 0 && params_.boundary != BoundaryPolicy::Free) {
      const auto judge = detail::Improver::make(best_, QualityMeasure::MinAngle, params_.boundary, false, max_cells_);
      const double share = judge->fan_limit(&result_.fan_limit_at, &result_.fan_limit_cells, &result_.fan_limit_angle);
      if (share < HUGE_VAL) result_.fan_limit = share;
    }
    result_.changed = result_.best_iteration > 0;
    result_.target_met = best_row_.below == 0;
    if (result_.changed) {
      result_.mesh = std::move(best_);
      if (result_.flipped_input) flip_cells(result_.mesh);
    } else {
      result_.mesh = input_;
      if (result_.history.front().below == 0) {
        stop(result_, StopReason::InputMeetsTarget, "the input already meets the target");
      } else {
        result_.reason = "nothing improved the worst cell (" + result_.reason + "); the input is returned unchanged";
      }
    }
    result_.seconds = seconds_since(start_);
  }

  bool engine_or_nothing_;
  const Mesh& input_;
  const RefineParams& params_;
  const Target& target_;
  Progress* progress_;
  Clock::time_point start_;
  QualityMeasure measure_;
  std::size_t max_cells_;
  const CancelFlag* cancel_;
  Strategy strategy_;
  std::vector<Bound> bounds_;
  QualityMeasure objective_ = QualityMeasure::Shape;
  double requeue_ = 0.0;
  std::size_t phase_start_ = 0;            // (the angle phase after the shape phase counts its stall anew)
  int restarts_ = 0, tries_ = 0;           // (see restart)
  std::size_t restarted_from_ = SIZE_MAX;  // the best iteration the last restart went on from
  std::string restart_note_;               // for the next iteration's row
  std::unique_ptr<detail::Improver> improver_;
  Mesh work_, best_;
  Evaluated current_;
  Iteration best_row_;
  RefineResult result_;
};

}  // namespace

static RefineResult refine_one(const Mesh& input, const RefineParams& params, Progress* progress,
                               const std::string& name, bool engine_or_nothing = false) {
  const auto start = Clock::now();
  const bool flipped = check_input(input, params, name);
  return Run(input, params, progress, flipped, start, engine_or_nothing).run();
}

// Auto's choice between improve alone (a) and the engine then improve (b), with a note.
static RefineResult pick_better(RefineResult a, RefineResult b, const Target& target, const std::string& engine) {
  const QualityMeasure measure = target_measure(target);
  const Iteration& ra = a.history[a.best_iteration];
  const Iteration& rb = b.history[b.best_iteration];
  std::ostringstream note;
  auto relative = [](const Iteration& r) {
    std::ostringstream t;
    if (!std::isnan(r.relative)) t << std::setprecision(4) << ", relative " << r.relative;
    return t.str();
  };
  note << std::setprecision(4) << "improve alone reached " << measure_name(measure) << ' ' << ra.worst << relative(ra)
       << " (" << ra.below << " missing), " << engine << " first then improve " << rb.worst << relative(rb) << " ("
       << rb.below << " missing)";
  const double seconds = a.seconds + b.seconds;
  // (With further bounds the rows are judged by their lowest relative values.)
  const bool engine_won = better(rb, ra, measure);
  // When the engine's pass could not be used, the second run was local improvement alone: say so.
  std::string unusable;
  for (const std::string& w : b.warnings)
    if (w.rfind("the engine's pass is not usable", 0) == 0) unusable = w;
  if (!unusable.empty()) note << " (" << unusable << ")";
  RefineResult winner = engine_won ? std::move(b) : std::move(a);
  winner.strategy_used = engine_won ? Strategy::Combined : Strategy::Improve;
  winner.warnings.push_back(note.str() + ": the " + std::string(strategy_name(winner.strategy_used)) +
                            " result is returned");
  winner.seconds = seconds;
  return winner;
}

Strategy streamed_strategy(const RefineParams& params, const Mesh& input) {
  if (params.strategy != Strategy::Auto) return params.strategy;
  // (2D under keep: Delaunay refinement would split boundary edges.)
  const bool triangles = input.dimension == 2 && input.cell_dimension == 2;
  return triangles && params.boundary != BoundaryPolicy::Keep ? Strategy::Combined : Strategy::Improve;
}

RefineResult refine(const Mesh& input, const RefineParams& params, Progress* progress, const std::string& name) {
  if (params.strategy != Strategy::Auto) return refine_one(input, params, progress, name);
  RefineParams p = params;
  p.strategy = Strategy::Improve;
  const bool tetrahedra = input.dimension == 3 && input.cell_dimension == 3;
  const Strategy first_choice = streamed_strategy(params, input);
  if (!tetrahedra && first_choice != Strategy::Combined) return refine_one(input, p, progress, name);
  // The second of auto's two runs: without streaming, in the time the first left (none: no run).
  auto second_run = [&](const RefineResult& first, Strategy strategy,
                        const char* stage) -> std::optional<RefineResult> {
    RefineParams q = p;
    q.strategy = strategy;
    q.on_iteration = nullptr;
    q.publish = false;
    if (q.time_limit > 0) q.time_limit = std::max(0.0, q.time_limit - first.seconds);
    if (params.time_limit > 0 && q.time_limit <= 0) return std::nullopt;
    Progress second = progress_part(progress, 0.5, 1.0);
    if (progress) second.stage(stage);
    return refine_one(input, q, progress ? &second : nullptr, name, strategy == Strategy::Combined);
  };
  // The first run streams; it is the result when it meets the target, otherwise the other is
  // run too and the better returned (pick_better takes improve's result first).
  auto two_runs = [&](Strategy first_strategy, Strategy other, const char* met, const char* stage, const char* engine) {
    p.strategy = first_strategy;
    Progress first = progress_part(progress, 0.0, 0.5);
    RefineResult a = refine_one(input, p, progress ? &first : nullptr, name);
    if (a.target_met) {
      a.strategy_used = first_strategy;
      a.warnings.push_back(met);
      return a;
    }
    std::optional<RefineResult> b = second_run(a, other, stage);
    if (!b) return a;
    if (b->stop == StopReason::EngineUnusable) {
      // (Going on without the engine's pass would repeat the first run.)
      a.strategy_used = first_strategy;
      a.warnings.push_back("auto: the run with " + std::string(engine) + "'s pass first ended at once (" +
                           b->warnings.back() + "): the improve result is returned");
      a.seconds += b->seconds;
      return a;
    }
    return first_strategy == Strategy::Improve ? pick_better(std::move(a), std::move(*b), params.target, engine)
                                               : pick_better(std::move(*b), std::move(a), params.target, engine);
  };
  // Triangles: Delaunay refinement then improve first: it meets an angle target at once where it
  // can (local improvement alone rarely does on a graded mesh, and takes seconds to fail).
  if (first_choice == Strategy::Combined)
    return two_runs(Strategy::Combined, Strategy::Improve,
                    "auto: Delaunay refinement then improve met the target; improve alone was not tried",
                    "trying local improvement alone", "Delaunay refinement");
  // Tetrahedra: local improvement alone first, then after the engine's pass (TetGen -r); neither
  // wins everywhere.
  return two_runs(Strategy::Improve, Strategy::Combined,
                  "auto: local improvement met the target; TetGen's refinement first was not tried",
                  "trying TetGen's refinement first", "TetGen");
}

}  // namespace amesh::refine
