// Long work on a worker thread (QtConcurrent) with progress and Cancel. The work runs on a
// snapshot (it captures shared pointers to immutable items) and returns a closure that the GUI
// thread applies to the document, so a cancelled or failed job changes nothing. While it runs,
// the work reports stages and fractions through its Progress (core/progress.h), which also
// carries the cancel flag and may hand out intermediate results; they arrive here as signals on
// the GUI thread.
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>

#include "core/errors.h"
#include "core/mesh.h"
#include "core/progress.h"

namespace amesh::app {

// The core's remedy for an error in the studio's terms (menus and dialogs), with a leading space
// and parentheses, or empty.
QString remedy_advice(Remedy remedy);

class JobRunner : public QObject {
  Q_OBJECT
 public:
  using Apply = std::function<void()>;
  using Work = std::function<Apply(Progress& progress)>;
  // Builds a job from the state of the moment it starts; an empty Work means nothing to do.
  using Maker = std::function<Work()>;

  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;

  // Starts `work` unless a job is running (returns false then).
  bool start(const QString& title, Work work);
  // The newest request wins (previews that follow a slider or a selection): starts `make()` now
  // if no job runs; otherwise cancels the running one and starts the latest request's `make()`
  // when it has ended. Earlier pending requests are dropped.
  void request_latest(const QString& title, Maker make);
  bool busy() const { return running_; }
  QString title() const { return title_; }
  // The last stage and fraction the running job reported.
  QString stage() const { return stage_; }
  double fraction() const { return fraction_; }
  // Asks the running job to stop and drops a pending request; the running job's result is
  // discarded even if it finishes anyway.
  void cancel();
  // Blocks until the running job has ended (used on shutdown and by tests).
  void wait();

 signals:
  void started(const QString& title);
  void progressed(const QString& stage, double fraction);
  void intermediate(const QString& label, std::shared_ptr<const amesh::Mesh> mesh);
  void succeeded(const QString& title, double seconds);
  void failed(const QString& title, const QString& message);
  void cancelled(const QString& title);
  void idle();

 private:
  struct Outcome {
    Apply apply;
    QString error;
    bool cancelled = false;
    double seconds = 0;
  };
  void on_finished();
  QFutureWatcher<Outcome>* watcher_;
  std::shared_ptr<CancelFlag> flag_;
  bool running_ = false;
  QString title_, stage_;
  double fraction_ = 0;
  std::uint64_t serial_ = 0;
  QString pending_title_;
  Maker pending_;
};

}  // namespace amesh::app
