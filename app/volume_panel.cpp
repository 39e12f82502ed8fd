#include "app/volume_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QLocale>
#include <QPixmap>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "core/volume/thesis_method.h"
#include "core/volume/volume.h"

namespace amesh::app {
namespace {

QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }
QString number(double v, int digits = 4) { return QLocale(QLocale::English).toString(v, 'g', digits); }

QDoubleSpinBox* length_spin(QWidget* parent, const char* name, const QString& tip) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setDecimals(3);
  s->setRange(0.001, 1e6);
  s->setKeyboardTracking(false);
  s->setToolTip(tip);
  return s;
}

}  // namespace

VolumePanel::VolumePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent)
    : QWidget(parent), doc_(document), ops_(operations), scene_(scene) {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);

  auto* slice_box = new QGroupBox("Slice", this);
  auto* sl = new QHBoxLayout(slice_box);
  axis_ = new QComboBox(slice_box);
  axis_->addItems({"x", "y", "z"});
  axis_->setCurrentIndex(2);
  axis_->setToolTip("The axis across the drawn slice");
  slice_ = new QSlider(Qt::Horizontal, slice_box);
  slice_->setToolTip("The slice drawn in the view");
  slice_label_ = new QLabel(slice_box);
  slice_label_->setMinimumWidth(110);
  sl->addWidget(axis_);
  sl->addWidget(slice_, 1);
  sl->addWidget(slice_label_);
  layout->addWidget(slice_box);

  auto* labels_group = new QGroupBox("Labels (ticked: meshed; 0 is the outside)", this);
  labels_box_ = labels_group;
  auto* ll = new QVBoxLayout(labels_group);
  labels_ = new QListWidget(labels_group);
  labels_->setMinimumHeight(110);
  ll->addWidget(labels_);
  layout->addWidget(labels_group);
  isovalue_row_ = new QWidget(this);
  auto* iso = new QFormLayout(isovalue_row_);
  iso->setContentsMargins(0, 0, 0, 0);
  isovalue_ = new QDoubleSpinBox(isovalue_row_);
  isovalue_->setObjectName("volume_isovalue");
  isovalue_->setDecimals(4);
  isovalue_->setRange(-1e12, 1e12);
  isovalue_->setToolTip("A grey image: the domain is where the value is above this");
  iso->addRow("Isovalue", isovalue_);
  layout->addWidget(isovalue_row_);

  auto* method_row = new QWidget(this);
  auto* mf = new QFormLayout(method_row);
  mf->setContentsMargins(0, 0, 0, 0);
  method_ = new QComboBox(method_row);
  method_->setObjectName("volume_method");
  method_->addItem("CGAL Mesh_3", "cgal");
  method_->addItem("Thesis (important voxels, Delaunay)", "thesis");
  method_->addItem("Conforming (voxel faces, TetGen)", "conforming");
  method_->setToolTip(
      "cgal: CGAL Mesh_3 on the labelled image; thesis: the voxels at label changes (grey images: "
      "with a contrast above the threshold), thinned, tetrahedralised");
  mf->addRow("Method", method_);
  layout->addWidget(method_row);
  thesis_box_ = new QGroupBox("Thesis method", this);
  auto* tf = new QFormLayout(thesis_box_);
  threshold_ = new QDoubleSpinBox(thesis_box_);
  threshold_->setObjectName("volume_threshold");
  threshold_->setRange(0, 100);
  threshold_->setSingleStep(0.5);
  threshold_->setDecimals(1);
  threshold_->setSuffix(" %");
  threshold_->setValue(4);
  threshold_->setToolTip(
      "Grey images: a voxel is important when a face neighbour differs by more than this (of 256 for 8-bit "
      "images, of the value range otherwise); label images: at every label change");
  thinning_ = new QSpinBox(thesis_box_);
  thinning_->setObjectName("volume_thinning");
  thinning_->setRange(0, 50);
  thinning_->setToolTip("Rounds of symmetric thinning of the important voxels (each peels one layer per side)");
  show_important_ = new QCheckBox("Show on the slice", thesis_box_);
  show_important_->setObjectName("volume_show_important");
  show_important_->setChecked(true);
  marks_label_ = new QLabel(thesis_box_);
  marks_label_->setWordWrap(true);
  tf->addRow("Threshold", threshold_);
  tf->addRow("Thinning rounds", thinning_);
  tf->addRow("Important voxels", show_important_);
  tf->addRow(marks_label_);
  layout->addWidget(thesis_box_);

  auto* criteria = new QGroupBox("Mesh_3 criteria (image units)", this);
  criteria_box_ = criteria;
  auto* form = new QFormLayout(criteria);
  facet_size_ = length_spin(criteria, "volume_facet_size", "Largest radius of a surface triangle's Delaunay ball");
  facet_distance_ = length_spin(criteria, "volume_facet_distance", "Largest distance of a triangle to the surface");
  cell_size_ = length_spin(criteria, "volume_cell_size", "Largest circumradius of a tetrahedron");
  min_dihedral_ = new QDoubleSpinBox(this);
  min_dihedral_->setObjectName("volume_min_dihedral");
  min_dihedral_->setRange(0, 40);
  min_dihedral_->setValue(20);
  min_dihedral_->setSuffix(" deg");
  min_dihedral_->setToolTip(
      "Then refine to this minimum dihedral angle with the interfaces kept (0: Mesh_3's perturb and exude instead)");
  form->addRow("Facet size", facet_size_);
  form->addRow("Facet distance", facet_distance_);
  form->addRow("Cell size", cell_size_);
  layout->addWidget(criteria);
  auto* refine_row = new QWidget(this);
  auto* rf = new QFormLayout(refine_row);
  rf->setContentsMargins(0, 0, 0, 0);
  rf->addRow("Then refine to min dihedral", min_dihedral_);
  layout->addWidget(refine_row);
  create_ = new QPushButton("Create mesh", this);
  create_->setToolTip("Mesh the 3D image (CGAL Mesh_3 on its labels, then the refinement) in the background");
  layout->addWidget(create_);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  report_ = new QTableWidget(0, 4, this);
  report_->setHorizontalHeaderLabels({"label", "voxels", "volume error", "Dice"});
  report_->verticalHeader()->setVisible(false);
  report_->horizontalHeader()->setStretchLastSection(true);
  report_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  report_->setMinimumHeight(140);
  layout->addWidget(report_);
  layout->addStretch(1);

  connect(axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    const Item* item = doc_->find(item_);
    if (!item || !item->volume) return;
    const QSignalBlocker block(slice_);
    const auto n = item->volume->dims[static_cast<std::size_t>(axis_->currentIndex())];
    slice_->setRange(0, static_cast<int>(n - 1));
    slice_->setValue(static_cast<int>(n / 2));
    show_slice();
  });
  connect(slice_, &QSlider::valueChanged, this, [this] { show_slice(); });
  connect(labels_, &QListWidget::itemChanged, this, [this] { labels_changed(); });
  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    method_changed();
    min_dihedral_->setValue(volume::default_min_dihedral(params().method));
  });
  connect(threshold_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { show_slice(); });
  connect(show_important_, &QCheckBox::toggled, this, [this] { show_slice(); });
  connect(isovalue_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
    codes_stale_ = true;
    show_slice();
  });
  connect(create_, &QPushButton::clicked, this, &VolumePanel::create_mesh);
  connect(ops_, &Operations::volume_meshed, this,
          [this](ItemId volume, ItemId mesh, std::shared_ptr<const volume::VolumeMeshReport> report) {
            if (!report) return;
            reports_[volume] = report;
            if (volume == item_) show_report(*report, mesh);
          });
  method_changed();
  set_item(0);
}

