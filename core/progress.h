// The progress channel: long functions (image pipeline stages, engine phases and refinement
// passes, evaluation, reading and writing large files) report a stage name and a fraction, poll
// for cancellation and may hand out intermediate results, all through this one small object.
// A null Progress* means "nobody listens": every helper below accepts it.
//
// A Progress covers the range [from, to] of its listener's bar; `part` makes a child for a
// sub-range, so a function that calls three stages gives each a third without knowing who
// listens. Reports are throttled (at most one every 1/20 s per listener, plus every stage change)
// and may come from any thread; the listener is called on the reporting thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "core/errors.h"

namespace amesh {

struct Mesh;

// Thrown by check() when the user cancelled.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

using CancelFlag = std::atomic<bool>;

// Throws Cancelled when the flag is set.
inline void check_cancel(const CancelFlag* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

class Progress {
 public:
  // stage, fraction of the whole job in [0, 1] (negative: unknown, the stage is running)
  using Listener = std::function<void(const std::string& stage, double fraction)>;
  // an intermediate result of an iterative algorithm (e.g. a refinement pass): label and mesh
  using Publisher = std::function<void(const std::string& label, std::shared_ptr<const Mesh> mesh)>;

  Progress() = default;
  explicit Progress(Listener listener, const CancelFlag* cancel = nullptr, Publisher publisher = {});

  // A child covering [from, to] of this one's range (fractions of this range).
  Progress part(double from, double to) const;
  // Starts a stage: reports `name` at the start of this range.
  void stage(std::string_view name);
  // Starts a stage and returns the child covering [from, to] of this range for it.
  Progress stage(std::string_view name, double from, double to);
  // Starts a stage whose length nobody knows (an engine in a child process): the listener gets a
  // negative fraction and shows a busy bar until the next report.
  void stage_of_unknown_length(std::string_view name);
  // Reports `fraction` (0..1) of this range in the current stage (throttled).
  void set(double fraction);
  // Reports done / total.
  void set(std::size_t done, std::size_t total) {
    set(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
  }

  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  // Throws Cancelled when cancelled.
  void check() const {
    if (cancelled()) throw Cancelled();
  }
  const CancelFlag* cancel_flag() const { return cancel_; }
  bool listening() const { return shared_ && shared_->listener; }

  // Hands out an intermediate result (no-op when nobody listens for them).
  void publish(const std::string& label, std::shared_ptr<const Mesh> mesh) const;
  bool wants_results() const { return shared_ && shared_->publisher; }

 private:
  struct Shared {
    Listener listener;
    Publisher publisher;
    std::string stage;
    std::chrono::steady_clock::time_point last{};
    double last_fraction = -1;
    std::mutex mutex;  // reports may come from worker threads of a parallel loop
  };
  void emit_report(double global, bool force);
  std::shared_ptr<Shared> shared_;
  const CancelFlag* cancel_ = nullptr;
  double from_ = 0, to_ = 1;
  std::string prefix_;
};

// Null-safe helpers for functions that take `Progress*`.
inline void progress_stage(Progress* p, std::string_view name) {
  if (p) p->stage(name);
}
inline void progress_set(Progress* p, double fraction) {
  if (p) p->set(fraction);
}
inline void progress_check(const Progress* p) {
  if (p) p->check();
}
inline Progress progress_part(const Progress* p, double from, double to) { return p ? p->part(from, to) : Progress(); }

}  // namespace amesh
