#include "app/image_panel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QLocale>
#include <QPainter>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "core/engines/mesher.h"
#include "core/errors.h"
#include "core/image/error_driven.h"

namespace amesh::app {
namespace {

QIcon swatch(const image::IgnoreLayer& layer) {
  QPixmap pixmap(16, 16);
  pixmap.fill(Qt::transparent);
  QPainter p(&pixmap);
  p.setPen(Qt::black);
  p.setBrush(
      QColor(static_cast<int>(layer.colour[0]), static_cast<int>(layer.colour[1]), static_cast<int>(layer.colour[2])));
  p.drawRect(1, 1, 13, 13);
  return QIcon(pixmap);
}

QString number(double v, int digits = 1) { return QLocale(QLocale::English).toString(v, 'f', digits); }
QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }

}  // namespace

ImagePanel::ImagePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent)
    : QWidget(parent),
      doc_(document),
      ops_(operations),
      scene_(scene),
      preview_jobs_(new JobRunner(this)),
      curve_jobs_(new JobRunner(this)) {
  build();
  connect(ops_, &Operations::image_meshed, this, [this](ItemId image, const image::ImageMeshReport& report) {
    if (image != item_) return;
    show_report(report);
    emit message(QStringLiteral("Image mesh: %1 vertices, %2 triangles, PSNR %3 dB")
                     .arg(count(report.vertices), count(report.triangles), number(report.fidelity.psnr_db, 2)));
  });
  connect(doc_, &Document::item_changed, this, [this](ItemId id) {
    if (id == item_ && !loading_) load_from_item();
  });
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    if (id == item_) set_item(0);
  });
  connect(preview_jobs_, &JobRunner::idle, this, [this] {
    if (preview_pending_) {
      preview_pending_ = false;
      run_preview();
    }
  });
  connect(preview_jobs_, &JobRunner::failed, this,
          [this](const QString&, const QString& why) { emit message("preview: " + why); });
  connect(curve_jobs_, &JobRunner::failed, this, [this](const QString&, const QString& why) {
    curves_label_->setText("Curves failed: " + why);
    curves_->setEnabled(true);
  });
  set_item(0);
}

ImagePanel::~ImagePanel() {
  for (JobRunner* jobs : {preview_jobs_, curve_jobs_}) {
    jobs->cancel();
    jobs->wait();
  }
}