void VolumePanel::method_changed() {
  show_method();
  show_slice();
}

void VolumePanel::show_method() {
  const bool thesis = method_->currentData().toString() == "thesis";
  thesis_box_->setVisible(thesis);
  criteria_box_->setVisible(method_->currentData().toString() == "cgal");
  const QString m = method_->currentData().toString();
  create_->setToolTip(m == "thesis"       ? "Mesh the 3D image with the thesis' method (important voxels, thinning, "
                                            "Delaunay) in the background"
                      : m == "conforming" ? "Mesh the 3D image with its voxel faces between labels as the interfaces "
                                            "(TetGen inside) in the background"
                                          : "Mesh the 3D image (CGAL Mesh_3 on its labels, then the refinement) in the "
                                            "background");
}

const volume::Volume* VolumePanel::codes() {
  const Item* item = doc_->find(item_);
  if (!item || !item->volume) return nullptr;
  if (codes_stale_) {
    codes_stale_ = false;
    codes_.reset();
    codes_error_.clear();
    const volume::Volume& v = *item->volume;
    try {
      if (!volume::is_integer(v.type)) {
        volume::Volume d = volume::make_volume(v.dims, volume::VoxelType::U8);
        const double iso = isovalue_->value();
        for (std::size_t i = 0; i < v.voxel_count(); ++i) d.bytes[i] = v.at(i) > iso ? 1 : 0;
        codes_ = std::move(d);
      } else {
        codes_ = volume::prepare_labels(v, params().labels).image;
      }
    } catch (const Error& e) {
      codes_error_ = QString::fromUtf8(e.what());
    }
  }
  if (!codes_) marks_label_->setText(codes_error_);
  return codes_ ? &*codes_ : nullptr;
}

