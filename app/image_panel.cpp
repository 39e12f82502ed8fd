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

#include <cmath>

#include "core/engines/mesher.h"

namespace amesh::app {
namespace {

QIcon swatch(const image::IgnoreLayer& layer) {
  QPixmap pixmap(16, 16);
  pixmap.fill(Qt::transparent);
  QPainter p(&pixmap);
  p.setPen(Qt::black);
  p.setBrush(QColor(static_cast<int>(layer.colour[0]), static_cast<int>(layer.colour[1]), static_cast<int>(layer.colour[2])));
  p.drawRect(1, 1, 13, 13);
  return QIcon(pixmap);
}

QString number(double v, int digits = 1) { return QLocale(QLocale::English).toString(v, 'f', digits); }
QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }

}  // namespace

ImagePanel::ImagePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent)
    : QWidget(parent), doc_(document), ops_(operations), scene_(scene), preview_jobs_(new JobRunner(this)) {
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
  connect(preview_jobs_, &JobRunner::failed, this, [this](const QString&, const QString& why) { emit message("preview: " + why); });
  set_item(0);
}

ImagePanel::~ImagePanel() {
  preview_jobs_->cancel();
  preview_jobs_->wait();
}

void ImagePanel::build() {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);

  auto* importance = new QGroupBox("Important vertices", this);
  auto* form = new QFormLayout(importance);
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
  for (QSpinBox* spin : {thinning_, classes_}) connect(spin, qOverload<int>(&QSpinBox::valueChanged), this, [this] { push_params(); });
  for (QDoubleSpinBox* spin : {min_angle_, max_area_, layer_tolerance_})
    connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { push_params(); });
  for (QCheckBox* check : {transparent_, auto_background_}) connect(check, &QCheckBox::toggled, this, [this] { push_params(); });
  for (QComboBox* combo : {mode_, engine_}) connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { push_params(); });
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
    p.layers.ignore.push_back({{static_cast<float>(c.red()), static_cast<float>(c.green()), static_cast<float>(c.blue()), static_cast<float>(c.alpha())},
                               c.alpha() != 255, eyedropper_tolerance});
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
  title_->setText(QStringLiteral("<b>%1</b>: %2 x %3 pixels").arg(item->name.toHtmlEscaped()).arg(item->image->width).arg(item->image->height));
  if (pipeline_item_ != item_) {
    pipeline_ = std::make_unique<image::ImagePipeline>(*item->image);
    pipeline_item_ = item_;
  }
  widgets_from_params(item->params);
  refresh_overlay();
  schedule_preview();
}

image::ImageMeshParams ImagePanel::params_from_widgets() const {
  image::ImageMeshParams p;
  if (const Item* item = doc_->find(item_)) p = item->params;
  p.threshold_percent = threshold_spin_->value();
  p.thinning_iterations = thinning_->value();
  p.layers.ignore_transparent = transparent_->isChecked();
  p.layers.auto_background = auto_background_->isChecked();
  const int row = layers_->currentRow();
  if (row >= 0 && row < static_cast<int>(p.layers.ignore.size())) p.layers.ignore[static_cast<std::size_t>(row)].tolerance_percent = layer_tolerance_->value();
  p.remesh.mode = mode_->currentData().toString() == "holes" ? image::FillMode::Holes : image::FillMode::Fill;
  p.remesh.min_angle = min_angle_->value();
  p.remesh.max_area = max_area_->value();
  p.remesh.classes = classes_->value();
  p.remesh.engine = engine_->currentText().toStdString();
  return p;
}

void ImagePanel::widgets_from_params(const image::ImageMeshParams& p) {
  loading_ = true;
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
  for (const image::IgnoreLayer& layer : p.layers.ignore) layers_->addItem(new QListWidgetItem(swatch(layer), QString::fromStdString(image::format_ignore_layer(layer))));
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
    const auto& mask = pipeline_->important(item->params);
    important_ = pipeline_->important_before();
    thinned_ = pipeline_->important_after();
    if (show_overlay_->isChecked()) {
      scene_->set_overlay(item_, mask, item->image->width, item->image->height);
    } else {
      scene_->clear_overlay();
    }
    overlay_ms_ = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    overlay_threshold_ = item->params.threshold_percent;
    important_label_->setText(QStringLiteral("%1 important, %2 after thinning (%3 ms)").arg(count(important_), count(thinned_), number(overlay_ms_, 1)));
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
    domain = std::make_shared<image::PixelDomain>(pipeline_->domain(params.layers));
    mask = std::make_shared<std::vector<std::uint8_t>>(pipeline_->important(params));
  } catch (const std::exception&) {
    return;
  }
  const std::size_t before = pipeline_->important_before();
  auto picture = item->image;
  const ItemId id = item_;
  preview_jobs_->start("preview", [this, picture, domain, mask, params, id, before](Progress& progress) -> JobRunner::Apply {
    auto result = std::make_shared<image::ImageMeshResult>(image::remesh_image(*picture, *domain, *mask, params, nullptr, &progress));
    result->report.important_before = before;
    return [this, result, id] {
      if (id != item_) return;
      preview_ = result->report;
      has_preview_ = true;
      show_report(preview_);
      if (live_->isChecked()) scene_->set_preview(id, std::make_shared<const Mesh>(std::move(result->mesh)));
    };
  });
}

void ImagePanel::create_mesh() {
  if (item_) ops_->create_image_mesh(item_);
}

void ImagePanel::show_report(const image::ImageMeshReport& r) {
  const std::vector<std::pair<QString, QString>> rows = {
      {"Pixels", QStringLiteral("%1 (%2 x %3), %4 kept").arg(count(r.pixels)).arg(r.width).arg(r.height).arg(count(r.kept_pixels))},
      {"Important vertices", QStringLiteral("%1, %2 after thinning").arg(count(r.important_before), count(r.important_after))},
      {"Engine input", QStringLiteral("%1 points, %2 boundary segments").arg(count(r.input_points), count(r.constraints))},
      {"Vertices", count(r.vertices)},
      {"Triangles", count(r.triangles)},
      {"Steiner points", count(r.steiner_points)},
      {"Minimum angle", number(r.min_angle, 2) + " deg"},
      {"PSNR", std::isfinite(r.fidelity.psnr_db) ? number(r.fidelity.psnr_db, 2) + " dB" : QStringLiteral("exact")},
      {"Compression", number(r.compression, 1) + " pixels per vertex"},
      {"Time", QStringLiteral("classify %1, mask %2, thinning %3, remesh %4, colours %5 ms")
                   .arg(number(1000 * r.times.classify), number(1000 * r.times.importance), number(1000 * r.times.thinning),
                        number(1000 * r.times.remesh), number(1000 * r.times.colour))},
  };
  report_->setRowCount(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(static_cast<int>(i), 0, new QTableWidgetItem(rows[i].first));
    report_->setItem(static_cast<int>(i), 1, new QTableWidgetItem(rows[i].second));
  }
  report_->resizeColumnToContents(0);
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
  emit message(QStringLiteral("Ignoring %1 (pixel %2, %3)").arg(QString::fromStdString(image::format_ignore_layer(p.layers.ignore.back()))).arg(px).arg(row));
}

}  // namespace amesh::app