void ImagePanel::build() {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);

  auto* importance = new QGroupBox("Vertices", this);
  auto* form = new QFormLayout(importance);
  importance_form_ = form;
  strategy_ = new QComboBox(this);
  strategy_->addItem("threshold (thesis)", "threshold");
  strategy_->addItem("error-driven", "error");
  strategy_->setToolTip(
      "Threshold: every pixel whose colour changes by more than the threshold (Table 5.1).\n"
      "Error-driven: greedy insertion up to a vertex budget or a PSNR target, least-squares colours.");
  form->addRow("Strategy", strategy_);
  target_ = new QComboBox(this);
  target_->addItem("vertex budget", "budget");
  target_->addItem("PSNR target", "psnr");
  form->addRow("Target", target_);
  auto* budget_row = new QHBoxLayout;
  budget_slider_ = new QSlider(Qt::Horizontal, this);
  budget_slider_->setRange(0, 1000);  // log scale
  budget_slider_->setToolTip("Vertices of the mesh, the boundary's included (log scale)");
  budget_spin_ = new QSpinBox(this);
  budget_spin_->setRange(3, 2000000000);
  budget_spin_->setGroupSeparatorShown(true);
  budget_row->addWidget(budget_slider_, 1);
  budget_row->addWidget(budget_spin_);
  form->addRow("Vertices", budget_row);
  psnr_spin_ = new QDoubleSpinBox(this);
  psnr_spin_->setRange(5, 150);
  psnr_spin_->setDecimals(1);
  psnr_spin_->setSingleStep(0.5);
  psnr_spin_->setSuffix(" dB");
  psnr_spin_->setValue(35);
  psnr_spin_->setToolTip("The fewest vertices whose mesh reaches this PSNR");
  form->addRow("PSNR", psnr_spin_);
  auto* threshold_row = new QHBoxLayout;
  threshold_slider_ = new QSlider(Qt::Horizontal, this);
  threshold_slider_->setRange(0, 200);  // 0.5 % steps
  threshold_slider_->setToolTip("Colour change (percent of 256, any RGBA channel) that makes a vertex important");
  threshold_spin_ = new QDoubleSpinBox(this);
  threshold_spin_->setRange(0.0, 100.0);
  threshold_spin_->setSingleStep(0.5);
  threshold_spin_->setDecimals(1);
  threshold_spin_->setSuffix(" %");
  threshold_row->addWidget(threshold_slider_, 1);
  threshold_row->addWidget(threshold_spin_);
  form->addRow("Threshold", threshold_row);
  thinning_ = new QSpinBox(this);
  thinning_->setRange(0, 50);
  thinning_->setToolTip("Iterations of symmetric thinning of thick colour transitions");
  form->addRow("Thinning", thinning_);
  important_label_ = new QLabel(this);
  important_label_->setWordWrap(true);
  form->addRow("Count", important_label_);
  show_overlay_ = new QCheckBox("Show important vertices", this);
  show_overlay_->setChecked(true);
  form->addRow(show_overlay_);
  layout->addWidget(importance);

  auto* ignore = new QGroupBox("Ignored layers", this);
  auto* ig = new QVBoxLayout(ignore);
  layers_ = new QListWidget(this);
  layers_->setMaximumHeight(90);
  ig->addWidget(layers_);
  auto* buttons = new QHBoxLayout;
  add_layer_ = new QPushButton("Add...", this);
  eyedropper_ = new QPushButton("Pick in view", this);
  eyedropper_->setCheckable(true);
  eyedropper_->setToolTip("Click a pixel in the viewport to ignore its colour");
  remove_layer_ = new QPushButton("Remove", this);
  buttons->addWidget(add_layer_);
  buttons->addWidget(eyedropper_);
  buttons->addWidget(remove_layer_);
  ig->addLayout(buttons);
  tolerance_row_ = new QWidget(this);
  auto* tol_row = new QHBoxLayout(tolerance_row_);
  tol_row->setContentsMargins(0, 0, 0, 0);
  tol_row->addWidget(new QLabel("Tolerance of the selected layer", this));
  layer_tolerance_ = new QDoubleSpinBox(this);
  layer_tolerance_->setRange(0, 100);
  layer_tolerance_->setSingleStep(0.5);
  layer_tolerance_->setSuffix(" %");
  tol_row->addWidget(layer_tolerance_);
  ig->addWidget(tolerance_row_);
  tolerance_row_->setVisible(false);  // shown while an ignored layer is selected
  transparent_ = new QCheckBox("Ignore fully transparent pixels", this);
  auto_background_ = new QCheckBox("Ignore a uniform border colour (auto background)", this);
  ig->addWidget(transparent_);
  ig->addWidget(auto_background_);
  layout->addWidget(ignore);

  auto* remesh = new QGroupBox("Remeshing", this);
  auto* rf = new QFormLayout(remesh);
  mode_ = new QComboBox(this);
  mode_->addItem("fill: one mesh over the whole image", "fill");
  mode_->addItem("holes: leave ignored areas out", "holes");
  rf->addRow("Mode", mode_);
  min_angle_ = new QDoubleSpinBox(this);
  min_angle_->setRange(0, 33);
  min_angle_->setSuffix(" deg");
  min_angle_->setSpecialValueText("off");
  rf->addRow("Minimum angle", min_angle_);
  max_area_ = new QDoubleSpinBox(this);
  max_area_->setRange(0, 1e9);
  max_area_->setDecimals(1);
  max_area_->setSpecialValueText("off");
  max_area_->setSuffix(" px^2");
  rf->addRow("Maximum area", max_area_);
  classes_ = new QSpinBox(this);
  classes_->setRange(0, 32);
  classes_->setSpecialValueText("off");
  classes_->setToolTip("k-means colour classes of the triangles become region ids");
  rf->addRow("Colour classes", classes_);
  colours_ = new QComboBox(this);
  colours_->addItem("auto", "auto");
  colours_->addItem("sampled", "sampled");
  colours_->addItem("fitted (least squares)", "fitted");
  colours_->setToolTip(
      "Auto: sampled for the threshold strategy, fitted for the error-driven one.\nSampled: the image's colour at each "
      "vertex.\nFitted: the vertex colours whose interpolation is closest to the image.");
  rf->addRow("Vertex colours", colours_);
  engine_ = new QComboBox(this);
  for (const std::string& name : engines::engine_names()) {
    if (engines::make_engine(name)->capabilities().dimension == 2) engine_->addItem(QString::fromStdString(name));
  }
  rf->addRow("Engine", engine_);
  live_ = new QCheckBox("Live preview of the remeshed result", this);
  live_->setChecked(true);
  rf->addRow(live_);
  layout->addWidget(remesh);

  create_ = new QPushButton("Create mesh", this);
  create_->setToolTip("Add the image mesh with these parameters to the document");
  layout->addWidget(create_);
  report_ = new QTableWidget(0, 2, this);
  report_->horizontalHeader()->setVisible(false);
  report_->verticalHeader()->setVisible(false);
  report_->horizontalHeader()->setStretchLastSection(true);
  report_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  report_->setMinimumHeight(150);
  layout->addWidget(report_, 1);

  // The rate-distortion chart goes to the chart dock (charts()); its button stays here too.
  charts_ = new QWidget(this);
  charts_->hide();
  auto* rl = new QVBoxLayout(charts_);
  rl->setContentsMargins(0, 0, 0, 0);
  rate_chart_ = new views::RateChart(charts_);
  rate_chart_->setToolTip("PSNR over vertices for both strategies; click a point to use its setting");
  rl->addWidget(rate_chart_, 1);
  auto* curve_row = new QHBoxLayout;
  curves_ = new QPushButton("Compute curves", charts_);
  curves_->setToolTip("Mesh the image at several thresholds and vertex budgets (in the background)");
  curves_label_ =
      new QLabel("Both strategies' PSNR over vertices for the selected image: press Compute curves.", charts_);
  curves_label_->setWordWrap(true);
  curve_row->addWidget(curves_);
  curve_row->addWidget(curves_label_, 1);
  rl->addLayout(curve_row);
  auto* panel_curves = new QPushButton("Rate-distortion curves", this);
  panel_curves->setToolTip("Compute both strategies' curves and show them in the chart dock");
  layout->insertWidget(layout->indexOf(create_) + 1, panel_curves);
  connect(panel_curves, &QPushButton::clicked, this, [this] {
    compute_curves();
    emit charts_wanted();
  });

  debounce_ = new QTimer(this);
  debounce_->setSingleShot(true);
  debounce_->setInterval(250);
  connect(debounce_, &QTimer::timeout, this, &ImagePanel::run_preview);

  // One slider drag (press .. release) is one undo step; every other change is a step of its own.
  connect(threshold_slider_, &QSlider::sliderPressed, this, [this] { gesture_ = ++gestures_; });
  connect(threshold_slider_, &QSlider::sliderReleased, this, [this] { gesture_ = 0; });
  connect(threshold_slider_, &QSlider::valueChanged, this, [this](int v) {
    if (loading_) return;
    loading_ = true;
    threshold_spin_->setValue(v / 2.0);
    loading_ = false;
    push_params();
  });
  connect(threshold_spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    if (loading_) return;
    loading_ = true;
    threshold_slider_->setValue(static_cast<int>(std::lround(v * 2)));
    loading_ = false;
    push_params();
  });
  connect(budget_slider_, &QSlider::sliderPressed, this, [this] { gesture_ = ++gestures_; });
  connect(budget_slider_, &QSlider::sliderReleased, this, [this] { gesture_ = 0; });
  connect(budget_slider_, &QSlider::valueChanged, this, [this](int v) {
    if (loading_) return;
    loading_ = true;
    budget_spin_->setValue(static_cast<int>(budget_at(v)));
    loading_ = false;
    push_params();
  });
  connect(budget_spin_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
    if (loading_) return;
    loading_ = true;
    budget_slider_->setValue(position_of_budget(static_cast<std::size_t>(v)));
    loading_ = false;
    push_params();
  });
  for (QComboBox* combo : {strategy_, target_})
    connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
      update_strategy_rows();
      push_params();
    });
  connect(psnr_spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  connect(colours_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { push_params(); });
  connect(curves_, &QPushButton::clicked, this, &ImagePanel::compute_curves);
  connect(rate_chart_, &views::RateChart::point_clicked, this, [this](int series, int index) {
    const Item* item = doc_->find(item_);
    if (!item || curves_item_ != item_) return;  // curves of another image
    const views::RatePoint& point = rate_chart_->curve(series)[static_cast<std::size_t>(index)];
    image::ImageMeshParams p = params_from_widgets();
    if (series == 0) {
      p.strategy = image::Strategy::Threshold;
      p.threshold_percent = point.parameter;
      p.vertices = 0;
      p.psnr_db = 0;
    } else {
      p.strategy = image::Strategy::Error;
      p.vertices = static_cast<std::size_t>(point.parameter);  // the budget (vertices may hold Steiner points too)
      p.psnr_db = 0;
    }
    ops_->set_image_params(item_, p);
    emit message(series == 0
                     ? QStringLiteral("Threshold %1 % from the rate-distortion chart").arg(number(point.parameter))
                     : QStringLiteral("Vertex budget %1 from the rate-distortion chart").arg(count(p.vertices)));
  });
  for (QSpinBox* spin : {thinning_, classes_})
    connect(spin, qOverload<int>(&QSpinBox::valueChanged), this, [this] { push_params(); });
  for (QDoubleSpinBox* spin : {min_angle_, max_area_, layer_tolerance_})
    connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  for (QCheckBox* check : {transparent_, auto_background_})
    connect(check, &QCheckBox::toggled, this, [this] { push_params(); });
  for (QComboBox* combo : {mode_, engine_})
    connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { push_params(); });
  connect(layers_, &QListWidget::currentRowChanged, this, [this](int row) {
    const Item* item = doc_->find(item_);
    const bool valid = item && row >= 0 && row < static_cast<int>(item->params.layers.ignore.size());
    tolerance_row_->setVisible(valid);
    if (!valid) return;
    loading_ = true;
    layer_tolerance_->setValue(item->params.layers.ignore[static_cast<std::size_t>(row)].tolerance_percent);
    loading_ = false;
  });
  connect(add_layer_, &QPushButton::clicked, this, [this] {
    const QColor c = QColorDialog::getColor(Qt::white, this, "Colour to ignore", QColorDialog::ShowAlphaChannel);
    if (!c.isValid() || !doc_->find(item_)) return;
    image::ImageMeshParams p = params_from_widgets();
    p.layers.ignore.push_back({{static_cast<float>(c.red()), static_cast<float>(c.green()),
                                static_cast<float>(c.blue()), static_cast<float>(c.alpha())},
                               c.alpha() != 255,
                               eyedropper_tolerance});
    ops_->set_image_params(item_, p);
  });
  connect(remove_layer_, &QPushButton::clicked, this, [this] {
    const int row = layers_->currentRow();
    image::ImageMeshParams p = params_from_widgets();
    if (row < 0 || row >= static_cast<int>(p.layers.ignore.size())) return;
    p.layers.ignore.erase(p.layers.ignore.begin() + row);
    ops_->set_image_params(item_, p);
  });
  connect(show_overlay_, &QCheckBox::toggled, this, [this] { refresh_overlay(); });
  connect(live_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) {
      schedule_preview();
    } else {
      scene_->set_preview(0, nullptr);
    }
  });
  connect(create_, &QPushButton::clicked, this, &ImagePanel::create_mesh);
}

