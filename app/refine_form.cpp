#include "app/refine_form.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QSignalBlocker>
#include <QSpinBox>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

}  // namespace

RefineForm::RefineForm(QWidget* parent) : QWidget(parent) {
  // (Zero margins: the rows sit in the panel as they did in a layout of its own.)
  form_ = new QFormLayout(this);
  form_->setContentsMargins(0, 0, 0, 0);
  build_target_rows();
  build_limit_rows();
  connect_widgets();
  update_target_widgets();
}

// The target: the mesh, the kind of target, the measure and threshold, the further bounds, or the
// classes and their degree.
void RefineForm::build_target_rows() {
  QFormLayout* form = form_;
  item_label_ = new QLabel("(select a triangle or tetrahedral mesh)", this);
  item_label_->setWordWrap(true);
  form->addRow("Mesh", item_label_);
  target_kind_ = new QComboBox(this);
  target_kind_->addItem("a measure below a threshold");
  target_kind_->addItem("cells of chosen classes");
  form->addRow("Target", target_kind_);
  measure_ = new QComboBox(this);
  for (QualityMeasure m : all_quality_measures()) measure_->addItem(q(measure_name(m)), static_cast<int>(m));
  measure_->setToolTip("The target's measure, and what the operations maximise (for the worst cell first)");
  form->addRow("Measure", measure_);
  threshold_ = new QDoubleSpinBox(this);
  threshold_->setRange(0, 1000);
  threshold_->setDecimals(3);
  threshold_->setSingleStep(0.05);
  threshold_->setValue(default_threshold(QualityMeasure::Shape));
  threshold_->setKeyboardTracking(false);
  threshold_->setToolTip("Cells worse than this miss the target");
  form->addRow("Threshold", threshold_);
  for (int k = 0; k < 2; ++k) build_also_row(k);
  classes_ = new QListWidget(this);
  classes_->setMaximumHeight(120);
  classes_->setToolTip(
      "Cells of the checked classes at the minimum degree and above miss the target (the objective is then shape)");
  form->addRow("Classes", classes_);
  min_degree_ = new QDoubleSpinBox(this);
  min_degree_->setRange(0, 100);
  min_degree_->setSuffix(" %");
  min_degree_->setValue(60);
  form->addRow("Minimum degree", min_degree_);
}

// Further bound k: by default max angle 140 and shape 0.3, off.
void RefineForm::build_also_row(int k) {
  const QualityMeasure also_defaults[2] = {QualityMeasure::MaxAngle, QualityMeasure::Shape};
  AlsoRow& a = also_[k];
  a.row = new QWidget(this);
  auto* h = new QHBoxLayout(a.row);
  h->setContentsMargins(0, 0, 0, 0);
  a.on = new QCheckBox(a.row);
  a.measure = new QComboBox(a.row);
  for (QualityMeasure m : all_quality_measures()) a.measure->addItem(q(measure_name(m)), static_cast<int>(m));
  a.measure->setCurrentIndex(a.measure->findData(static_cast<int>(also_defaults[k])));
  a.threshold = new QDoubleSpinBox(a.row);
  a.threshold->setRange(0.001, 1000);
  a.threshold->setDecimals(3);
  a.threshold->setSingleStep(0.05);
  a.threshold->setValue(default_threshold(also_defaults[k]));
  a.threshold->setKeyboardTracking(false);
  h->addWidget(a.on);
  h->addWidget(a.measure, 1);
  h->addWidget(a.threshold);
  a.row->setToolTip(
      "A further bound every cell must meet as well (at least the value for shape, radius ratio and min angle; at "
      "most it "
      "for max angle and radius-edge). With bounds the operations maximise the lowest value relative to its bound.");
  form_->addRow(k == 0 ? "Also" : "", a.row);
  // The value's range is the measure's (check_params refuses the rest); the default comes with it.
  auto fit_range = [this, k] {
    const auto m = static_cast<QualityMeasure>(also_[k].measure->currentData().toInt());
    const MeasureInfo& info = measure_info(m);
    const double top =
        std::isfinite(info.bound_limit) ? info.bound_limit - (info.bound_limit_inclusive ? 0.0 : 0.1) : 1000.0;
    also_[k].threshold->setRange(0.001, top);
    also_[k].threshold->setSuffix(info.angle ? "°" : "");
  };
  fit_range();
  connect(a.measure, &QComboBox::currentIndexChanged, this, [this, k, fit_range] {
    fit_range();
    if (!restoring_)
      also_[k].threshold->setValue(
          default_threshold(static_cast<QualityMeasure>(also_[k].measure->currentData().toInt())));
  });
  // An unticked row looks off.
  auto enable = [this, k] {
    also_[k].measure->setEnabled(also_[k].on->isChecked());
    also_[k].threshold->setEnabled(also_[k].on->isChecked());
  };
  enable();
  connect(a.on, &QCheckBox::toggled, this, enable);
}

