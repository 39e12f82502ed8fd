#include "app/quality_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "core/classify.h"
#include "core/refine/refine.h"

namespace amesh::app {
namespace {

QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }
// The bin of `value` in `h`, or -1 when it falls in none (below, above, NaN).
int bin_index(const Histogram& h, double value) {
  const auto bin = h.bin_of(value);
  return bin >= 0 && bin < static_cast<std::ptrdiff_t>(h.counts.size()) ? static_cast<int>(bin) : -1;
}

// Category labels (the lower edge of each bin) and the bin edges of a histogram.
QStringList bin_labels(const Histogram& h, std::vector<double>& edges) {
  QStringList labels;
  edges.clear();
  for (std::size_t k = 0; k <= h.counts.size(); ++k) edges.push_back(h.lower + static_cast<double>(k) * h.bin_width());
  for (std::size_t k = 0; k < h.counts.size(); ++k) labels << QString::number(edges[k], 'g', 3);
  return labels;
}

QString number(double v, int digits = 4) {
  if (!std::isfinite(v)) return v > 0 ? QStringLiteral("inf") : QStringLiteral("nan");
  return QLocale(QLocale::English).toString(v, 'f', digits);
}

}  // namespace

QualityPanel::QualityPanel(Document* document, Scene* scene, views::BarChart* histogram, views::BarChart* angles,
                           views::BarChart* classes, QWidget* parent)
    : QWidget(parent), doc_(document), scene_(scene), histogram_(histogram), angles_(angles), classes_(classes) {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);

  build_measure_box(layout);
  build_highlight_box(layout);
  layout->addStretch(1);

  connect_controls();
  connect_charts();
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    cache_.erase(id);
    if (id == item_) set_item(0);
    if (id == compare_) set_compare(0);
  });
  set_item(0);
}

// The measure, the bins, the summary, "Go to worst cell" and the shares.
void QualityPanel::build_measure_box(QVBoxLayout* layout) {
  auto* measure_box = new QGroupBox("Measure", this);
  auto* mf = new QFormLayout(measure_box);
  measure_ = new QComboBox(this);
  for (const QualityMeasure m : all_quality_measures())
    measure_->addItem(QString::fromUtf8(std::string(measure_name(m)).c_str()), static_cast<int>(m));
  mf->addRow("Measure", measure_);
  bins_spin_ = new QSpinBox(this);
  bins_spin_->setRange(2, 200);
  bins_spin_->setValue(bins_);
  mf->addRow("Histogram bins", bins_spin_);
  count_ = new QLabel(this);
  min_ = new QLabel(this);
  mean_ = new QLabel(this);
  max_ = new QLabel(this);
  for (QLabel* l : {count_, min_, mean_, max_}) l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  mf->addRow("Cells", count_);
  mf->addRow("Min", min_);
  mf->addRow("Mean", mean_);
  mf->addRow("Max", max_);
  worst_ = new QPushButton("Go to worst cell", this);
  mf->addRow(worst_);
  shares_ = new QCheckBox("Histograms as shares of the cells (%)", this);
  shares_->setToolTip("Compare meshes of different sizes: each histogram counts percent of its own mesh's cells");
  mf->addRow(shares_);
  layout->addWidget(measure_box);
}

// The threshold, the class check boxes with their minimum degree, the highlight's description.
void QualityPanel::build_highlight_box(QVBoxLayout* layout) {
  auto* highlight_box = new QGroupBox("Highlight", this);
  auto* hv = new QVBoxLayout(highlight_box);
  auto* threshold_row = new QHBoxLayout;
  use_threshold_ = new QCheckBox("cells with quality <=", this);
  threshold_ = new QDoubleSpinBox(this);
  threshold_->setDecimals(3);
  threshold_->setRange(-1e9, 1e9);
  threshold_->setSingleStep(0.05);
  threshold_->setValue(0.3);
  threshold_row->addWidget(use_threshold_);
  threshold_row->addWidget(threshold_);
  hv->addLayout(threshold_row);
  class_box_ = new QWidget(this);
  new QGridLayout(class_box_);
  hv->addWidget(class_box_);
  auto* degree_row = new QHBoxLayout;
  degree_row->addWidget(new QLabel("of degree >=", this));
  min_degree_ = new QDoubleSpinBox(this);
  min_degree_->setRange(0, 100);
  min_degree_->setSuffix(" %");
  min_degree_->setValue(60);
  degree_row->addWidget(min_degree_);
  apply_classes_ = new QPushButton("Highlight classes", this);
  degree_row->addWidget(apply_classes_);
  hv->addLayout(degree_row);
  highlight_label_ = new QLabel(this);
  highlight_label_->setWordWrap(true);
  hv->addWidget(highlight_label_);
  clear_ = new QPushButton("Clear highlight", this);
  hv->addWidget(clear_);
  layout->addWidget(highlight_box);
}

