// The running job in the status bar: its title and stage, a determinate progress bar (busy while a
// stage has no known length), Cancel, and the outcome (done in N s with any engine warning,
// cancelled, or the failure handed to the window's error report).
#pragma once

#include <QObject>
#include <QString>
#include <functional>

class QLabel;
class QProgressBar;
class QPushButton;
class QStatusBar;

namespace amesh::app {

class JobRunner;

class JobStatus : public QObject {
  Q_OBJECT
 public:
  using ErrorReport = std::function<void(const QString& title, const QString& message)>;
  JobStatus(JobRunner* jobs, QStatusBar* bar, ErrorReport on_failure, QObject* parent);

  // A warning of the running job, shown with its outcome.
  void set_warnings(const QString& warnings) { warnings_ = warnings; }
  QLabel* label() const { return label_; }
  QProgressBar* progress() const { return progress_; }
  QPushButton* cancel() const { return cancel_; }

 private:
  JobRunner* jobs_;
  QStatusBar* bar_;
  QLabel* label_;
  QProgressBar* progress_;
  QPushButton* cancel_;
  QString warnings_;
};

}  // namespace amesh::app
