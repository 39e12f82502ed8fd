#include "app/jobs.h"

#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>

#include <chrono>
#include <new>

namespace amesh::app {

QString remedy_advice(Remedy remedy) {
  switch (remedy) {
    case Remedy::None:
      return {};
    case Remedy::RaiseCellBudget:
      return QStringLiteral(" (loosen the bounds: a larger size bound or smaller angle bounds)");
    case Remedy::PlainDelaunay:
      return QStringLiteral(" (the studio meshes PLCs with facets: add the facets to the file)");
    case Remedy::ColourByQuality:
      return QStringLiteral(" (choose View > Colour By > Quality)");
    case Remedy::TetrahedraliseB:
      return QStringLiteral(" (tetrahedralise B first with Mesh > Remesh with Engine, or choose the overlap mode)");
  }
  return {};
}

JobRunner::JobRunner(QObject* parent) : QObject(parent), watcher_(new QFutureWatcher<Outcome>(this)) {
  qRegisterMetaType<std::shared_ptr<const amesh::Mesh>>("std::shared_ptr<const amesh::Mesh>");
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
  stage_.clear();
  fraction_ = 0;
  const std::uint64_t serial = ++serial_;
  flag_ = std::make_shared<CancelFlag>(false);
  auto flag = flag_;
  emit started(title);
  // Reports come from the worker: they are queued to this object's (the GUI) thread, and those of
  // an earlier job are dropped.
  QPointer<JobRunner> self(this);
  Progress::Listener listener = [self, serial](const std::string& stage, double fraction) {
    QMetaObject::invokeMethod(
        self.data(),
        [self, serial, stage = QString::fromStdString(stage), fraction] {
          if (!self || self->serial_ != serial || !self->running_) return;
          self->stage_ = stage;
          self->fraction_ = fraction;
          emit self->progressed(stage, fraction);
        },
        Qt::QueuedConnection);
  };
  Progress::Publisher publisher = [self, serial](const std::string& label, std::shared_ptr<const Mesh> mesh) {
    QMetaObject::invokeMethod(
        self.data(),
        [self, serial, label = QString::fromStdString(label), mesh] {
          if (!self || self->serial_ != serial || !self->running_) return;
          emit self->intermediate(label, mesh);
        },
        Qt::QueuedConnection);
  };
  watcher_->setFuture(QtConcurrent::run([work = std::move(work), flag, listener, publisher]() -> Outcome {
    Outcome o;
    const auto start = std::chrono::steady_clock::now();
    try {
      Progress progress(listener, flag.get(), publisher);
      o.apply = work(progress);
    } catch (const Cancelled&) {
      o.cancelled = true;
    } catch (const std::bad_alloc&) {
      o.error = QStringLiteral("out of memory");
    } catch (const Error& e) {
      o.error = QString::fromUtf8(e.what()) + remedy_advice(e.remedy());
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

void JobRunner::request_latest(const QString& title, Maker make) {
  if (running_) {
    cancel();
    pending_title_ = title;
    pending_ = std::move(make);
    return;
  }
  if (Work work = make()) start(title, std::move(work));
}

void JobRunner::cancel() {
  pending_ = nullptr;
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
  if (pending_) {
    Maker make = std::move(pending_);
    pending_ = nullptr;
    if (Work work = make()) {
      start(pending_title_, std::move(work));
      return;  // (idle when the latest request has ended)
    }
  }
  emit idle();
}

}  // namespace amesh::app