// The panel's own widgets.
void QualityPanel::connect_controls() {
  connect(measure_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    // The highlight's threshold follows the measure (a helper saw 0.300 kept for min angle): the
    // refinement's default for it, in degrees for the angles.
    const auto m = static_cast<QualityMeasure>(measure_->currentData().toInt());
    {
      const QSignalBlocker quiet(threshold_);  // (recompute highlights with the new value)
      threshold_->setValue(default_threshold(m));
      threshold_->setSuffix(measure_info(m).angle ? "°" : "");
    }
    recompute();
  });
  connect(bins_spin_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int b) {
    bins_ = b;
    recompute();
  });
  connect(use_threshold_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) {
      highlight_from_threshold();
    } else {
      clear_highlight();
    }
  });
  connect(threshold_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
    if (use_threshold_->isChecked()) highlight_from_threshold();
  });
  connect(apply_classes_, &QPushButton::clicked, this, &QualityPanel::highlight_from_classes);
  connect(shares_, &QCheckBox::toggled, this, [this] { update_charts(); });
  connect(worst_, &QPushButton::clicked, this, &QualityPanel::go_to_worst);
  connect(clear_, &QPushButton::clicked, this, &QualityPanel::clear_highlight);
}

// The linked charts: a bar or a range of bars highlights its cells.
void QualityPanel::connect_charts() {
  connect(histogram_, &views::BarChart::bar_clicked, this, [this](int bin) {
    Evaluation* e = evaluation(item_);
    if (!e) return;
    std::vector<Index> cells;
    for (std::size_t c = 0; c < e->values.size(); ++c)
      if (e->summary.histogram.bin_of(e->values[c]) == bin) cells.push_back(static_cast<Index>(c));
    set_highlight(cells, QStringLiteral("histogram bin %1").arg(histogram_->categories().value(bin)),
                  std::set<int>{bin});
  });
  connect(histogram_, &views::BarChart::range_selected, this, [this](int first, int last) {
    Evaluation* e = evaluation(item_);
    if (!e) return;
    std::vector<Index> cells;
    for (std::size_t c = 0; c < e->values.size(); ++c) {
      const auto b = e->summary.histogram.bin_of(e->values[c]);
      if (b >= first && b <= last) cells.push_back(static_cast<Index>(c));
    }
    std::set<int> bars;
    for (int b = first; b <= last; ++b) bars.insert(b);
    set_highlight(cells,
                  QStringLiteral("histogram bins %1 .. %2")
                      .arg(histogram_->categories().value(first), histogram_->categories().value(last)),
                  bars);
  });
  connect(angles_, &views::BarChart::bar_clicked, this, [this](int bin) { highlight_angle_bins(bin, bin); });
  connect(angles_, &views::BarChart::range_selected, this,
          [this](int first, int last) { highlight_angle_bins(first, last); });
  connect(classes_, &views::BarChart::bar_clicked, this, [this](int k) {
    Evaluation* e = evaluation(item_);
    if (!e || k < 0 || k >= static_cast<int>(class_order_.size())) return;
    const CellClass c = class_order_[static_cast<std::size_t>(k)];
    // The check boxes follow the bar: that class alone.
    for (std::size_t j = 0; j < class_checks_.size(); ++j) {
      const QSignalBlocker block(class_checks_[j]);
      class_checks_[j]->setChecked(static_cast<int>(j) == k);
    }
    set_highlight(filter_cells(e->base->cells.classification, {c}, min_degree_->value()),
                  QStringLiteral("%1 cells of degree >= %2 %")
                      .arg(QString::fromUtf8(std::string(class_name(c)).c_str()))
                      .arg(min_degree_->value()));
    classes_->set_selected({k});
  });
}