void ImagePanel::set_item(ItemId id) {
  const Item* item = doc_->find(id);
  // A mesh made from an image selects its image.
  if (item && item->kind == ItemKind::Mesh && item->parent) {
    const Item* parent = doc_->find(item->parent);
    if (parent && parent->kind == ItemKind::Image) item = parent;
  }
  const ItemId new_id = item && item->kind == ItemKind::Image ? item->id : 0;
  if (new_id == item_ && new_id != 0) return;
  item_ = new_id;
  has_preview_ = false;
  if (curves_item_ != item_) {
    rate_chart_->set_curves({}, {});
    rate_chart_->set_current(0, 0);
    curves_item_ = 0;
    curves_params_.reset();
    curves_label_->setText("Both strategies' PSNR over vertices for the selected image: press Compute curves.");
  }
  scene_->set_preview(0, nullptr);
  setEnabled(item_ != 0);
  if (!item_) {
    title_->setText("Select an image in the document (File > Open Image...).");
    scene_->clear_overlay();
    important_label_->clear();
    report_->setRowCount(0);
    return;
  }
  load_from_item();
}

void ImagePanel::load_from_item() {
  const Item* item = doc_->find(item_);
  if (!item || !item->image) return;
  title_->setText(QStringLiteral("<b>%1</b>: %2 x %3 pixels")
                      .arg(item->name.toHtmlEscaped())
                      .arg(item->image->width)
                      .arg(item->image->height));
  if (pipeline_item_ != item_) {
    pipeline_ = std::make_unique<image::ImagePipeline>(*item->image);
    pipeline_->set_insertion_time_limit(0.1);  // the overlay's greedy insertion, in slices
    set_min_budget(3);
    pipeline_item_ = item_;
  }
  if (item->params.vertices == 0) {
    // A first budget: a tenth of the pixels, at most 10,000 vertices.
    loading_ = true;
    budget_spin_->setValue(static_cast<int>(std::clamp<std::size_t>(item->image->pixel_count() / 10, 3, 10000)));
    loading_ = false;
  }
  widgets_from_params(item->params);
  refresh_overlay();
  schedule_preview();
}

