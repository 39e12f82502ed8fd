#include "app/image_panel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "app/image_report.h"
#include "core/engines/mesher.h"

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

constexpr std::size_t kMostVertices = 2000000000;  // the budget spin box's maximum

}  // namespace

ImagePanel::ImagePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent)
    : QWidget(parent), doc_(document), ops_(operations), preview_(new ImagePreview(document, scene, this)) {
  build();
  connect(ops_, &Operations::image_meshed, this, [this](ItemId image, const image::ImageMeshReport& report) {
    if (image != item_) return;
    show_report(report);
    emit message(QStringLiteral("Image mesh: %1 vertices, %2 triangles, PSNR %3 dB")
                     .arg(format_count(report.vertices), format_count(report.triangles),
                          format_number(report.fidelity.psnr_db, 2)));
  });
  connect(doc_, &Document::item_changed, this, [this](ItemId id) {
    if (id == item_ && !loading_) load_from_item();
  });
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    if (id == item_) set_item(0);
  });
  set_item(0);
}

ImagePanel::~ImagePanel() {
  for (JobRunner* jobs : {preview_jobs(), curve_jobs()}) {
    jobs->cancel();
    jobs->wait();
  }
}

void ImagePanel::build() {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);
  build_vertices(layout);
  build_layers(layout);
  build_remeshing(layout);
  build_results(layout);
  connect_vertices();
  connect_layers();
  connect_remeshing();
  connect_preview();
}

void ImagePanel::build_vertices(QVBoxLayout* layout) {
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
  budget_ = new SliderSpin(SliderSpin::Values::Integer, SliderSpin::Scale::Log, this);
  budget_->set_slider_tooltip("Vertices of the mesh, the boundary's included (log scale)");
  budget_->set_range(3, static_cast<double>(kMostVertices));
  budget_->set_group_separator_shown(true);
  update_budget_scale();
  form->addRow("Vertices", budget_);
  psnr_spin_ = new QDoubleSpinBox(this);
  psnr_spin_->setRange(5, 150);
  psnr_spin_->setDecimals(1);
  psnr_spin_->setSingleStep(0.5);
  psnr_spin_->setSuffix(" dB");
  psnr_spin_->setValue(35);
  psnr_spin_->setToolTip("The fewest vertices whose mesh reaches this PSNR");
  form->addRow("PSNR", psnr_spin_);
  threshold_ = new SliderSpin(SliderSpin::Values::Decimal, SliderSpin::Scale::Linear, this);
  threshold_->set_slider_tooltip("Colour change (percent of 256, any RGBA channel) that makes a vertex important");
  threshold_->set_range(0.0, 100.0);
  threshold_->set_single_step(0.5);  // also one slider step
  threshold_->set_decimals(1);
  threshold_->set_suffix(" %");
  form->addRow("Threshold", threshold_);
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
}

void ImagePanel::build_layers(QVBoxLayout* layout) {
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
  // (Applied on Enter or when the field loses focus: applied per keystroke, "10" became 1.00.)
  layer_tolerance_->setKeyboardTracking(false);
  tol_row->addWidget(layer_tolerance_);
  ig->addWidget(tolerance_row_);
  tolerance_row_->setVisible(false);  // shown while an ignored layer is selected
  transparent_ = new QCheckBox("Ignore fully transparent pixels", this);
  auto_background_ = new QCheckBox("Ignore a uniform border colour (auto background)", this);
  ig->addWidget(transparent_);
  ig->addWidget(auto_background_);
  layout->addWidget(ignore);
}

void ImagePanel::build_remeshing(QVBoxLayout* layout) {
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
    const auto e = engines::make_engine(name);
    if (e->capabilities().dimension != 2) continue;
    engine_->addItem(QString::fromStdString(name));
    engine_->setItemData(engine_->count() - 1,
                         QString::fromStdString(e->description() + ".\n" + e->capabilities().guarantees),
                         Qt::ToolTipRole);
  }
  rf->addRow("Engine", engine_);
  live_ = new QCheckBox("Live preview of the remeshed result", this);
  live_->setChecked(true);
  rf->addRow(live_);
  layout->addWidget(remesh);
}

void ImagePanel::build_results(QVBoxLayout* layout) {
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
  curves_ = new ImageCurves(doc_, this);
  curves_->hide();
  auto* panel_curves = new QPushButton("Rate-distortion curves", this);
  panel_curves->setToolTip("Compute both strategies' curves and show them in the chart dock");
  layout->insertWidget(layout->indexOf(create_) + 1, panel_curves);
  connect(panel_curves, &QPushButton::clicked, this, [this] {
    curves_->compute();
    emit charts_wanted();
  });
}

void ImagePanel::connect_vertices() {
  // One slider drag (press .. release) is one undo step; every other change is a step of its own.
  for (SliderSpin* pair : {threshold_, budget_}) {
    connect(pair, &SliderSpin::slider_pressed, this, [this] { gesture_ = ++gestures_; });
    connect(pair, &SliderSpin::slider_released, this, [this] { gesture_ = 0; });
    connect(pair, &SliderSpin::value_changed, this, [this] { push_params(); });
  }
  for (QComboBox* combo : {strategy_, target_})
    connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
      update_strategy_rows();
      push_params();
    });
  connect(psnr_spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  connect(thinning_, qOverload<int>(&QSpinBox::valueChanged), this, [this] { push_params(); });
  connect(curves_, &ImageCurves::point_chosen, this, &ImagePanel::use_chart_point);
}