// The angle chart's bars first .. last: the cells with an angle in them.
void QualityPanel::highlight_angle_bins(int first, int last) {
  Evaluation* e = evaluation(item_);
  const Item* item = doc_->find(item_);
  if (!e || !item) return;
  const double width = e->base->angles.bin_width();
  std::vector<Index> cells;
  for (std::size_t c = 0; c < item->mesh->cell_count(); ++c) {
    for (const double a : cell_angles(*item->mesh, c)) {
      const int b = bin_index(e->base->angles, a);
      if (b >= first && b <= last) {
        cells.push_back(static_cast<Index>(c));
        break;
      }
    }
  }
  std::set<int> bars;
  for (int b = first; b <= last; ++b) bars.insert(b);
  angles_->set_selected(bars);
  set_highlight(cells,
                QStringLiteral("cells with an angle in %1 .. %2 deg").arg(first * width).arg((last + 1) * width));
}

QualityPanel::Evaluation* QualityPanel::evaluation(ItemId id) {
  const Item* item = doc_->find(id);
  if (!item || item->kind != ItemKind::Mesh || !item->mesh) return nullptr;
  const Mesh& mesh = *item->mesh;
  const auto measure = static_cast<QualityMeasure>(measure_->currentData().toInt());
  auto& slot = cache_[id];
  auto values_of = [&mesh](const MeshEvaluation& base, QualityMeasure m) {
    return m == QualityMeasure::Shape ? base.cells.shape : cell_quality(mesh, m);
  };
  if (!slot) {
    slot = std::make_unique<Evaluation>();
    // Items made by a job carry their evaluation; others get one here. evaluate_mesh decides what
    // the quality view covers (null: points, segments, tetrahedra in the plane).
    slot->base = item->evaluation ? item->evaluation : evaluate_mesh(mesh);
    if (!slot->base) {
      cache_.erase(id);
      return nullptr;
    }
    slot->measure = measure;
    slot->values = values_of(*slot->base, measure);
    slot->summary = quality_summary(slot->values, measure, {bins_, std::nullopt, std::nullopt, mesh.cell_dimension});
  } else if (slot->measure != measure || static_cast<int>(slot->summary.histogram.counts.size()) != bins_) {
    slot->measure = measure;
    slot->values = values_of(*slot->base, measure);
    slot->summary = quality_summary(slot->values, measure, {bins_, std::nullopt, std::nullopt, mesh.cell_dimension});
  }
  return slot.get();
}

const QualitySummary* QualityPanel::summary() const {
  auto it = cache_.find(item_);
  return it == cache_.end() || !it->second ? nullptr : &it->second->summary;
}

void QualityPanel::rebuild_class_checks() {
  auto* grid = static_cast<QGridLayout*>(class_box_->layout());
  for (QCheckBox* c : class_checks_) {
    grid->removeWidget(c);
    delete c;
  }
  class_checks_.clear();
  const Item* item = doc_->find(item_);
  class_order_ = item && item->mesh ? classes_for_dimension(item->mesh->cell_dimension) : std::vector<CellClass>{};
  int k = 0;
  for (const CellClass c : class_order_) {
    auto* check = new QCheckBox(QString::fromUtf8(std::string(class_name(c)).c_str()), class_box_);
    check->setChecked(c == CellClass::Sliver || c == CellClass::Dagger);
    grid->addWidget(check, k / 4, k % 4);
    class_checks_.push_back(check);
    ++k;
  }
}

void QualityPanel::set_item(ItemId id) {
  const Item* item = doc_->find(id);
  // The highlight belongs to the item it was made on: clear it there and in the label.
  if (views::MeshLayer* previous = scene_->mesh_layer(item_); previous && !highlight_.empty())
    previous->set_highlight({});
  if (id != item_) scene_->clear_marker();
  item_ = item && item->kind == ItemKind::Mesh && evaluation(id) ? id : 0;
  highlight_.clear();
  highlight_label_->clear();
  rebuild_class_checks();
  setEnabled(item_ != 0);
  if (!item_) {
    title_->setText(item && item->kind == ItemKind::Mesh ? "Quality needs triangles or tetrahedra."
                                                         : "Select a mesh in the document.");
    for (QLabel* l : {count_, min_, mean_, max_, highlight_label_}) l->clear();
    histogram_->set_data("Quality", {}, {});
    angles_->set_data("Angles", {}, {});
    classes_->set_data("Classes", {}, {});
    return;
  }
  title_->setText(QStringLiteral("<b>%1</b>: %2").arg(item->name.toHtmlEscaped(), Document::counts_text(*item)));
  recompute();
}