std::size_t ImagePanel::budget_at(int position) const {
  const Item* item = doc_->find(item_);
  const double lo = static_cast<double>(min_budget_);
  const double hi = std::max(lo + 1, item && item->image ? static_cast<double>(item->image->pixel_count()) : 1e6);
  return static_cast<std::size_t>(std::llround(lo * std::pow(hi / lo, std::clamp(position, 0, 1000) / 1000.0)));
}

int ImagePanel::position_of_budget(std::size_t vertices) const {
  const Item* item = doc_->find(item_);
  const double lo = static_cast<double>(min_budget_);
  const double hi = std::max(lo + 1, item && item->image ? static_cast<double>(item->image->pixel_count()) : 1e6);
  const double v = std::clamp(static_cast<double>(vertices), lo, hi);
  return static_cast<int>(std::lround(1000.0 * std::log(v / lo) / std::log(hi / lo)));
}

void ImagePanel::set_min_budget(std::size_t vertices) {
  if (vertices == min_budget_) return;
  min_budget_ = std::max<std::size_t>(3, vertices);
  const bool was = loading_;
  loading_ = true;
  const int before = budget_spin_->value();
  budget_spin_->setMinimum(static_cast<int>(std::min<std::size_t>(min_budget_, 2000000000)));
  budget_slider_->setValue(position_of_budget(static_cast<std::size_t>(budget_spin_->value())));
  loading_ = was;
  // A budget the spin box had to raise goes to the document too (after this update, not inside it).
  const Item* item = doc_->find(item_);
  if (budget_spin_->value() != before && item && item->params.strategy == image::Strategy::Error &&
      item->params.vertices > 0 && item->params.vertices < min_budget_)
    QTimer::singleShot(0, this, [this] { push_params(); });
}

