#include "app/refine_panel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "views/save_file.h"
#include "app/jobs.h"
#include "app/scene.h"
#include "views/bar_chart.h"
#include "views/history_chart.h"

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }
QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }
QString number(double v, int digits = 4) { return std::isfinite(v) ? QString::number(v, 'f', digits) : QString("-"); }

}  // namespace

RefinePanel::RefinePanel(Document* document, Operations* operations, JobRunner* jobs, Scene* scene, QWidget* parent)
    : QWidget(parent), doc_(document), ops_(operations), jobs_(jobs), scene_(scene) {
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(
      "Improves the cells that miss a target, worst first. The worst cell never gets worse (with further bounds: "
      "the lowest value relative to its bound).",
      this);
  intro->setWordWrap(true);
  layout->addWidget(intro);
  form_ = new RefineForm(this);
  layout->addWidget(form_);
  build_actions(layout);
  build_charts();
  build_end_rows(layout);
  connect_target_widgets();
  connect_actions();
  connect_jobs();
  set_item(0);
}

// Step, Run, Stop, the progress, the status and the summary.
void RefinePanel::build_actions(QVBoxLayout* layout) {
  auto* buttons = new QHBoxLayout;
  step_ = new QPushButton("Step", this);
  step_->setToolTip("One iteration from the best mesh so far");
  run_ = new QPushButton("Run", this);
  run_->setToolTip(
      "Iterate until the target is met, nothing improves or a limit is reached; the best mesh is added under the "
      "input");
  stop_ = new QPushButton("Stop", this);
  stop_->setToolTip("Cancel: the document stays as it was; the iterations done so far stay in the history");
  for (QPushButton* b : {step_, run_, stop_}) buttons->addWidget(b);
  layout->addLayout(buttons);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setTextVisible(true);
  layout->addWidget(progress_);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  summary_ = new QLabel(this);
  summary_->setTextFormat(Qt::RichText);
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
}

// The history and before/after charts.
void RefinePanel::build_charts() {
  // The charts go where the window puts them (its chart dock); until then they live here, hidden.
  charts_ = new QWidget(this);
  charts_->hide();
  auto* chart_row = new QHBoxLayout(charts_);
  chart_row->setContentsMargins(0, 0, 0, 0);
  history_ = new views::HistoryChart(charts_);
  chart_row->addWidget(history_, 1);
  auto* compare_column = new QVBoxLayout;
  auto* compare_row = new QHBoxLayout;
  compare_row->addWidget(new QLabel("Before / after", charts_));
  compare_kind_ = new QComboBox(charts_);
  compare_kind_->addItems({"quality", "angles", "classes"});
  compare_row->addWidget(compare_kind_, 1);
  compare_column->addLayout(compare_row);
  compare_ = new views::BarChart(charts_);
  compare_column->addWidget(compare_, 1);
  chart_row->addLayout(compare_column, 1);
}

// The worst cell before / after, Add best, Save history.
void RefinePanel::build_end_rows(QVBoxLayout* layout) {
  auto* worst_row = new QHBoxLayout;
  worst_before_ = new QPushButton("Worst cell before", this);
  worst_after_ = new QPushButton("Worst cell after", this);
  worst_row->addWidget(worst_before_);
  worst_row->addWidget(worst_after_);
  layout->addLayout(worst_row);
  auto* end_row = new QHBoxLayout;
  add_ = new QPushButton("Add best to document", this);
  add_->setToolTip("Adds the best mesh of the history under the input (undoable)");
  csv_ = new QPushButton("Save history...", this);
  end_row->addWidget(add_);
  end_row->addWidget(csv_);
  layout->addLayout(end_row);
  layout->addStretch(1);
}