void QualityPanel::set_compare(ItemId other) {
  compare_ = other;
  // The right-hand view of a comparison gets the same colouring data, on the same scale.
  if (Evaluation* o = evaluation(compare_); o && scene_->compare_layer()) {
    const Evaluation* e = evaluation(item_);
    const double lo = e ? e->summary.histogram.lower : o->summary.histogram.lower;
    const double hi = e ? e->summary.histogram.upper : o->summary.histogram.upper;
    scene_->compare_layer()->set_quality(o->values, lo, hi, std::string(measure_name(o->measure)),
                                         lower_is_worse(o->measure));
    scene_->compare_layer()->set_classes(o->base->cells.classification);
    scene_->render();
  }
  update_charts();
}

void QualityPanel::recompute() {
  Evaluation* e = evaluation(item_);
  if (!e) return;
  const QualitySummary& s = e->summary;
  const QString unit = measure_info(s.measure).angle ? " deg" : "";
  count_->setText(count(s.count) +
                  (s.non_finite ? QStringLiteral(" (%1 degenerate)").arg(count(s.non_finite)) : QString()));
  min_->setText(QStringLiteral("%1%2 (cell %3)").arg(number(s.min), unit).arg(s.min_cell));
  mean_->setText(number(s.mean) + unit);
  max_->setText(QStringLiteral("%1%2 (cell %3)").arg(number(s.max), unit).arg(s.max_cell));
  use_threshold_->setText(lower_is_worse(s.measure) ? "cells with quality <=" : "cells with quality >=");
  if (views::MeshLayer* layer = scene_->mesh_layer(item_)) {
    layer->set_quality(e->values, s.histogram.lower, s.histogram.upper, std::string(measure_name(s.measure)),
                       lower_is_worse(s.measure));
    layer->set_classes(e->base->cells.classification);
    layer->set_highlight(highlight_);
  }
  update_charts();
  if (use_threshold_->isChecked()) highlight_from_threshold();
  scene_->render();
}

void QualityPanel::update_charts(bool histogram_only) {
  Evaluation* e = evaluation(item_);
  if (!e) return;
  const Item* item = doc_->find(item_);
  const Histogram& h = e->summary.histogram;
  std::vector<double> edges;
  const QStringList bins = bin_labels(h, edges);
  std::vector<views::BarSeriesData> series{{item->name, {}, QColor(70, 120, 190)}};
  for (const auto c : h.counts) series[0].values.push_back(static_cast<double>(c));
  {
    // The highlighted cells per bin, next to all cells: brushing in the viewport shows in the chart.
    // Always present (empty without a highlight), so the bars do not move under the mouse when a
    // click highlights.
    const auto& hc = views::kHighlightColour;
    views::BarSeriesData marked{"highlighted", std::vector<double>(h.counts.size(), 0.0),
                                QColor::fromRgbF(hc[0], hc[1], hc[2])};
    for (const Index c : highlight_)
      if (const int bin = bin_index(h, e->values[static_cast<std::size_t>(c)]); bin >= 0)
        marked.values[static_cast<std::size_t>(bin)] += 1.0;
    series.push_back(marked);
  }
  const Item* other = compare_ != item_ ? doc_->find(compare_) : nullptr;
  Evaluation* o = other ? evaluation(compare_) : nullptr;
  if (o) {
    const Histogram oh = make_histogram(o->values, h.lower, h.upper, static_cast<int>(h.counts.size()));
    views::BarSeriesData s{other->name, {}, QColor(40, 160, 120)};
    for (const auto c : oh.counts) s.values.push_back(static_cast<double>(c));
    series.push_back(s);
  }
  const QString measure = QString::fromUtf8(std::string(measure_name(e->summary.measure)).c_str());
  // Shares: each series in percent of its own mesh's cells.
  const bool shares = shares_->isChecked();
  auto as_shares = [shares](std::vector<views::BarSeriesData>& all, const std::vector<double>& totals) {
    if (!shares) return;
    for (std::size_t k = 0; k < all.size() && k < totals.size(); ++k)
      for (double& v : all[k].values) v = totals[k] > 0 ? 100.0 * v / totals[k] : 0.0;
  };
  {
    std::vector<double> totals{static_cast<double>(e->values.size()), static_cast<double>(e->values.size())};
    if (o) totals.push_back(static_cast<double>(o->values.size()));
    as_shares(series, totals);
  }
  histogram_->set_data(QStringLiteral("%1 histogram%2").arg(measure, shares ? " (% of cells)" : ""), bins, series);
  histogram_->set_bin_edges(edges);
  if (histogram_only) return;
  std::vector<views::BarSeriesData> angle_series{{item->name, {}, QColor(70, 120, 190)}};
  for (const auto c : e->base->angles.counts) angle_series[0].values.push_back(static_cast<double>(c));
  if (o) {
    views::BarSeriesData a{other->name, {}, QColor(40, 160, 120)};
    for (const auto c : o->base->angles.counts) a.values.push_back(static_cast<double>(c));
    angle_series.push_back(a);
  }
  if (shares) {
    // Each angle series in percent of its own angles.
    for (auto& a : angle_series) {
      double total = 0;
      for (double v : a.values) total += v;
      for (double& v : a.values) v = total > 0 ? 100.0 * v / total : 0.0;
    }
  }
  std::vector<double> angle_edges;
  const QStringList angle_bins = bin_labels(e->base->angles, angle_edges);
  angles_->set_data(item->mesh->cell_dimension == 3 ? "Dihedral angles (deg)" : "Angles (deg)", angle_bins,
                    angle_series);
  angles_->set_bin_edges(angle_edges);
  QStringList names;
  std::vector<QColor> colours;
  views::BarSeriesData class_series{item->name, {}, QColor(70, 120, 190)};
  for (const ClassCount& c : class_counts(e->base->cells.classification)) {
    // The count under the name: 216 blades beside 15,000 rounds make no visible bar.
    names << QStringLiteral("%1\n%2").arg(QString::fromUtf8(std::string(class_name(c.cell_class)).c_str()),
                                          QLocale(QLocale::English).toString(static_cast<qulonglong>(c.count)));
    const auto rgb = views::class_colour(c.cell_class);
    colours.push_back(
        QColor::fromRgbF(static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])));
    class_series.values.push_back(static_cast<double>(c.count));
  }
  classes_->set_data("Classes", names, {class_series}, colours);
}