void ImagePanel::connect_layers() {
  connect(layer_tolerance_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  for (QCheckBox* check : {transparent_, auto_background_})
    connect(check, &QCheckBox::toggled, this, [this] { push_params(); });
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
}

void ImagePanel::connect_remeshing() {
  connect(classes_, qOverload<int>(&QSpinBox::valueChanged), this, [this] { push_params(); });
  for (QDoubleSpinBox* spin : {min_angle_, max_area_})
    connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  for (QComboBox* combo : {mode_, engine_, colours_})
    connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { push_params(); });
  connect(create_, &QPushButton::clicked, this, &ImagePanel::create_mesh);
}

void ImagePanel::connect_preview() {
  connect(show_overlay_, &QCheckBox::toggled, preview_, &ImagePreview::set_show_overlay);
  connect(live_, &QCheckBox::toggled, preview_, &ImagePreview::set_live);
  connect(preview_, &ImagePreview::message, this, &ImagePanel::message);
  connect(preview_, &ImagePreview::status, important_label_, &QLabel::setText);
  connect(preview_, &ImagePreview::smallest_budget, this, &ImagePanel::set_min_budget);
  connect(preview_, &ImagePreview::previewed, this, &ImagePanel::show_report);
  connect(preview_, &ImagePreview::preview_unavailable, this, [this] { report_->setRowCount(0); });
}

void ImagePanel::use_chart_point(int series, double parameter) {
  image::ImageMeshParams p = params_from_widgets();
  if (series == 0) {
    p.strategy = image::Strategy::Threshold;
    p.threshold_percent = parameter;
    p.vertices = 0;
    p.psnr_db = 0;
  } else {
    p.strategy = image::Strategy::Error;
    p.vertices = static_cast<std::size_t>(parameter);  // the budget (vertices may hold Steiner points too)
    p.psnr_db = 0;
  }
  ops_->set_image_params(item_, p);
  emit message(series == 0
                   ? QStringLiteral("Threshold %1 % from the rate-distortion chart").arg(format_number(parameter))
                   : QStringLiteral("Vertex budget %1 from the rate-distortion chart").arg(format_count(p.vertices)));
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
  preview_->set_item(item_);
  curves_->set_item(item_);
  setEnabled(item_ != 0);
  if (!item_) {
    title_->setText("Select an image in the document (File > Open Image...).");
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
  if (preview_->prepare_pipeline()) set_min_budget(3);
  update_budget_scale();
  if (item->params.vertices == 0) {
    // A first budget: a tenth of the pixels, at most 10,000 vertices.
    loading_ = true;
    budget_->set_value(static_cast<double>(std::clamp<std::size_t>(item->image->pixel_count() / 10, 3, 10000)));
    loading_ = false;
  }
  widgets_from_params(item->params);
  preview_->refresh_overlay();
  preview_->schedule_preview();
}

std::size_t ImagePanel::budget_at(int position) const { return static_cast<std::size_t>(budget_->value_at(position)); }

int ImagePanel::position_of_budget(std::size_t vertices) const {
  return budget_->position_of(static_cast<double>(vertices));
}

void ImagePanel::update_budget_scale() {
  const Item* item = doc_->find(item_);
  const double lo = static_cast<double>(min_budget_);
  const double hi = std::max(lo + 1, item && item->image ? static_cast<double>(item->image->pixel_count()) : 1e6);
  budget_->set_log_range(lo, hi);
}

void ImagePanel::set_min_budget(std::size_t vertices) {
  if (vertices == min_budget_) return;
  min_budget_ = std::max<std::size_t>(3, vertices);
  preview_->set_min_budget(min_budget_);
  const bool was = loading_;
  loading_ = true;
  const double before = budget_->value();
  budget_->set_minimum(static_cast<double>(std::min(min_budget_, kMostVertices)));
  update_budget_scale();
  loading_ = was;
  // A budget the spin box had to raise goes to the document too (after this update, not inside it).
  const Item* item = doc_->find(item_);
  if (budget_->value() != before && item && item->params.strategy == image::Strategy::Error &&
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
  p.vertices = budget ? static_cast<std::size_t>(budget_->value()) : 0;
  p.psnr_db = budget ? 0.0 : psnr_spin_->value();
  p.remesh.colours = image::parse_vertex_colours(colours_->currentData().toString().toStdString());
  p.threshold_percent = threshold_->value();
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
  // (Without a budget the spin box keeps its value; the slider goes to it either way.)
  budget_->set_value(p.vertices > 0 ? static_cast<double>(std::min(p.vertices, kMostVertices)) : budget_->value());
  if (p.psnr_db > 0) psnr_spin_->setValue(p.psnr_db);
  colours_->setCurrentIndex(colours_->findData(QString::fromUtf8(image::vertex_colours_name(p.remesh.colours).data())));
  update_strategy_rows();
  threshold_->set_value(p.threshold_percent);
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
  preview_->schedule_overlay();
  preview_->schedule_preview();
}

void ImagePanel::create_mesh() {
  if (item_) ops_->create_image_mesh(item_);
}

void ImagePanel::show_report(const image::ImageMeshReport& r) {
  const std::vector<std::pair<QString, QString>> rows = report_rows(r);
  report_->setRowCount(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(static_cast<int>(i), 0, new QTableWidgetItem(rows[i].first));
    report_->setItem(static_cast<int>(i), 1, new QTableWidgetItem(rows[i].second));
  }
  report_->resizeColumnToContents(0);
  curves_->show_current(r);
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