void RefinePanel::connect_target_widgets() {
  // The before/after view follows a measure chosen by hand: the angles for an angle target, the
  // quality otherwise.
  connect(form_, &RefineForm::measure_chosen, this,
          [this](QualityMeasure m) { compare_kind_->setCurrentIndex(measure_info(m).angle ? 1 : 0); });
  // A new target or boundary policy starts a new session at once: the input's row is judged by
  // the new target, and no result of another target stays on screen (a helper saw "target met"
  // of threshold 5 next to a threshold of 30). (The start of a run checks again.)
  // Only a change of the effective target counts (not a hidden widget's, not the same value
  // again); a best not in the document (after Step or Stop) is not dropped: the panel says so,
  // and the next Step or Run starts the new session.
  auto restart = [this] { restart_if_target_changed(); };
  connect(form_, &RefineForm::target_changed, this, restart);
  // (Queued: set_item refills the list, which must not happen inside its own itemChanged.)
  connect(form_, &RefineForm::classes_changed, this, restart, Qt::QueuedConnection);
}

void RefinePanel::connect_actions() {
  connect(step_, &QPushButton::clicked, this, [this] { step(); });
  connect(run_, &QPushButton::clicked, this, [this] { run(); });
  connect(stop_, &QPushButton::clicked, this, [this] { stop(); });
  connect(add_, &QPushButton::clicked, this, [this] { add_best(); });
  connect(history_, &views::HistoryChart::iteration_clicked, this, [this](int k) { show_iteration(k); });
  connect(compare_kind_, &QComboBox::currentIndexChanged, this, [this] { update_compare(); });
  connect(worst_before_, &QPushButton::clicked, this, [this] {
    show_iteration(0);
    if (const Index c = worst_cell(0); c >= 0) scene_->fly_to(item_, c);
  });
  connect(worst_after_, &QPushButton::clicked, this, [this] {
    // The best already in the document: fly to its worst cell there (a helper saw the camera stay
    // and the marker on the input's cell).
    const int best = session_.best();
    if (const Item* added = best_in_document() ? doc_->find(added_item_) : nullptr;
        best > 0 && added && added->mesh == iteration_mesh(best)) {
      if (scene_->stand_in_owner()) scene_->clear_stand_in();
      shown_ = best;
      history_->set_marked(best);
      const Index c = worst_cell(best);
      scene_->fly_to(added_item_, c);
      status_->setText(
          QStringLiteral(
              "The best mesh (iteration %1) is %2 in the document: its worst cell %3 is marked, worst %4 %5.")
              .arg(best)
              .arg(added->name)
              .arg(c)
              .arg(measure_label(), number(session_.row(best).worst)));
      return;
    }
    // The stand-in is drawn in place of the item with its worst cell marked (the scene's
    // set_stand_in, through show_iteration); the input's worst cell is flown to.
    show_iteration(best);
    if (const Index c = worst_cell(best); c >= 0) scene_->fly_to(item_, c);  // (the stand-in's cell)
  });
  connect(csv_, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, "Save the refinement history", "refinement_history.csv", "CSV (*.csv)");
    if (path.isEmpty()) return;
    try {
      views::save_bytes(path, history_csv().toUtf8());
    } catch (const Error& e) {
      QMessageBox::warning(this, "Save history", QString::fromStdString(e.what()));
    }
  });
}