void VolumePanel::remember() {
  if (!item_ || !doc_->find(item_)) return;
  Choices c;
  for (int k = 0; k < labels_->count(); ++k) {
    const QListWidgetItem* row = labels_->item(k);
    if ((row->flags() & Qt::ItemIsUserCheckable) && row->checkState() != Qt::Checked)
      c.off.push_back(row->data(Qt::UserRole).toLongLong());
  }
  c.facet_size = facet_size_->value();
  c.facet_distance = facet_distance_->value();
  c.cell_size = cell_size_->value();
  c.min_dihedral = min_dihedral_->value();
  c.isovalue = isovalue_->value();
  c.method = method_->currentIndex();
  c.threshold = threshold_->value();
  c.thinning = thinning_->value();
  choices_[item_] = c;
}

void VolumePanel::set_item(ItemId id) {
  const Item* item = doc_->find(id);
  const bool volume = item && item->kind == ItemKind::Volume && item->volume;
  if (volume && id == item_) return;
  remember();
  item_ = volume ? id : 0;
  setEnabled(item_ != 0);
  const QSignalBlocker b1(labels_), b2(slice_), b3(axis_), b4(method_), b5(threshold_), b6(isovalue_);
  codes_stale_ = true;
  codes_.reset();
  labels_->clear();
  report_->setRowCount(0);
  summary_->clear();
  if (!volume) {
    title_->setText(
        "Select a 3D image in the document (File > Open Mesh... reads .inr, .inr.gz, .nii, .nii.gz, .mha, "
        ".mhd, .nrrd and folders of slices).");
    return;
  }
  const volume::Volume& v = *item->volume;
  const volume::VolumeSummary s = volume::summarize(v);
  value_min_ = s.min;
  value_max_ = s.max;
  title_->setText(QStringLiteral("<b>%1</b>: %2 x %3 x %4 voxels of %5, spacing %6 x %7 x %8")
                      .arg(item->name.toHtmlEscaped())
                      .arg(v.dims[0])
                      .arg(v.dims[1])
                      .arg(v.dims[2])
                      .arg(QString::fromUtf8(std::string(volume::voxel_type_name(v.type)).c_str()))
                      .arg(number(v.spacing[0]), number(v.spacing[1]), number(v.spacing[2])));
  const bool integer = volume::is_integer(v.type);
  labels_box_->setVisible(integer);
  threshold_->setEnabled(!integer);  // a label image: every label change is important
  isovalue_row_->setVisible(!integer);
  const views::VolumeSliceLayer* layer = scene_->volume_layer(item_);
  if (integer) {
    for (const volume::LabelCount& l : s.labels) {
      auto* row = new QListWidgetItem(
          QStringLiteral("%1: %2 voxels, volume %3").arg(l.label).arg(count(l.voxels), number(l.volume, 6)), labels_);
      row->setData(Qt::UserRole, static_cast<qlonglong>(l.label));
      if (l.label == 0) {
        row->setFlags(row->flags() & ~Qt::ItemIsUserCheckable & ~Qt::ItemIsEnabled);
        row->setText(row->text() + " (outside)");
      } else {
        row->setFlags(row->flags() | Qt::ItemIsUserCheckable);
        row->setCheckState(Qt::Checked);
      }
      if (layer) {
        const auto c = layer->label_colour(l.label);
        QPixmap swatch(14, 14);
        swatch.fill(QColor(c[0], c[1], c[2]));
        row->setIcon(QIcon(swatch));
      }
    }
  } else {
    isovalue_->setValue(0.5 * (s.min + s.max));
  }
  // Mesh_3's criteria in the image's units: the engine's defaults (8, 2 and 10 voxels).
  const double unit = std::cbrt(v.voxel_volume());
  facet_size_->setValue(8 * unit);
  facet_distance_->setValue(2 * unit);
  cell_size_->setValue(10 * unit);
  method_->setCurrentIndex(0);
  threshold_->setValue(4);
  thinning_->setValue(0);
  min_dihedral_->setValue(volume::default_min_dihedral(volume::VolumeMethod::Cgal));
  if (const auto it = choices_.find(item_); it != choices_.end()) {
    const Choices& c = it->second;
    for (int k = 0; k < labels_->count(); ++k) {
      QListWidgetItem* row = labels_->item(k);
      const auto label = row->data(Qt::UserRole).toLongLong();
      if ((row->flags() & Qt::ItemIsUserCheckable) && std::find(c.off.begin(), c.off.end(), label) != c.off.end())
        row->setCheckState(Qt::Unchecked);
    }
    facet_size_->setValue(c.facet_size);
    facet_distance_->setValue(c.facet_distance);
    cell_size_->setValue(c.cell_size);
    min_dihedral_->setValue(c.min_dihedral);
    if (!integer) isovalue_->setValue(c.isovalue);
    method_->setCurrentIndex(c.method);
    threshold_->setValue(c.threshold);
    thinning_->setValue(c.thinning);
  }
  show_method();
  const int axis = layer ? layer->axis() : 2;
  axis_->setCurrentIndex(axis);
  slice_->setRange(0, static_cast<int>(v.dims[static_cast<std::size_t>(axis)] - 1));
  slice_->setValue(static_cast<int>(layer ? layer->index() : v.dims[2] / 2));
  show_slice();
  if (const auto it = reports_.find(item_); it != reports_.end() && it->second) show_report(*it->second, 0);
}

