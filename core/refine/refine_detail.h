// What refinement's loop (refine.cpp) is built from, shared by the files of core/refine: the
// target's rules (which cells miss it, which row is better, valid parameters: target_rules.cpp)
// and the remeshing passes (the thesis' barycentres, the engines' refinement: engine_steps.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/engines/mesher.h"
#include "core/refine/refine.h"
#include "core/refine/refine_report.h"

namespace amesh::refine::detail {

using Clock = std::chrono::steady_clock;

// Iterations without a better mesh after which a run of local improvement ends.
inline constexpr std::size_t kStallIterations = 10;

// Ends the loop's account: why (for front ends) and in words.
void stop(RefineResult& result, StopReason why, std::string text);
double seconds_since(Clock::time_point t);
// Whether a value misses a bound (NaN always does).
bool misses(double value, QualityMeasure measure, double threshold);
// The target's measure and its further bounds, each with its threshold (empty without bounds).
std::vector<Bound> bounds_of(const Target& t);

// The state of one mesh for the history: worst, missing cells, class counts.
struct Evaluated {
  Iteration row;
  std::vector<std::uint8_t> missing;
};
// `known`: the objective measure's values of the cells when the caller has them (then no class
// counts unless the target needs the classification).
Evaluated evaluate(const Mesh& mesh, const Target& target, const std::vector<double>* known = nullptr);
// a better than b: a better worst value (or lowest relative value with bounds), or the same with
// fewer cells missing the target.
bool better(const Iteration& a, const Iteration& b, QualityMeasure measure);
std::string describe(const Iteration& row, QualityMeasure measure);
// Whether `now` made real progress since `then` (kStallIterations before it): its worst value
// closer to the target by at least kStallProgress of the distance `then` had to it (any gain for a
// class target), or at least kStallProgress (and one) fewer cells missing the target. Runs that
// creep by less end as stalled.
inline constexpr double kStallProgress = 0.02;
bool progressed(const Iteration& now, const Iteration& then, const Target& target);
// Refuses parameters the loop cannot use (InvalidArgumentError).
void check_params(const RefineParams& p);

// The thesis' iteration: barycentres of the cells missing the target inserted, the domain
// remeshed by an engine with its boundary kept. `time_left`: seconds the engine may take (0: no
// limit; an engine in a worker process is stopped then, engines::TimeLimitError).
Mesh thesis_step(const Mesh& mesh, const std::vector<std::uint8_t>& missing, const std::string& engine_name,
                 const CancelFlag* cancel, double time_left = 0.0);
// The engine's refinement of the mesh; `limit`: the cells allowed (the growth limit over the
// refinement's input), `time_left` as for thesis_step. Throws EngineError when its result breaks
// the boundary policy.
Mesh engine_step(const Mesh& mesh, const RefineParams& params, std::size_t limit, const CancelFlag* cancel,
                 std::string* note, double time_left = 0.0);

}  // namespace amesh::refine::detail