// The job's progress, end, failure and cancel, and the item leaving the document.
void RefinePanel::connect_jobs() {
  connect(ops_, &Operations::refine_iteration, this, &RefinePanel::on_iteration);
  connect(ops_, &Operations::refined, this, &RefinePanel::on_refined);
  connect(jobs_, &JobRunner::progressed, this, [this](const QString& stage, double fraction) {
    if (!running_) return;
    if (fraction >= 0) progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
    progress_->setFormat(stage.left(60));
  });
  auto ended = [this] {
    if (!running_) return;
    running_ = false;
    update_buttons();
  };
  connect(jobs_, &JobRunner::failed, this, [this, ended](const QString&, const QString& message) {
    if (running_) status_->setText("Failed: " + message);
    ended();
  });
  connect(jobs_, &JobRunner::cancelled, this, [this, ended] {
    if (running_) {
      status_->setText(QStringLiteral("Stopped: the document is unchanged; %1 iterations in the history.")
                           .arg(session_.rows().size() - 1));
      // (The bar showed the stage of the iteration that did not finish; the before/after chart
      // had only the input, the best arriving with the end of a run.)
      progress_->setFormat(QStringLiteral("stopped after %1 iterations").arg(session_.rows().size() - 1));
      update_compare();
    }
    ended();
  });
  connect(jobs_, &JobRunner::idle, this, ended);
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    if (id == item_ || !doc_->find(item_)) set_item(0);
    if (id == added_item_) update_buttons();  // (Add best to document again)
  });
  // A Redo brings the session's result back: Add best is off again.
  connect(doc_, &QAbstractItemModel::rowsInserted, this, [this] { update_buttons(); });
}

void RefinePanel::restart_if_target_changed() {
  if (running_ || !item_ || form_->restoring()) return;
  if (RefineSession::same_target(params(), session_.judged_by())) return;
  if (session_.best() > 0 && !best_in_document()) {
    status_->setText(
        "The target has changed: the history is for the previous one, and its best is not in the document (Add best to "
        "document keeps it); Step or Run starts a new session from the input.");
    return;
  }
  const ItemId id = item_;
  item_ = 0;
  set_item(id);
}

void RefinePanel::set_item(ItemId id) {
  const Item* item = doc_->find(id);
  const bool usable = item && item->mesh &&
                      ((item->mesh->dimension == 2 && item->mesh->cell_dimension == 2) ||
                       (item->mesh->dimension == 3 && item->mesh->cell_dimension == 3));
  const ItemId next = usable ? id : 0;
  if (next == item_ && !session_.empty()) return;
  if (adding_ || (next != 0 && next == added_item_ && doc_->find(item_))) return;  // the session's own result
  if (running_ && next != item_) return;  // the running job's session stays until it ends
  if (scene_->stand_in_owner()) scene_->clear_stand_in();
  if (item_ && next != item_ && session_.rows().size() > 1)
    if (const Item* left = doc_->find(item_)) parked_ = Parked{item_, left->mesh, session_, added_item_};
  item_ = next;
  shown_ = 0;
  added_item_ = 0;
  status_->clear();
  progress_->setValue(0);
  progress_->setFormat("");
  if (item_) {
    form_->set_mesh_text(item->name + " (" + Document::counts_text(*item) + ")");
    form_->fill_classes(item->mesh->cell_dimension);  // (no itemChanged: no restart)
    if (parked_ && parked_->item == item_ && parked_->mesh == item->mesh) {
      session_ = std::move(parked_->session);  // the history of this item, as it was left
      added_item_ = parked_->added;
      parked_.reset();
    } else {
      // Iteration 0: the input, judged by the core's rule (RefineSession::start).
      session_.start(item->mesh, item->evaluation, params());
    }
  } else {
    form_->set_mesh_text("(select a triangle or tetrahedral mesh)");
    session_.start(nullptr, nullptr, params());
  }
  update_history();
  update_summary();
  update_compare();
  update_buttons();
}

refine::RefineParams RefinePanel::params() const { return form_->params(); }

void RefinePanel::set_params(const refine::RefineParams& p) {
  form_->set_params(p);
  // Like a change by hand: a new target starts a new session (the input's row judged by it).
  restart_if_target_changed();
}

bool RefinePanel::step() { return start(false); }
bool RefinePanel::run() { return start(true); }