void VolumePanel::show_slice() {
  const Item* item = doc_->find(item_);
  if (!item || !item->volume) return;
  const int axis = axis_->currentIndex();
  const auto a = static_cast<std::size_t>(axis);
  // The thesis method's important voxels on this slice, live (label changes, or a contrast above
  // the threshold).
  std::vector<std::uint8_t> marks;
  marks_label_->clear();
  if (method_->currentData().toString() == "thesis" && show_important_->isChecked()) {
    if (const volume::Volume* c = codes()) {
      const volume::Volume& v = *item->volume;
      const bool grey = !volume::is_integer(v.type);
      try {
        const volume::ThesisInput in{
            c, grey ? &v : nullptr,
            grey ? volume::grey_tolerance(v.type, value_min_, value_max_, threshold_->value()) : 0.0};
        marks = volume::important_voxels_slice(in, axis, slice_->value());
        std::size_t important = 0, boundary = 0;
        for (const std::uint8_t m : marks) {
          important += m == 1;
          boundary += m == 2;
        }
        marks_label_->setText(
            QStringLiteral("On this slice: %1 important (magenta), %2 on the boundary (yellow), before thinning")
                .arg(count(important), count(boundary)));
      } catch (const Error& e) {
        marks_label_->setText(QString::fromUtf8(e.what()));
      }
    }
  }
  scene_->set_volume_slice(item_, axis, slice_->value(), std::move(marks));
  const double at = item->volume->origin[a] + slice_->value() * item->volume->spacing[a];
  // A turned volume (its file's directions): the coordinate is along the image's own axis.
  slice_label_->setText(QStringLiteral("%1 of %2 (%3 = %4%5)")
                            .arg(slice_->value())
                            .arg(item->volume->dims[a] - 1)
                            .arg(axis_->currentText(), number(at, 5),
                                 item->volume->axis_aligned() ? QString() : QStringLiteral(" on the image's axis")));
}