// The boundary policy, the strategy and the limits.
void RefineForm::build_limit_rows() {
  QFormLayout* form = form_;
  boundary_ = new QComboBox(this);
  boundary_->addItem("keep", static_cast<int>(refine::BoundaryPolicy::Keep));
  boundary_->addItem("shape", static_cast<int>(refine::BoundaryPolicy::Shape));
  boundary_->addItem("free", static_cast<int>(refine::BoundaryPolicy::Free));
  boundary_->setToolTip(
      "keep: boundary vertices, faces and region interfaces exactly as given\n"
      "shape: boundary vertices may slide within flat facets and along straight edges (the domain stays)\n"
      "free: boundary vertices may move anywhere that keeps every cell positive");
  form->addRow("Boundary", boundary_);
  strategy_ = new QComboBox(this);
  strategy_->addItem("auto (improve, combined)", static_cast<int>(refine::Strategy::Auto));
  strategy_->addItem("improve (smooth, flip, insert)", static_cast<int>(refine::Strategy::Improve));
  strategy_->addItem("combined (engine, then improve)", static_cast<int>(refine::Strategy::Combined));
  strategy_->addItem("engine (TetGen -r / Delaunay 2D)", static_cast<int>(refine::Strategy::Engine));
  strategy_->addItem("thesis (barycentres, remesh)", static_cast<int>(refine::Strategy::Thesis));
  strategy_->setToolTip(
      "improve: smoothing, flips, edge removal and vertex insertion, each kept only when it lifts the worst cell it "
      "replaces\n"
      "combined: the engine refines the mesh, then improve goes on from its result\n"
      "engine: the engine's refinement of the existing mesh only: TetGen -r -q1.4/15 -O9/7 -o/135 for tetrahedra,\n"
      "CGAL's Delaunay refinement at 30 degrees for triangles (splits boundary edges: not under keep)\n"
      "auto: improve, the result when it meets the target, otherwise also combined and the better (triangles: combined "
      "first)\n"
      "thesis: the barycentre of every cell missing the target inserted and the domain remeshed (kept only if better)");
  form->addRow("Strategy", strategy_);
  iterations_ = new QSpinBox(this);
  iterations_->setRange(1, 10000);
  iterations_->setValue(refine::RefineParams{}.max_iterations);
  iterations_->setToolTip("Iterations of a run at most");
  form->addRow("Iterations", iterations_);
  time_limit_ = new QDoubleSpinBox(this);
  time_limit_->setRange(0, 86400);
  time_limit_->setDecimals(0);
  time_limit_->setSuffix(" s");
  time_limit_->setSpecialValueText("none");
  time_limit_->setToolTip("A run stops after this long (0: no limit)");
  form->addRow("Time limit", time_limit_);
  growth_ = new QDoubleSpinBox(this);
  growth_->setRange(1, 100);
  growth_->setDecimals(1);
  growth_->setValue(3);
  growth_->setSuffix(" x the input's cells");
  growth_->setToolTip("The result has at most this many times the input's cells");
  form->addRow("At most", growth_);
  insertion_ = new QCheckBox("may insert vertices", this);
  insertion_->setChecked(true);
  form->addRow("", insertion_);
}

void RefineForm::connect_widgets() {
  connect(target_kind_, &QComboBox::currentIndexChanged, this, [this] { update_target_widgets(); });
  connect(measure_, &QComboBox::currentIndexChanged, this, [this] {
    const auto m = static_cast<QualityMeasure>(measure_->currentData().toInt());
    // (The panel's before/after view follows: the angles for an angle target, the quality otherwise.)
    if (!restoring_) emit measure_chosen(m);
    threshold_->setValue(default_threshold(m));
  });
  // The changes that may make a new target or boundary policy (the panel then starts a new
  // session: RefinePanel::restart_if_target_changed).
  auto changed = [this] { emit target_changed(); };
  threshold_->setKeyboardTracking(false);  // (a value when typed in, not at every key)
  min_degree_->setKeyboardTracking(false);
  connect(target_kind_, &QComboBox::currentIndexChanged, this, changed);
  connect(measure_, &QComboBox::currentIndexChanged, this, changed);  // (shape and radius ratio share a default)
  connect(threshold_, &QDoubleSpinBox::valueChanged, this, changed);
  connect(min_degree_, &QDoubleSpinBox::valueChanged, this, changed);
  connect(classes_, &QListWidget::itemChanged, this, [this] { emit classes_changed(); });
  connect(boundary_, &QComboBox::currentIndexChanged, this, changed);
  for (const AlsoRow& a : also_) {
    connect(a.on, &QCheckBox::toggled, this, changed);
    connect(a.measure, &QComboBox::currentIndexChanged, this, changed);
    connect(a.threshold, &QDoubleSpinBox::valueChanged, this, changed);
  }
}