bool RefinePanel::start(bool whole_run) {
  if (!item_ || running_) return false;
  refine::RefineParams p = params();
  if (form_->class_target() && p.target.classes.empty()) {
    status_->setText("Check at least one class.");
    return false;
  }
  if (!whole_run) p.max_iterations = 1;
  // A new target or boundary policy starts a new session from the input (a mesh refined under
  // shape has another boundary than the input that keep would keep).
  if (session_.rows().size() > 1 && !RefineSession::same_target(session_.job_params(), p)) {
    const ItemId id = item_;
    item_ = 0;
    set_item(id);
  }
  std::shared_ptr<const Mesh> from;
  if (!session_.begin_job(p, &from)) {
    status_->setText("The best mesh of this session was not kept (too large); start again from the input.");
    return false;
  }
  whole_run_ = whole_run;
  running_ = true;
  progress_->setValue(0);
  status_->setText(whole_run ? "Running..." : "One iteration...");
  emit charts_wanted();
  if (!ops_->refine_mesh(item_, p, from, false)) {
    running_ = false;
    status_->setText("Could not start: another job is running.");
    update_buttons();
    return false;
  }
  update_buttons();
  return true;
}

void RefinePanel::stop() {
  if (running_) jobs_->cancel();
}

void RefinePanel::on_iteration(ItemId id, const refine::Iteration& row, std::shared_ptr<const Mesh> mesh) {
  if (!running_ || id != item_) return;
  if (row.iteration == 0) {
    session_.job_input(row);
    update_history();
    update_summary();
    return;
  }
  session_.add(row, std::move(mesh));
  const refine::Iteration& r = session_.rows().back();
  status_->setText(QStringLiteral("Iteration %1: worst %2 %3, %4 cells missing the target, %5 cells (%6)")
                       .arg(r.iteration)
                       .arg(measure_label())
                       .arg(number(r.worst))
                       .arg(count(r.below))
                       .arg(count(r.cells))
                       .arg(q(r.note)));
  update_history();
  update_summary();
}

void RefinePanel::on_refined(ItemId id, std::shared_ptr<const refine::RefineResult> result, ItemId) {
  if (id != item_ || !running_) return;
  running_ = false;
  // Auto streams its first run (tetrahedra: local improvement; triangles outside keep: the
  // engine's pass then improve); when the other one won, its history replaces it.
  if (const Item* input = doc_->find(item_); input && input->mesh) session_.finish(*result, *input->mesh);
  // (The session goes on from its best mesh, which the core calls its input.)
  QString reason = q(result->reason);
  if (!whole_run_ && result->stop == refine::StopReason::IterationLimit && result->changed)
    reason = "one iteration done (Run goes on until the target or a limit)";
  if (session_.base() > 0 && result->stop == refine::StopReason::InputMeetsTarget)
    reason = QStringLiteral(
                 "the session's best mesh (iteration %1) already meets the target; change the target or the boundary "
                 "to start again from the input")
                 .arg(session_.base());
  QString text = QStringLiteral("%1 (%2 s).").arg(reason).arg(result->seconds, 0, 'f', 2);
  for (const std::string& w : result->warnings) text += " " + q(w) + ".";
  const Item* input = doc_->find(item_);  // (the item may have gone during the job)
  // (The angle bound speaks of angles: only for an angle target or bound, not under a shape target.)
  const refine::Target& target = session_.job_params().target;
  const bool angle_target = refine::bounds_min_angle(target);
  if (!std::isnan(result->boundary_bound)) {
    // (In the run's measure: the target's, shape for a class target.)
    const QualityMeasure measure = refine::target_measure(target);
    QString ids;
    for (Index v : result->bound_face) ids += QStringLiteral(" %1").arg(v);
    text += QStringLiteral(
                " No cell on a boundary face can be better than %1 %2 (face%3: no apex gives a better cell on it).")
                .arg(q(measure_name(measure)))
                .arg(result->boundary_bound, 0, 'f', measure_info(measure).angle ? 2 : 3)
                .arg(ids);
  }
  if (angle_target && !std::isnan(result->angle_bound) && input && input->mesh)
    text += QStringLiteral(" The boundary allows a minimum %1angle of %2° at most (%3).")
                .arg(input->mesh->cell_dimension == 3 ? "dihedral " : "")
                .arg(result->angle_bound, 0, 'f', 1)
                .arg(q(result->angle_bound_reason) + [&] {
                  QString ids;
                  for (Index v : result->angle_bound_at) ids += QStringLiteral(" %1").arg(v);
                  return ids;
                }());
  if (angle_target && !std::isnan(result->fan_limit) && input && input->mesh) {
    QString ids;
    for (Index v : result->fan_limit_at) ids += QStringLiteral(" %1").arg(v);
    const bool tets = input->mesh->cell_dimension == 3;
    text += QStringLiteral(" These cells allow %1° at most: %2 cells share the domain's %3° at %4%5.")
                .arg(result->fan_limit, 0, 'f', 2)
                .arg(result->fan_limit_cells)
                .arg(result->fan_limit_angle, 0, 'f', 1)
                .arg(tets ? "edge" : "vertex")
                .arg(ids);
  }
  progress_->setValue(1000);
  progress_->setFormat(result->target_met ? "target met" : "done");
  if (whole_run_ && session_.best() > 0) add_best();
  update_history();
  update_summary();
  update_compare();
  update_buttons();
  if (session_.best() > 0) {
    show_iteration(session_.best());
    // The best's worst cell marked where it is drawn (after a single Step the faded mesh had
    // nothing to look at).
    scene_->mark_cell(item_, worst_cell(session_.best()));
  }
  status_->setText(text);
}