void ImagePanel::update_strategy_rows() {
  const bool error = strategy_->currentData().toString() == "error";
  const bool budget = target_->currentData().toString() == "budget";
  importance_form_->setRowVisible(1, error);             // target
  importance_form_->setRowVisible(2, error && budget);   // vertices
  importance_form_->setRowVisible(3, error && !budget);  // PSNR
  importance_form_->setRowVisible(4, !error);            // threshold
  importance_form_->setRowVisible(5, !error);            // thinning
}

image::ImageMeshParams ImagePanel::params_from_widgets() const {
  image::ImageMeshParams p;
  if (const Item* item = doc_->find(item_)) p = item->params;
  p.strategy = strategy_->currentData().toString() == "error" ? image::Strategy::Error : image::Strategy::Threshold;
  const bool budget = target_->currentData().toString() == "budget";
  p.vertices = budget ? static_cast<std::size_t>(budget_spin_->value()) : 0;
  p.psnr_db = budget ? 0.0 : psnr_spin_->value();
  p.remesh.colours = image::parse_vertex_colours(colours_->currentData().toString().toStdString());
  p.threshold_percent = threshold_spin_->value();
  p.thinning_iterations = thinning_->value();
  p.layers.ignore_transparent = transparent_->isChecked();
  p.layers.auto_background = auto_background_->isChecked();
  const int row = layers_->currentRow();
  if (row >= 0 && row < static_cast<int>(p.layers.ignore.size()))
    p.layers.ignore[static_cast<std::size_t>(row)].tolerance_percent = layer_tolerance_->value();
  p.remesh.mode = mode_->currentData().toString() == "holes" ? image::FillMode::Holes : image::FillMode::Fill;
  p.remesh.min_angle = min_angle_->value();
  p.remesh.max_area = max_area_->value();
  p.remesh.classes = classes_->value();
  p.remesh.engine = engine_->currentText().toStdString();
  return p;
}

void ImagePanel::widgets_from_params(const image::ImageMeshParams& p) {
  loading_ = true;
  strategy_->setCurrentIndex(p.strategy == image::Strategy::Error ? 1 : 0);
  target_->setCurrentIndex(p.psnr_db > 0 ? 1 : 0);
  if (p.vertices > 0) budget_spin_->setValue(static_cast<int>(std::min<std::size_t>(p.vertices, 2000000000)));
  budget_slider_->setValue(position_of_budget(static_cast<std::size_t>(budget_spin_->value())));
  if (p.psnr_db > 0) psnr_spin_->setValue(p.psnr_db);
  colours_->setCurrentIndex(colours_->findData(QString::fromUtf8(image::vertex_colours_name(p.remesh.colours).data())));
  update_strategy_rows();
  threshold_spin_->setValue(p.threshold_percent);
  threshold_slider_->setValue(static_cast<int>(std::lround(p.threshold_percent * 2)));
  thinning_->setValue(p.thinning_iterations);
  transparent_->setChecked(p.layers.ignore_transparent);
  auto_background_->setChecked(p.layers.auto_background);
  mode_->setCurrentIndex(p.remesh.mode == image::FillMode::Holes ? 1 : 0);
  min_angle_->setValue(p.remesh.min_angle);
  max_area_->setValue(p.remesh.max_area);
  classes_->setValue(p.remesh.classes);
  const int engine = engine_->findText(QString::fromStdString(p.remesh.engine));
  if (engine >= 0) engine_->setCurrentIndex(engine);
  update_layers_list(p);
  loading_ = false;
}

void ImagePanel::update_layers_list(const image::ImageMeshParams& p) {
  const int row = layers_->currentRow();
  layers_->clear();
  for (const image::IgnoreLayer& layer : p.layers.ignore)
    layers_->addItem(new QListWidgetItem(swatch(layer), QString::fromStdString(image::format_ignore_layer(layer))));
  if (row >= 0 && row < layers_->count()) layers_->setCurrentRow(row);
  const bool selected = layers_->currentRow() >= 0 && layers_->currentRow() < static_cast<int>(p.layers.ignore.size());
  if (selected) {
    const bool was = loading_;
    loading_ = true;
    layer_tolerance_->setValue(p.layers.ignore[static_cast<std::size_t>(layers_->currentRow())].tolerance_percent);
    loading_ = was;
  }
  tolerance_row_->setVisible(selected);
}