bool RefineForm::class_target() const { return target_kind_->currentIndex() == 1; }

void RefineForm::set_mesh_text(const QString& text) { item_label_->setText(text); }

void RefineForm::fill_classes(int cell_dimension) {
  const QSignalBlocker quiet_classes(classes_);  // (no itemChanged: nothing chosen by hand)
  const int p = cell_dimension;
  std::vector<QString> previously;
  for (int i = 0; i < classes_->count(); ++i)
    if (classes_->item(i)->checkState() == Qt::Checked) previously.push_back(classes_->item(i)->text());
  classes_->clear();
  for (CellClass c : classes_for_dimension(p)) {
    if (c == CellClass::Round) continue;
    auto* w = new QListWidgetItem(q(class_name(c)), classes_);
    const bool on = std::find(previously.begin(), previously.end(), w->text()) != previously.end() ||
                    (previously.empty() && (w->text() == (p == 3 ? "sliver" : "dagger")));
    w->setCheckState(on ? Qt::Checked : Qt::Unchecked);
  }
}

void RefineForm::update_target_widgets() {
  const bool classes = class_target();
  form_->setRowVisible(measure_, !classes);
  form_->setRowVisible(threshold_, !classes);
  for (const AlsoRow& a : also_) form_->setRowVisible(a.row, !classes);
  form_->setRowVisible(classes_, classes);
  form_->setRowVisible(min_degree_, classes);
}

void RefineForm::set_editable(bool editable) {
  for (QWidget* w :
       std::initializer_list<QWidget*>{target_kind_, measure_, threshold_, classes_, min_degree_, boundary_, strategy_,
                                       iterations_, time_limit_, growth_, insertion_, also_[0].row, also_[1].row})
    w->setEnabled(editable);
}

refine::RefineParams RefineForm::params() const {
  refine::RefineParams p;
  if (class_target()) {
    for (int i = 0; i < classes_->count(); ++i)
      if (classes_->item(i)->checkState() == Qt::Checked)
        p.target.classes.push_back(parse_cell_class(classes_->item(i)->text().toStdString()));
    p.target.min_degree = min_degree_->value();
  } else {
    p.target.measure = static_cast<QualityMeasure>(measure_->currentData().toInt());
    p.target.threshold = threshold_->value();
    for (const AlsoRow& a : also_)
      if (a.on->isChecked())
        p.target.also.push_back({static_cast<QualityMeasure>(a.measure->currentData().toInt()), a.threshold->value()});
  }
  p.boundary = static_cast<refine::BoundaryPolicy>(boundary_->currentData().toInt());
  p.strategy = static_cast<refine::Strategy>(strategy_->currentData().toInt());
  p.max_iterations = iterations_->value();
  p.time_limit = time_limit_->value();
  p.max_growth = growth_->value();
  p.insertion = insertion_->isChecked();
  return p;
}

void RefineForm::set_params(const refine::RefineParams& p) {
  restoring_ = true;
  struct Done {
    RefineForm* form;
    ~Done() { form->restoring_ = false; }
  } done{this};
  target_kind_->setCurrentIndex(p.target.classes.empty() ? 0 : 1);
  measure_->setCurrentIndex(measure_->findData(static_cast<int>(p.target.measure)));
  threshold_->setValue(p.target.threshold >= 0 ? p.target.threshold : default_threshold(p.target.measure));
  for (int i = 0; i < classes_->count(); ++i) {
    const CellClass c = parse_cell_class(classes_->item(i)->text().toStdString());
    const bool on = std::find(p.target.classes.begin(), p.target.classes.end(), c) != p.target.classes.end();
    classes_->item(i)->setCheckState(on ? Qt::Checked : Qt::Unchecked);
  }
  min_degree_->setValue(p.target.min_degree);
  for (std::size_t k = 0; k < 2; ++k) {
    const AlsoRow& a = also_[k];
    a.on->setChecked(k < p.target.also.size());
    if (k < p.target.also.size()) {
      a.measure->setCurrentIndex(a.measure->findData(static_cast<int>(p.target.also[k].measure)));
      a.threshold->setValue(p.target.also[k].threshold);
    }
  }
  boundary_->setCurrentIndex(boundary_->findData(static_cast<int>(p.boundary)));
  strategy_->setCurrentIndex(strategy_->findData(static_cast<int>(p.strategy)));
  iterations_->setValue(p.max_iterations);
  time_limit_->setValue(p.time_limit);
  growth_->setValue(p.max_growth);
  insertion_->setChecked(p.insertion);
}

}  // namespace amesh::app