ItemId RefinePanel::add_best() {
  const Item* item = doc_->find(item_);
  const int best = session_.best();
  auto mesh = iteration_mesh(best);
  if (!item || best == 0 || !mesh || best_in_document()) return 0;
  const refine::Iteration& row = session_.row(best);
  const QString name = item->name;
  scene_->clear_stand_in();
  const ItemId input = item_;
  adding_ = true;
  const ItemId added = ops_->add_derived_mesh(
      input, mesh, QStringLiteral("%1 refined (worst %2 %3)").arg(name, measure_label(), number(row.worst, 3)),
      QStringLiteral("refine (%1, boundary %2), iteration %3: worst %4 %5, %6 cells missing the target")
          .arg(q(refine::strategy_name(session_.job_params().strategy)),
               q(refine::boundary_policy_name(session_.job_params().boundary)))
          .arg(best)
          .arg(measure_label(), number(row.worst))
          .arg(count(row.below)));
  adding_ = false;
  session_.set_best_added(true);
  added_item_ = added;
  update_buttons();
  if (!running_ && status_->text().startsWith("Stopped"))
    status_->setText(QStringLiteral("Stopped after %1 iterations; the best (iteration %2) is added to the document.")
                         .arg(session_.rows().size() - 1)
                         .arg(best));
  emit message("Added " + doc_->find(added)->name);
  return added;
}

std::shared_ptr<const Mesh> RefinePanel::iteration_mesh(int k) const { return session_.mesh(k); }

std::shared_ptr<const MeshEvaluation> RefinePanel::evaluation(int k) { return session_.evaluation(k); }

Index RefinePanel::worst_cell(int k) { return session_.worst_cell(k); }