void ImagePanel::push_params() {
  if (loading_ || !doc_->find(item_)) return;
  loading_ = true;  // the document change comes back as item_changed: do not reload the widgets
  ops_->set_image_params(item_, params_from_widgets(), gesture_);  // 0 outside a slider drag
  loading_ = false;
  const Item* item = doc_->find(item_);
  if (item) update_layers_list(item->params);
  schedule_overlay();
  schedule_preview();
}

void ImagePanel::schedule_overlay() {
  if (overlay_pending_) return;
  overlay_pending_ = true;
  // After the events already queued (the rest of a drag): only the latest value is computed.
  QTimer::singleShot(0, this, [this] {
    overlay_pending_ = false;
    refresh_overlay();
  });
}

void ImagePanel::refresh_overlay() {
  const Item* item = doc_->find(item_);
  if (!item || !pipeline_) return;
  QElapsedTimer timer;
  timer.start();
  try {
    const bool error = item->params.strategy == image::Strategy::Error;
    // The slider starts at the boundary's vertices (known once the inserter is made; under quality
    // bounds its quality mesh's, Steiner points included).
    if (error) set_min_budget(pipeline_->smallest_budget(item->params));
    // Under quality bounds the error strategy chooses its pixels on the quality mesh, which only
    // the preview makes: the overlay shows the preview's vertices when it arrives (none until then).
    if (error && (item->params.remesh.min_angle > 0 || item->params.remesh.max_area > 0)) {
      scene_->clear_overlay();
      QString text = item->params.vertices
                         ? QStringLiteral("at most %1 vertices with Steiner points, ").arg(count(item->params.vertices))
                         : QString();
      text += live_->isChecked()
                  ? QStringLiteral("pixels chosen on the quality mesh (the dots: the preview's vertices)")
                  : QStringLiteral("pixels chosen on the quality mesh (turn on the live preview to see them)");
      important_label_->setText(text);
      return;
    }
    const auto& mask = pipeline_->important(item->params);
    std::size_t vertices = 0, boundary = 0;
    double running = 0;
    if (error) {
      image::GreedyInserter& greedy = pipeline_->greedy(item->params);
      vertices = item->params.vertices ? std::min(item->params.vertices, greedy.vertex_count())
                                       : greedy.prefix_reaching(item->params.psnr_db);
      boundary = greedy.initial_count();
      running = greedy.running_psnr(vertices);
      important_ = thinned_ = vertices;
    } else {
      important_ = pipeline_->important_before();
      thinned_ = pipeline_->important_after();
    }
    if (show_overlay_->isChecked()) {
      scene_->set_overlay(item_, mask, item->image->width, item->image->height);
    } else {
      scene_->clear_overlay();
    }
    overlay_ms_ = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    overlay_threshold_ = item->params.threshold_percent;
    // A long insertion goes on in slices between events: the overlay grows, the window stays live.
    if (pipeline_->insertion_pending()) schedule_overlay();
    if (error && pipeline_->insertion_pending()) {
      important_label_->setText(QStringLiteral("inserting... %1 vertices so far (%2 boundary)")
                                    .arg(count(pipeline_->greedy(item->params).vertex_count()), count(boundary)));
    } else if (error) {
      important_label_->setText(QStringLiteral("%1 vertices (%2 boundary), %3 sampled (%4 ms)")
                                    .arg(count(vertices), count(boundary),
                                         std::isfinite(running) ? number(running, 2) + " dB" : QStringLiteral("exact"),
                                         number(overlay_ms_, 1)));
    } else {
      important_label_->setText(QStringLiteral("%1 important, %2 after thinning (%3 ms)")
                                    .arg(count(important_), count(thinned_), number(overlay_ms_, 1)));
    }
  } catch (const std::exception& e) {
    important_label_->setText(QString::fromUtf8(e.what()));
    scene_->clear_overlay();
  }
}

void ImagePanel::schedule_preview() {
  if (!live_->isChecked() || !item_) return;
  debounce_->start();
}