void QualityPanel::set_highlight(std::vector<Index> cells, const QString& why,
                                 std::optional<std::set<int>> histogram_bins) {
  highlight_ = std::move(cells);
  // Any other highlight replaces the threshold's: its box is unticked.
  if (!threshold_highlight_) {
    const QSignalBlocker quiet(use_threshold_);
    use_threshold_->setChecked(false);
  }
  // The histogram shows the highlighted cells per bin next to all cells; its selected bars are the
  // ones the user clicked or dragged over, whose cells are all highlighted. (A picked cell or a
  // class does not select its bins: a whole bar in the highlight's colour would claim every cell
  // of the bin.)
  update_charts(true);
  histogram_->set_selected(histogram_bins.value_or(std::set<int>{}));
  if (views::MeshLayer* layer = scene_->mesh_layer(item_)) layer->set_highlight(highlight_);
  const Item* item = doc_->find(item_);
  const std::size_t total = item && item->mesh ? item->mesh->cell_count() : 0;
  const views::MeshLayer* shown = scene_->mesh_layer(item_);
  const QString dots =
      shown && shown->highlight_as_dots()
          ? QStringLiteral(" (drawn as dots at their centres: more than %1; narrow the selection to see whole cells)")
                .arg(count(views::MeshLayer::kDotsAbove))
          : QString();
  highlight_label_->setText(
      highlight_.empty() && why.isEmpty()
          ? QString()
          : QStringLiteral("%1 of %2 cells highlighted: %3%4").arg(count(highlight_.size()), count(total), why, dots));
  scene_->render();
  emit highlight_changed(item_, highlight_);
}

void QualityPanel::highlight_cells(ItemId item, std::vector<Index> cells, const QString& why) {
  if (item != item_) set_item(item);
  if (!item_) return;
  scene_->clear_marker();
  angles_->set_selected({});
  classes_->set_selected({});
  set_highlight(std::move(cells), why, std::set<int>{});
}

std::shared_ptr<const MeshEvaluation> QualityPanel::evaluation_of(ItemId id) {
  const Evaluation* e = evaluation(id);
  return e ? e->base : nullptr;
}

void QualityPanel::clear_highlight() {
  scene_->clear_marker();
  angles_->set_selected({});
  classes_->set_selected({});
  set_highlight({}, {}, std::set<int>{});
}

