#include "core/progress.h"

#include <algorithm>

namespace amesh {

Progress::Progress(Listener listener, const CancelFlag* cancel, Publisher publisher)
    : shared_(std::make_shared<Shared>()), cancel_(cancel) {
  shared_->listener = std::move(listener);
  shared_->publisher = std::move(publisher);
}

Progress Progress::part(double from, double to) const {
  Progress child = *this;
  from = std::clamp(from, 0.0, 1.0);
  to = std::clamp(to, from, 1.0);
  child.from_ = from_ + (to_ - from_) * from;
  child.to_ = from_ + (to_ - from_) * to;
  return child;
}

void Progress::stage(std::string_view name) {
  if (!shared_) return;
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->stage.assign(name);
  }
  emit_report(from_, true);
}

void Progress::stage_of_unknown_length(std::string_view name) {
  if (!shared_ || !shared_->listener) return;
  const std::lock_guard lock(shared_->mutex);
  shared_->stage.assign(name);
  shared_->last = std::chrono::steady_clock::now();
  shared_->listener(shared_->stage, -1.0);
}

Progress Progress::stage(std::string_view name, double from, double to) {
  Progress child = part(from, to);
  child.stage(name);
  return child;
}

void Progress::set(double fraction) {
  if (!shared_) return;
  emit_report(from_ + (to_ - from_) * std::clamp(fraction, 0.0, 1.0), false);
}

void Progress::emit_report(double global, bool force) {
  Shared& s = *shared_;
  if (!s.listener) return;
  std::unique_lock lock(s.mutex, std::defer_lock);
  if (force) {
    lock.lock();
  } else if (!lock.try_lock()) {
    return;  // another thread is reporting right now
  }
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - s.last < std::chrono::milliseconds(50) && global < 1.0) return;
  // Never backwards within a stage (parallel parts may report out of order).
  if (global < s.last_fraction) {
    if (!force) return;
    global = s.last_fraction;  // a new stage does not move the bar back
  }
  s.last = now;
  s.last_fraction = global;
  s.listener(s.stage, global);
}

void Progress::publish(const std::string& label, std::shared_ptr<const Mesh> mesh) const {
  if (shared_ && shared_->publisher) shared_->publisher(label, std::move(mesh));
}

}  // namespace amesh