void ImagePanel::run_preview() {
  const Item* item = doc_->find(item_);
  if (!item || !pipeline_ || !live_->isChecked()) return;
  if (preview_jobs_->busy()) {
    preview_jobs_->cancel();
    preview_pending_ = true;
    return;
  }
  const image::ImageMeshParams params = item->params;
  std::shared_ptr<image::PixelDomain> domain;
  std::shared_ptr<std::vector<std::uint8_t>> mask;
  try {
    if (params.strategy == image::Strategy::Threshold) {  // (the error strategy's job makes its own)
      domain = std::make_shared<image::PixelDomain>(pipeline_->domain(params.layers));
      mask = std::make_shared<std::vector<std::uint8_t>>(pipeline_->important(params));
    } else if (params.vertices > 0 && params.vertices < min_budget_) {
      throw InvalidArgumentError("the budget is below the boundary's vertices");
    }
  } catch (const std::exception&) {
    scene_->set_preview(0, nullptr);  // the overlay's label says what is wrong
    has_preview_ = false;
    report_->setRowCount(0);
    return;
  }
  const bool error = params.strategy == image::Strategy::Error;
  const std::size_t before = pipeline_->important_before();
  auto picture = item->image;
  const ItemId id = item_;
  preview_jobs_->start(
      "preview", [this, picture, domain, mask, params, id, before, error](Progress& progress) -> JobRunner::Apply {
        std::shared_ptr<image::ImageMeshResult> result;
        bool quality = false;  // under quality bounds the overlay shows the preview's vertices
        if (error) {
          // The error strategy's mesh is its own triangulation (flips) or the PSNR search's: a greedy
          // run of its own here (the panel's inserter serves the overlay on the GUI thread), so the
          // preview is exactly what Create mesh makes.
          image::ImagePipeline own(*picture);
          result = std::make_shared<image::ImageMeshResult>(own.run(params, nullptr, &progress));
          quality = result->report.quality_insertion;
        } else {
          result = std::make_shared<image::ImageMeshResult>(
              image::remesh_image(*picture, *domain, *mask, params, nullptr, &progress));
          result->report.important_before = before;
        }
        return [this, result, id, quality] {
          if (id != item_) return;
          preview_ = result->report;
          has_preview_ = true;
          show_report(preview_);
          // (The polish moves vertices off the chosen pixels, and Steiner points are vertices too.)
          if (quality && show_overlay_->isChecked()) scene_->set_overlay_points(id, result->mesh.points);
          if (live_->isChecked()) scene_->set_preview(id, std::make_shared<const Mesh>(std::move(result->mesh)));
        };
      });
}

void ImagePanel::create_mesh() {
  if (item_) ops_->create_image_mesh(item_);
}

void ImagePanel::show_report(const image::ImageMeshReport& r) {
  const bool error = r.strategy == image::Strategy::Error;
  const QString strategy = !error     ? QStringLiteral("threshold")
                           : r.budget ? QStringLiteral("error-driven, budget %1 vertices%2")
                                            .arg(count(r.budget), r.quality_insertion ? " with Steiner points" : "")
                                      : QStringLiteral("error-driven, target %1 dB (%2 meshes searched)")
                                            .arg(number(r.psnr_target, 1))
                                            .arg(r.search_meshes);
  const QString chosen =
      !error ? QStringLiteral("%1, %2 after thinning").arg(count(r.important_before), count(r.important_after))
      : r.quality_insertion ? QStringLiteral("%1 (%2 on the boundary; chosen on the quality mesh, %3 meshes made)")
                                  .arg(count(r.important_before), count(r.greedy_initial), count(r.search_meshes))
                            : QStringLiteral("%1 (%2 on the boundary; greedy with sampled colours %3 dB)")
                                  .arg(count(r.important_before), count(r.greedy_initial), number(r.greedy_psnr, 2));
  const std::vector<std::pair<QString, QString>> rows = {
      {"Strategy", strategy},
      {"Pixels", QStringLiteral("%1 (%2 x %3), %4 kept")
                     .arg(count(r.pixels))
                     .arg(r.width)
                     .arg(r.height)
                     .arg(count(r.kept_pixels))},
      {error ? "Chosen pixels" : "Important vertices", chosen},
      {"Engine input",
       QStringLiteral("%1 points, %2 boundary segments").arg(count(r.input_points), count(r.constraints))},
      {"Vertices", count(r.vertices)},
      {"Triangles", count(r.triangles)},
      {"Steiner points", count(r.steiner_points)},
      {"Minimum angle", number(r.min_angle, 2) + " deg"},
      {"PSNR", (std::isfinite(r.fidelity.psnr_db) ? number(r.fidelity.psnr_db, 2) + " dB" : QStringLiteral("exact")) +
                   ", " + QString::fromUtf8(image::vertex_colours_name(r.colours).data()) + " colours"},
      {"Compression", number(r.compression, 1) + " pixels per vertex"},
      {"Time",
       error ? QStringLiteral("classify %1, insertion %2, remesh %3, colours %4 ms")
                   .arg(number(1000 * r.times.classify), number(1000 * r.times.importance),
                        number(1000 * r.times.remesh), number(1000 * r.times.colour))
             : QStringLiteral("classify %1, mask %2, thinning %3, remesh %4, colours %5 ms")
                   .arg(number(1000 * r.times.classify), number(1000 * r.times.importance),
                        number(1000 * r.times.thinning), number(1000 * r.times.remesh), number(1000 * r.times.colour))},
  };
  report_->setRowCount(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(static_cast<int>(i), 0, new QTableWidgetItem(rows[i].first));
    report_->setItem(static_cast<int>(i), 1, new QTableWidgetItem(rows[i].second));
  }
  report_->resizeColumnToContents(0);
  rate_chart_->set_current(static_cast<double>(r.vertices), r.fidelity.psnr_db);
  if (const Item* item = doc_->find(item_); item && curves_params_) {
    const image::ImageMeshParams& c = *curves_params_;
    const bool same = c.layers == item->params.layers && c.remesh.mode == item->params.remesh.mode &&
                      c.remesh.min_angle == item->params.remesh.min_angle &&
                      c.remesh.colours == item->params.remesh.colours;
    if (!same) curves_label_->setText("The curves are for other layers, mode, angle or colours: Compute curves again.");
  }
}