void VolumePanel::labels_changed() {
  codes_stale_ = true;
  std::vector<std::int64_t> off;
  for (int k = 0; k < labels_->count(); ++k) {
    const QListWidgetItem* row = labels_->item(k);
    if ((row->flags() & Qt::ItemIsUserCheckable) && row->checkState() != Qt::Checked)
      off.push_back(row->data(Qt::UserRole).toLongLong());
  }
  scene_->set_volume_dimmed(item_, off);
  show_slice();
  // The swatches follow the slice's colours.
  if (const views::VolumeSliceLayer* layer = scene_->volume_layer(item_)) {
    const QSignalBlocker block(labels_);
    for (int k = 0; k < labels_->count(); ++k) {
      QListWidgetItem* row = labels_->item(k);
      const auto c = layer->label_colour(row->data(Qt::UserRole).toLongLong());
      QPixmap swatch(14, 14);
      swatch.fill(QColor(c[0], c[1], c[2]));
      row->setIcon(QIcon(swatch));
    }
  }
}

volume::VolumeMeshParams VolumePanel::params() const {
  volume::VolumeMeshParams p;
  const Item* item = doc_->find(item_);
  if (item && item->volume && !volume::is_integer(item->volume->type)) {
    p.isovalue = isovalue_->value();
  } else {
    for (int k = 0; k < labels_->count(); ++k) {
      const QListWidgetItem* row = labels_->item(k);
      if ((row->flags() & Qt::ItemIsUserCheckable) && row->checkState() != Qt::Checked)
        p.labels.ignore.push_back(row->data(Qt::UserRole).toLongLong());
    }
  }
  p.facet_size = facet_size_->value();
  p.facet_distance = facet_distance_->value();
  p.cell_size = cell_size_->value();
  p.min_dihedral = min_dihedral_->value();
  p.method = volume::method_from_name(method_->currentData().toString().toStdString());
  p.threshold = threshold_->value();
  p.thinning = thinning_->value();
  return p;
}

void VolumePanel::create_mesh() {
  if (!item_) return;
  summary_->setText("Meshing...");
  if (!ops_->create_volume_mesh(item_, params())) summary_->clear();
}

void VolumePanel::show_report(const volume::VolumeMeshReport& r, ItemId mesh) {
  (void)mesh;
  QString stages;
  double total = 0;
  for (const auto& [name, s] : r.stages) {
    stages += QStringLiteral("%1 %2 s, ").arg(QString::fromStdString(name), number(s, 2));
    total += s;
  }
  summary_->setText(QStringLiteral("%1 tetrahedra, %2 vertices in %3 s (%4). %5Interfaces: mean %6, max %7%8 voxels "
                                   "from the image's.")
                        .arg(count(r.cells), count(r.vertices), number(total, 3), stages.chopped(2))
                        .arg(r.refinement.empty() ? QString() : QString::fromStdString(r.refinement) + ". ")
                        .arg(number(r.interface.mean, 2), number(r.interface.max, 2))
                        .arg(r.interface.beyond_radius ? "+" : ""));
  if (r.thesis) {
    const volume::ThesisStats& t = *r.thesis;
    QString text = summary_->text() + QStringLiteral(
                                          " Thesis: %1 important + %2 boundary voxels, %3 kept after %4 "
                                          "thinning rounds, %5 cells outside dropped.")
                                          .arg(count(t.important), count(t.boundary), count(t.kept))
                                          .arg(t.thinning)
                                          .arg(count(t.dropped_cells));
    if (t.psnr) text += QStringLiteral(" PSNR %1 dB.").arg(*t.psnr, 0, 'f', 2);
    summary_->setText(text);
  }
  report_->setRowCount(static_cast<int>(r.labels.size()));
  for (std::size_t k = 0; k < r.labels.size(); ++k) {
    const volume::LabelFidelity& f = r.labels[k];
    const int row = static_cast<int>(k);
    report_->setItem(row, 0, new QTableWidgetItem(QString::number(f.label)));
    report_->setItem(row, 1, new QTableWidgetItem(count(f.voxels)));
    report_->setItem(row, 2, new QTableWidgetItem(QStringLiteral("%1 %").arg(100 * f.relative_error, 0, 'f', 2)));
    report_->setItem(row, 3, new QTableWidgetItem(QString::number(f.dice, 'f', 4)));
  }
  emit message(QStringLiteral("Meshed: %1 tetrahedra").arg(count(r.cells)));
  // The report in sight (the panel scrolls in its dock).
  for (QWidget* w = parentWidget(); w; w = w->parentWidget())
    if (auto* area = qobject_cast<QScrollArea*>(w)) {
      area->ensureWidgetVisible(report_, 0, 0);
      break;
    }
}

}  // namespace amesh::app