void RefinePanel::show_iteration(int k) {
  if (!item_ || k < 0 || k >= static_cast<int>(session_.rows().size())) return;
  shown_ = k;
  history_->set_marked(k);
  if (k == 0) {
    // The input as it is; hidden (its result hides it when added), it stands in for the result.
    const Item* input = doc_->find(item_);
    if (input && !doc_->shown(item_) && iteration_mesh(0))
      scene_->set_stand_in(item_, iteration_mesh(0), evaluation(0), {worst_cell(0)});
    else
      scene_->clear_stand_in();
    status_->setText(QStringLiteral("Showing the input (iteration 0): worst %1 %2.")
                         .arg(measure_label(), number(session_.rows().front().worst)));
    return;
  }
  auto mesh = iteration_mesh(k);
  if (!mesh) {
    status_->setText(
        session_.replaced()
            ? QStringLiteral(
                  "Iteration %1's mesh is not kept: auto found its second run better and ran it without streaming; "
                  "its best mesh and the input are kept (choose the improve or combined strategy to see every "
                  "iteration).")
                  .arg(k)
            : QStringLiteral(
                  "Iteration %1's mesh is not kept (the session's meshes are large); the best and the input are.")
                  .arg(k));
    return;
  }
  scene_->set_stand_in(item_, mesh, evaluation(k), {worst_cell(k)});
  const refine::Iteration& r = session_.row(k);
  // (What the iteration did, as the history's note has it: a restart from the best mesh is seen
  // here, not only in the saved history.)
  const QString did = r.note.empty() ? QString() : QStringLiteral(" It did: %1.").arg(q(r.note));
  status_->setText(QStringLiteral("Showing iteration %1 in place of the input: worst %2 %3 (marked), %4 cells missing "
                                  "the target.%5 Click iteration 0 for the input.")
                       .arg(k)
                       .arg(measure_label(), number(r.worst))
                       .arg(count(r.below))
                       .arg(did));
}

QString RefinePanel::measure_label() const {
  const refine::RefineParams p = session_.describing(params());
  return q(measure_name(p.target.classes.empty() ? p.target.measure : QualityMeasure::Shape));
}

void RefinePanel::update_history() {
  std::vector<double> worst, missing;
  for (const auto& r : session_.rows()) {
    worst.push_back(r.worst);
    missing.push_back(static_cast<double>(r.below));
  }
  const refine::RefineParams p = session_.describing(params());
  const bool classes = !p.target.classes.empty();
  const QualityMeasure m = classes ? QualityMeasure::Shape : p.target.measure;
  const NaturalRange range = measure_info(m).range;
  const double floor = 0.0;  // (every measure is at least 0; shape and radius ratio at most 1)
  const double ceiling = range == NaturalRange::Degrees ? 180.0 : range == NaturalRange::Unit ? 1.0 : HUGE_VAL;
  history_->set_history(measure_label(), worst, missing, classes ? std::nan("") : p.target.threshold, floor, ceiling);
  history_->set_marked(shown_ < static_cast<int>(session_.rows().size()) ? shown_ : -1);
}

void RefinePanel::update_summary() {
  if (session_.empty()) {
    summary_->clear();
    return;
  }
  const int best = session_.best();
  const auto& a = session_.rows().front();
  const auto& b = session_.row(best);
  QString html =
      "<table cellspacing=0 cellpadding=2><tr><td></td><td align=right><b>input</b></td><td align=right><b>best</b> "
      "(iteration " +
      QString::number(best) + ")</td></tr>";
  auto row = [&](const QString& label, const QString& x, const QString& y) {
    html += "<tr><td>" + label + "</td><td align=right>" + x + "</td><td align=right>" + y + "</td></tr>";
  };
  const bool known = !std::isnan(a.worst);
  row("worst " + measure_label(), number(a.worst), best > 0 ? number(b.worst) : QString("-"));
  if (!std::isnan(a.relative)) {
    row("worst relative (1: all met)", number(a.relative), best > 0 ? number(b.relative) : QString("-"));
    // Each further bound's worst value: which of them holds the run back.
    const refine::RefineParams p = session_.describing(params());
    for (std::size_t k = 0; k < p.target.also.size(); ++k) {
      const refine::Bound& bound = p.target.also[k];
      auto value = [&](const refine::Iteration& r) {
        return k < r.also_worst.size() ? number(r.also_worst[k]) : QString("-");
      };
      row(QStringLiteral("worst %1 (bound %2)").arg(q(measure_name(bound.measure))).arg(bound.threshold), value(a),
          best > 0 ? value(b) : QString("-"));
    }
  }
  row("missing the target", known ? count(a.below) : QString("-"), best > 0 ? count(b.below) : QString("-"));
  row("cells", count(a.cells), best > 0 ? count(b.cells) : QString("-"));
  row("vertices", count(a.vertices), best > 0 ? count(b.vertices) : QString("-"));
  html += "</table>";
  summary_->setText(html);
}

