#include "app/job_status.h"

#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <cmath>

#include "app/jobs.h"

namespace amesh::app {

JobStatus::JobStatus(JobRunner* jobs, QStatusBar* bar, ErrorReport on_failure, QObject* parent)
    : QObject(parent), jobs_(jobs), bar_(bar) {
  label_ = new QLabel(bar);
  progress_ = new QProgressBar(bar);
  progress_->setMaximumWidth(200);
  progress_->setRange(0, 1000);
  progress_->setFormat("%p %");
  progress_->hide();
  cancel_ = new QPushButton("Cancel", bar);
  cancel_->setObjectName("cancel_job");
  cancel_->hide();
  connect(cancel_, &QPushButton::clicked, jobs_, &JobRunner::cancel);
  bar->addPermanentWidget(label_);
  bar->addPermanentWidget(progress_);
  bar->addPermanentWidget(cancel_);

  connect(jobs_, &JobRunner::started, this, [this](const QString& title) {
    label_->setText(title + "...");
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    progress_->show();
    cancel_->show();
  });
  connect(jobs_, &JobRunner::progressed, this, [this](const QString& stage, double fraction) {
    label_->setText(jobs_->title() + (stage.isEmpty() ? QString() : ": " + stage));
    if (fraction < 0) {
      progress_->setRange(0, 0);  // busy: a stage of unknown length
    } else {
      progress_->setRange(0, 1000);
      progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
    }
  });
  connect(jobs_, &JobRunner::idle, this, [this] {
    progress_->hide();
    cancel_->hide();
    label_->clear();
  });
  connect(jobs_, &JobRunner::succeeded, this, [this](const QString& title, double seconds) {
    QString text = QStringLiteral("%1: done in %2 s").arg(title).arg(seconds, 0, 'f', 2);
    const bool warned = !warnings_.isEmpty();
    if (warned) text += " (warning: " + warnings_ + ")";
    warnings_.clear();
    bar_->showMessage(text, warned ? 20000 : 8000);
  });
  connect(jobs_, &JobRunner::cancelled, this,
          [this](const QString& title) { bar_->showMessage(title + ": cancelled; the document is unchanged", 8000); });
  connect(jobs_, &JobRunner::failed, this,
          [on_failure](const QString& title, const QString& why) { on_failure(title, why); });
}

}  // namespace amesh::app
