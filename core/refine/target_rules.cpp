// The target's rules for refinement's loop (see refine_detail.h).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/refine/improve.h"
#include "core/refine/refine_detail.h"

namespace amesh::refine::detail {

void stop(RefineResult& result, StopReason why, std::string text) {
  result.stop = why;
  result.reason = std::move(text);
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool misses(double value, QualityMeasure measure, double threshold) {
  if (std::isnan(value)) return true;
  return lower_is_worse(measure) ? value < threshold : value > threshold;
}

// The target's measure and its further bounds, each with its threshold (empty without bounds).
std::vector<Bound> bounds_of(const Target& t) {
  if (t.also.empty() || !t.classes.empty()) return {};
  std::vector<Bound> all{{t.measure, target_threshold(t)}};
  all.insert(all.end(), t.also.begin(), t.also.end());
  return all;
}

// `known`: the objective measure's values of the cells when the caller has them (then no class
// counts unless the target needs the classification).
Evaluated evaluate(const Mesh& mesh, const Target& target, const std::vector<double>* known) {
  Evaluated e;
  const QualityMeasure measure = target_measure(target);
  const bool reuse = known && known->size() == mesh.cell_count();
  const std::vector<double> computed = reuse ? std::vector<double>{} : cell_quality(mesh, measure);
  const std::vector<double>& values = reuse ? *known : computed;
  const QualitySummary s = quality_summary(values, measure);
  const bool classify = !reuse || !target.classes.empty();
  const Classification classification = classify ? classify_cells(mesh) : Classification{};
  e.row.worst = s.worst;
  e.row.cells = mesh.cell_count();
  e.row.vertices = mesh.vertex_count();
  if (classify) e.row.classes = class_counts(classification);
  e.missing.assign(mesh.cell_count(), 0);
  if (target.classes.empty()) {
    const double threshold = target_threshold(target);
    for (std::size_t c = 0; c < values.size(); ++c) e.missing[c] = misses(values[c], measure, threshold) ? 1 : 0;
    if (!target.also.empty()) {
      std::vector<double> relative(values.size());
      for (std::size_t c = 0; c < values.size(); ++c) relative[c] = relative_to_bound(measure, values[c], threshold);
      for (const Bound& b : target.also) {
        const std::vector<double> more = b.measure == measure ? values : cell_quality(mesh, b.measure);
        e.row.also_worst.push_back(quality_summary(more, b.measure).worst);
        for (std::size_t c = 0; c < more.size(); ++c) {
          if (misses(more[c], b.measure, b.threshold)) e.missing[c] = 1;
          relative[c] = std::min(relative[c], relative_to_bound(b.measure, more[c], b.threshold));
        }
      }
      e.row.relative = relative.empty() ? HUGE_VAL : *std::min_element(relative.begin(), relative.end());
    }
  } else {
    for (Index c : filter_cells(classification, target.classes, target.min_degree))
      e.missing[static_cast<std::size_t>(c)] = 1;
  }
  e.row.below = static_cast<std::size_t>(std::count(e.missing.begin(), e.missing.end(), std::uint8_t{1}));
  return e;
}

// a better than b: a better worst value, or the same worst with fewer cells missing the target.
bool better(const Iteration& a, const Iteration& b, QualityMeasure measure) {
  if (!std::isnan(a.relative) && !std::isnan(b.relative)) {
    if (a.relative != b.relative) return a.relative > b.relative;
    return a.below < b.below;
  }
  const double oa = detail::Improver::to_objective(measure, a.worst);
  const double ob = detail::Improver::to_objective(measure, b.worst);
  if (oa > ob) return true;
  return oa == ob && a.below < b.below;
}

bool progressed(const Iteration& now, const Iteration& then, const Target& target) {
  const auto fewer =
      std::max<std::size_t>(1, static_cast<std::size_t>(kStallProgress * static_cast<double>(then.below)));
  if (now.below + fewer <= then.below) return true;
  double a = now.relative, b = then.relative, goal = 1.0;
  if (std::isnan(a) || std::isnan(b)) {
    const QualityMeasure m = target_measure(target);
    a = detail::Improver::to_objective(m, now.worst);
    b = detail::Improver::to_objective(m, then.worst);
    goal = target.classes.empty() ? detail::Improver::to_objective(m, target_threshold(target))
                                  : std::numeric_limits<double>::quiet_NaN();
  }
  if (!(a > b)) return false;
  if (std::isnan(goal) || !(goal > b)) return true;
  return a - b >= kStallProgress * (goal - b);
}

std::string describe(const Iteration& row, QualityMeasure measure) {
  std::ostringstream s;
  s << "worst " << measure_name(measure) << ' ' << std::setprecision(4) << row.worst << ", " << row.below
    << " cells missing the target, " << row.cells << " cells";
  return s.str();
}

namespace {

// A threshold a value can be taken relative to (see relative_to_bound); `what` names it.
void check_bound(QualityMeasure measure, double threshold, const std::string& what) {
  if (!valid_bound(measure, threshold))
    throw InvalidArgumentError("refine: " + what + " (" + std::string(measure_name(measure)) + ") must be " +
                               valid_bound_text(measure));
}

}  // namespace

void check_params(const RefineParams& p) {
  if (p.target.threshold >= 0.0 && !std::isfinite(p.target.threshold))
    throw InvalidArgumentError("refine: the threshold must be a finite number");
  // (A threshold beyond the measure's values, e.g. shape below 3.5, would make every cell miss the
  // target and the loop run to its limits.)
  if (p.target.classes.empty() && p.target.threshold > 0.0)
    check_bound(p.target.measure, p.target.threshold, "the target's threshold");
  if (!p.target.also.empty()) {
    if (!p.target.classes.empty())
      throw InvalidArgumentError("refine: further bounds (also) go with a measure target, not with a class filter");
    check_bound(p.target.measure, target_threshold(p.target), "the target's threshold with further bounds");
    for (std::size_t k = 0; k < p.target.also.size(); ++k) {
      const Bound& b = p.target.also[k];
      check_bound(b.measure, b.threshold, "a further bound");
      // (Two bounds of one measure: one of them is the one that counts, and the other only confuses.)
      if (b.measure == p.target.measure)
        throw InvalidArgumentError("refine: a further bound repeats the target's measure (" +
                                   std::string(measure_name(b.measure)) + "); change the target's threshold instead");
      for (std::size_t j = 0; j < k; ++j)
        if (p.target.also[j].measure == b.measure)
          throw InvalidArgumentError("refine: two further bounds of " + std::string(measure_name(b.measure)));
    }
  }
  // (A class target judges by its classes alone: a threshold beside it would be ignored.)
  if (!p.target.classes.empty() && p.target.threshold >= 0.0)
    throw InvalidArgumentError("refine: a class target takes no threshold (the classes decide which cells miss it)");
  if (!p.target.classes.empty() && !(p.target.min_degree >= 0.0 && p.target.min_degree <= 100.0))
    throw InvalidArgumentError("refine: the minimum class degree must lie in 0..100 %");
  if (p.max_iterations < 0) throw InvalidArgumentError("refine: the number of iterations must not be negative");
  if (!(p.time_limit >= 0.0 && p.time_limit <= 1e9))
    throw InvalidArgumentError("refine: the time limit must lie in 0..1e9 s (0: none)");
  if (!(p.max_growth >= 1.0) || !std::isfinite(p.max_growth))
    throw InvalidArgumentError("refine: the cell growth limit must be at least 1");
}

}  // namespace amesh::refine::detail
