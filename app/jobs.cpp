#include "app/jobs.h"

#include <QtConcurrent/QtConcurrentRun>

#include <chrono>
#include <new>

namespace amesh::app {

JobRunner::JobRunner(QObject* parent) : QObject(parent), watcher_(new QFutureWatcher<Outcome>(this)) {
  connect(watcher_, &QFutureWatcher<Outcome>::finished, this, &JobRunner::on_finished);
}

JobRunner::~JobRunner() {
  cancel();
  wait();
}

bool JobRunner::start(const QString& title, Work work) {
  if (running_) return false;
  running_ = true;
  title_ = title;
  flag_ = std::make_shared<engines::CancelFlag>(false);
  auto flag = flag_;
  emit started(title);
  watcher_->setFuture(QtConcurrent::run([work = std::move(work), flag]() -> Outcome {
    Outcome o;
    const auto start = std::chrono::steady_clock::now();
    try {
      o.apply = work(*flag);
    } catch (const engines::Cancelled&) {
      o.cancelled = true;
    } catch (const std::bad_alloc&) {
      o.error = QStringLiteral("out of memory");
    } catch (const std::exception& e) {
      o.error = QString::fromUtf8(e.what());
    } catch (...) {
      o.error = QStringLiteral("unknown error");
    }
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (flag->load()) o.cancelled = true;
    return o;
  }));
  return true;
}

void JobRunner::cancel() {
  if (flag_) flag_->store(true);
}

void JobRunner::wait() { watcher_->waitForFinished(); }

void JobRunner::on_finished() {
  Outcome o = watcher_->result();
  running_ = false;
  const QString title = title_;
  if (o.cancelled) {
    emit cancelled(title);
  } else if (!o.error.isEmpty()) {
    emit failed(title, o.error);
  } else {
    if (o.apply) o.apply();
    emit succeeded(title, o.seconds);
  }
  emit idle();
}

}  // namespace amesh::app