void ImagePanel::compute_curves() {
  const Item* item = doc_->find(item_);
  if (!item || !item->image) return;
  const image::ImageMeshParams params = item->params;
  auto picture = item->image;
  const ItemId id = item_;
  if (curve_jobs_->busy()) {
    curves_label_->setText("Still computing the curves (of the image selected when they started).");
    return;
  }
  curves_->setEnabled(false);
  curves_label_->setText("Computing...");
  curve_jobs_->start("rate-distortion curves", [this, picture, params, id](Progress& progress) -> JobRunner::Apply {
    QElapsedTimer timer;
    timer.start();
    image::ImagePipeline local(*picture);
    const std::vector<double> thresholds{1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
    const int budgets = 10, total = static_cast<int>(thresholds.size()) + budgets;
    int done = 0;
    auto next = [&](const std::string& what) {
      progress.stage(what);
      Progress part = progress.part(static_cast<double>(done) / total, static_cast<double>(done + 1) / total);
      ++done;
      return part;
    };
    auto th = std::make_shared<std::vector<views::RatePoint>>(), er = std::make_shared<std::vector<views::RatePoint>>();
    image::ImageMeshParams t = params;
    t.strategy = image::Strategy::Threshold;
    double most = 0, fewest = 1e300;
    for (const double threshold : thresholds) {
      t.threshold_percent = threshold;
      Progress part = next("threshold " + std::to_string(static_cast<int>(threshold)) + " %");
      const image::ImageMeshResult r = local.run(t, nullptr, &part);
      th->push_back({static_cast<double>(r.report.vertices), r.report.fidelity.psnr_db, threshold});
      most = std::max(most, static_cast<double>(r.report.vertices));
      fewest = std::min(fewest, static_cast<double>(r.report.vertices));
    }
    image::ImageMeshParams e = params;
    e.strategy = image::Strategy::Error;
    e.psnr_db = 0;
    const double smallest = static_cast<double>(local.greedy(e).initial_count());
    const double lo = std::max(smallest, fewest / 2), hi = std::max(lo * 16, most);
    for (int k = 0; k < budgets; ++k) {
      e.vertices = static_cast<std::size_t>(std::llround(lo * std::pow(hi / lo, k / (budgets - 1.0))));
      Progress part = next("budget " + std::to_string(e.vertices));
      const image::ImageMeshResult r = local.run(e, nullptr, &part);
      er->push_back(
          {static_cast<double>(r.report.vertices), r.report.fidelity.psnr_db, static_cast<double>(e.vertices)});
      if (r.report.vertices < e.vertices) break;  // exact: larger budgets add nothing
    }
    const double seconds = static_cast<double>(timer.elapsed()) / 1000.0;
    return [this, th, er, id, params, seconds] {
      curves_->setEnabled(true);
      if (id != item_) {
        curves_label_->setText("The curves were for another image: press Compute curves again.");
        return;
      }
      rate_chart_->set_curves(*th, *er);
      curves_item_ = id;
      curves_params_ = params;
      curves_label_->setText(QStringLiteral("%1 meshes in %2 s, for these layers, mode and colours")
                                 .arg(th->size() + er->size())
                                 .arg(number(seconds, 1)));
    };
  });
}

bool ImagePanel::eyedropper_armed() const { return eyedropper_->isChecked() && item_ != 0; }

void ImagePanel::pick_colour_at(double x, double y) {
  eyedropper_->setChecked(false);
  const Item* item = doc_->find(item_);
  if (!item || !item->image) return;
  const int px = static_cast<int>(std::floor(x));
  const int row = item->image->height - 1 - static_cast<int>(std::floor(y));
  if (px < 0 || row < 0 || px >= item->image->width || row >= item->image->height) {
    emit message("The eyedropper needs a click on the image.");
    return;
  }
  image::ImageMeshParams p = params_from_widgets();
  const image::Rgba c = item->image->at(px, row);
  p.layers.ignore.push_back({c, true, eyedropper_tolerance});
  ops_->set_image_params(item_, p);
  emit message(QStringLiteral("Ignoring %1 (pixel %2, %3)")
                   .arg(QString::fromStdString(image::format_ignore_layer(p.layers.ignore.back())))
                   .arg(px)
                   .arg(row));
}

}  // namespace amesh::app