void QualityPanel::highlight_from_threshold() {
  Evaluation* e = evaluation(item_);
  if (!e) return;
  const double t = threshold_->value();
  const bool low_bad = lower_is_worse(e->measure);
  std::vector<Index> cells;
  for (std::size_t c = 0; c < e->values.size(); ++c) {
    const double v = e->values[c];
    if (!std::isfinite(v) || (low_bad ? v <= t : v >= t)) cells.push_back(static_cast<Index>(c));
  }
  threshold_highlight_ = true;
  set_highlight(cells, QStringLiteral("%1 %2 %3")
                           .arg(QString::fromUtf8(std::string(measure_name(e->measure)).c_str()),
                                low_bad ? "<=" : ">=", QString::number(t)));
  threshold_highlight_ = false;
}

void QualityPanel::highlight_from_classes() {
  Evaluation* e = evaluation(item_);
  if (!e) return;
  std::vector<CellClass> chosen;
  QStringList names;
  std::set<int> bars;
  for (std::size_t k = 0; k < class_checks_.size(); ++k) {
    if (!class_checks_[k]->isChecked()) continue;
    chosen.push_back(class_order_[k]);
    names << class_checks_[k]->text();
    bars.insert(static_cast<int>(k));
  }
  classes_->set_selected(bars);
  set_highlight(filter_cells(e->base->cells.classification, chosen, min_degree_->value()),
                QStringLiteral("%1 of degree >= %2 %").arg(names.join(", ")).arg(min_degree_->value()));
}

void QualityPanel::highlight_classes(const std::vector<CellClass>& classes, double min_degree) {
  min_degree_->setValue(min_degree);
  for (std::size_t k = 0; k < class_checks_.size(); ++k) {
    const QSignalBlocker block(class_checks_[k]);
    class_checks_[k]->setChecked(std::find(classes.begin(), classes.end(), class_order_[k]) != classes.end());
  }
  highlight_from_classes();
}

void QualityPanel::set_shares(bool on) { shares_->setChecked(on); }

void QualityPanel::go_to_worst() {
  Evaluation* e = evaluation(item_);
  if (!e || e->values.empty()) return;
  const auto cell = static_cast<Index>(e->summary.worst_cell);
  scene_->fly_to(item_, cell);
  cell_picked(item_, cell);
  emit message(QStringLiteral("Worst cell: ") + describe(item_, cell));
}

void QualityPanel::cell_picked(ItemId item, Index cell) {
  if (item != item_) set_item(item);
  Evaluation* e = evaluation(item_);
  const Item* it = doc_->find(item_);
  if (!e || !it || cell < 0 || static_cast<std::size_t>(cell) >= e->values.size()) return;
  set_highlight({cell}, QStringLiteral("picked cell %1").arg(cell));
  // A picked cell is no class filter: the class boxes clear (the class chart marks its class).
  for (QCheckBox* check : class_checks_) {
    const QSignalBlocker block(check);
    check->setChecked(false);
  }
  std::set<int> angle_bins;
  for (const double a : cell_angles(*it->mesh, static_cast<std::size_t>(cell)))
    if (const int bin = bin_index(e->base->angles, a); bin >= 0) angle_bins.insert(bin);
  angles_->set_selected(angle_bins);
  const CellClass c = e->base->cells.classification.classes[static_cast<std::size_t>(cell)];
  const auto pos = std::find(class_order_.begin(), class_order_.end(), c);
  classes_->set_selected(pos == class_order_.end() ? std::set<int>{}
                                                   : std::set<int>{static_cast<int>(pos - class_order_.begin())});
}

QString QualityPanel::describe(ItemId item, Index cell) {
  Evaluation* e = evaluation(item);
  const Item* it = doc_->find(item);
  if (!e || !it || cell < 0 || static_cast<std::size_t>(cell) >= e->values.size()) return {};
  const auto c = static_cast<std::size_t>(cell);
  QStringList angles;
  for (const double a : cell_angles(*it->mesh, c)) angles << QString::number(a, 'f', 1);
  return QStringLiteral("%1 cell %2: %3 %4, %5 %6 %, angles %7 deg")
      .arg(it->name)
      .arg(cell)
      .arg(QString::fromUtf8(std::string(measure_name(e->measure)).c_str()), number(e->values[c]),
           QString::fromUtf8(std::string(class_name(e->base->cells.classification.classes[c])).c_str()),
           QString::number(static_cast<double>(e->base->cells.classification.degrees[c]), 'f', 0), angles.join(' '));
}

}  // namespace amesh::app