void RefinePanel::update_compare() {
  const auto before = evaluation(0);
  const auto after = session_.best() > 0 ? evaluation(session_.best()) : nullptr;
  if (!before) {
    compare_->set_data("Before / after", {}, {});
    return;
  }
  const QColor before_colour(150, 150, 150), after_colour(40, 120, 200);
  std::vector<views::BarSeriesData> series;
  QStringList categories;
  const int kind = compare_kind_->currentIndex();
  auto add = [&](const QString& name, const std::vector<double>& values, const QColor& colour) {
    series.push_back({name, values, colour});
  };
  if (kind == 0) {
    constexpr int bins = 10;
    for (int i = 0; i < bins; ++i) categories << QString::number(i / 10.0, 'f', 1);
    for (const auto* e : {before.get(), after.get()}) {
      if (!e) continue;
      const Histogram h = make_histogram(e->cells.shape, 0.0, 1.0, bins);
      std::vector<double> v(h.counts.begin(), h.counts.end());
      v.front() += static_cast<double>(h.below);
      add(e == before.get() ? "input" : "best", v, e == before.get() ? before_colour : after_colour);
    }
    compare_->set_data("Shape quality, input and best", categories, series);
  } else if (kind == 1) {
    // 10-degree bins (pairs of the evaluation's 5-degree bins), labelled by their lower edge.
    auto merged = [](const Histogram& h) {
      std::vector<double> v((h.counts.size() + 1) / 2, 0.0);
      for (std::size_t i = 0; i < h.counts.size(); ++i) v[i / 2] += static_cast<double>(h.counts[i]);
      return v;
    };
    for (const auto* e : {before.get(), after.get()}) {
      if (!e) continue;
      add(e == before.get() ? "input" : "best", merged(e->angles), e == before.get() ? before_colour : after_colour);
    }
    for (std::size_t i = 0; i < (before->angles.counts.size() + 1) / 2; ++i)
      categories << QString::number(before->angles.lower + static_cast<double>(2 * i) * before->angles.bin_width(), 'f',
                                    0);
    compare_->set_data(QStringLiteral("%1 angles (degrees), input and best")
                           .arg(session_.cell_dimension() == 3 ? "Dihedral" : "Triangle"),
                       categories, series);
  } else {
    for (const auto& c : class_counts(before->cells.classification)) categories << q(class_name(c.cell_class));
    for (const auto* e : {before.get(), after.get()}) {
      if (!e) continue;
      std::vector<double> v;
      for (const auto& c : class_counts(e->cells.classification)) v.push_back(static_cast<double>(c.count));
      add(e == before.get() ? "input" : "best", v, e == before.get() ? before_colour : after_colour);
    }
    compare_->set_data("Classes, input and best", categories, series);
  }
}

bool RefinePanel::best_in_document() const {
  const Item* added = session_.best_added() ? doc_->find(added_item_) : nullptr;
  return added && added->mesh == session_.mesh(session_.best());
}

void RefinePanel::update_buttons() {
  const bool ready = item_ != 0 && !running_;
  step_->setEnabled(ready);
  run_->setEnabled(ready);
  stop_->setEnabled(running_);
  add_->setEnabled(ready && session_.best() > 0 && !best_in_document() && iteration_mesh(session_.best()));
  worst_before_->setEnabled(item_ != 0);
  worst_after_->setEnabled(item_ != 0 && session_.best() > 0);
  csv_->setEnabled(session_.rows().size() > 1);
  form_->set_editable(!running_);
  if (!running_) form_->update_target_widgets();
}

QString RefinePanel::history_csv() const { return q(session_.history_csv()); }

}  // namespace amesh::app
