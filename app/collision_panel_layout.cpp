// The Collision panel's widgets and their connections (the panel's behaviour is in
// collision_panel.cpp).
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>

#include "app/collision_panel.h"
#include "app/scene.h"
#include "views/bar_chart.h"
#include "views/save_file.h"
#include "views/vtk_viewport.h"

namespace amesh::app {
namespace {

QDoubleSpinBox* number_box(QWidget* parent, double lo, double hi, double step, int decimals) {
  auto* box = new QDoubleSpinBox(parent);
  box->setRange(lo, hi);
  box->setSingleStep(step);
  box->setDecimals(decimals);
  box->setKeyboardTracking(false);
  return box;
}

}  // namespace

// The pair and the test: A, B, the mode and whether touching counts.
void CollisionPanel::build_mesh_rows(QFormLayout* form) {
  a_box_ = new QComboBox(this);
  b_box_ = new QComboBox(this);
  a_box_->setToolTip("The mesh whose colliding cells are tagged (and removed in the collision-free mesh)");
  b_box_->setToolTip("The mesh that moves along the path");
  for (QComboBox* box : {a_box_, b_box_}) {
    // Long item names must not widen the panel beyond its dock.
    box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    box->setMinimumContentsLength(14);
  }
  form->addRow("A (tested)", a_box_);
  form->addRow("B (moving)", b_box_);
  mode_ = new QComboBox(this);
  mode_->addItem("vertex of A in a cell of B (thesis)", static_cast<int>(collision::Mode::Vertex));
  mode_->addItem("cells overlap (exact)", static_cast<int>(collision::Mode::Overlap));
  mode_->setToolTip(
      "Vertex: a cell of A collides when one of its vertices lies strictly inside a cell of B (B must be a volume "
      "mesh).\n"
      "Overlap: when its interior meets the interior of a cell of B, also with no vertex inside.");
  form->addRow("Test", mode_);
  contact_ = new QCheckBox("touching counts as collision", this);
  form->addRow("", contact_);
}

// B's path (move, rotation, steps) and how the removed cells are drawn.
void CollisionPanel::build_path_rows(QFormLayout* form) {
  auto* move_row = new QHBoxLayout;
  dx_ = number_box(this, -1e5, 1e5, 0.05, 3);
  dy_ = number_box(this, -1e5, 1e5, 0.05, 3);
  dz_ = number_box(this, -1e5, 1e5, 0.05, 3);
  for (auto* box : {dx_, dy_, dz_}) {
    // Three side by side: they share the row instead of asking for their widest text.
    box->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    box->setMinimumWidth(64);
    move_row->addWidget(box);
  }
  form->addRow("Move by", move_row);
  auto* rotate_row = new QHBoxLayout;
  degrees_ = number_box(this, -3600, 3600, 5, 2);
  degrees_->setSuffix(" °");
  axis_ = new QComboBox(this);
  axis_->addItem("about z", 2);
  axis_->addItem("about y", 1);
  axis_->addItem("about x", 0);
  rotate_row->addWidget(degrees_);
  rotate_row->addWidget(axis_);
  form->addRow("Rotate", rotate_row);
  steps_ = new QSpinBox(this);
  steps_->setRange(1, 1000);
  steps_->setValue(30);
  steps_->setKeyboardTracking(false);
  form->addRow("Steps", steps_);
  removed_ = new QComboBox(this);
  removed_->addItem("ghosts (red)");
  removed_->addItem("hidden");
  removed_->setToolTip(
      "Ghosts: A faded with its colliding cells in red. Hidden: A drawn without them (the collision-free mesh).");
  form->addRow("Removed cells", removed_);
}

// The timeline and Play / Loop / speed.
void CollisionPanel::build_playback(QVBoxLayout* layout) {
  timeline_ = new QSlider(Qt::Horizontal, this);
  timeline_->setRange(0, steps_->value());
  timeline_->setToolTip("The step shown");
  layout->addWidget(timeline_);
  auto* play_row = new QHBoxLayout;
  play_ = new QPushButton("Play", this);
  play_->setCheckable(true);
  loop_ = new QCheckBox("Loop", this);
  loop_->setChecked(true);
  speed_ = number_box(this, 1, 60, 1, 0);
  speed_->setValue(15);
  speed_->setSuffix(" steps/s");
  play_row->addWidget(play_);
  play_row->addWidget(loop_);
  play_row->addWidget(speed_);
  layout->addLayout(play_row);
}

// The status, the chart of the counts, their summary and "Create collision-free mesh".
void CollisionPanel::build_results(QVBoxLayout* layout) {
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  chart_ = new views::BarChart(this);
  chart_->setMinimumHeight(170);
  chart_->setToolTip("Colliding cells of A per step: click a bar to show that step");
  layout->addWidget(chart_, 1);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  merge_ = new QCheckBox("merge B into it (regions of A, then B)", this);
  layout->addWidget(merge_);
  create_ = new QPushButton("Create collision-free mesh", this);
  create_->setToolTip("Add A without the colliding cells of the shown step under A (undoable)");
  layout->addWidget(create_);
}

void CollisionPanel::build_exports(QVBoxLayout* layout) {
  auto* export_row = new QHBoxLayout;
  frames_ = new QPushButton("Export frames…", this);
  frames_->setToolTip("Every step as PNG files and an animated GIF in a folder");
  csv_ = new QPushButton("Export CSV…", this);
  export_row->addWidget(frames_);
  export_row->addWidget(csv_);
  layout->addLayout(export_row);
}

// The pair, the test and the path: a new collider or a recount; the removed cells' drawing.
void CollisionPanel::connect_inputs() {
  auto pair_changed = [this] {
    if (filling_) return;
    set_pair(a_box_->currentData().toULongLong(), b_box_->currentData().toULongLong());
  };
  connect(a_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, pair_changed);
  connect(b_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, pair_changed);
  connect(mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { rebuild(); });
  connect(contact_, &QCheckBox::toggled, this, [this] { rebuild(); });
  for (auto* box : {dx_, dy_, dz_, degrees_}) connect(box, &QDoubleSpinBox::valueChanged, this, [this] { recount(); });
  connect(axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { recount(); });
  connect(steps_, &QSpinBox::valueChanged, this, [this](int n) {
    const double t = timeline_->maximum() > 0 ? static_cast<double>(timeline_->value()) / timeline_->maximum() : 0.0;
    timeline_->setRange(0, n);
    timeline_->setValue(static_cast<int>(std::lround(t * n)));
    recount();
  });
  connect(removed_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { draw(); });
}

// The timeline, Play, the speed, the timer's steps and the chart's bars.
void CollisionPanel::connect_playback() {
  connect(timeline_, &QSlider::valueChanged, this, [this](int k) { show_step(k); });
  connect(play_, &QPushButton::toggled, this, [this](bool on) { set_playing(on); });
  connect(speed_, &QDoubleSpinBox::valueChanged, this,
          [this](double v) { timer_->setInterval(static_cast<int>(1000.0 / v)); });
  timer_->setInterval(static_cast<int>(1000.0 / speed_->value()));
  connect(timer_, &QTimer::timeout, this, [this] {
    int next = timeline_->value() + 1;
    if (next > timeline_->maximum()) {
      if (!loop_->isChecked()) {
        set_playing(false);
        return;
      }
      next = 0;
    }
    timeline_->setValue(next);
  });
  connect(chart_, &views::BarChart::bar_clicked, this, [this](int k) { timeline_->setValue(k); });
}

// Create, Drag and the exports.
void CollisionPanel::connect_actions() {
  connect(create_, &QPushButton::clicked, this, [this] { create_collision_free(merge_->isChecked()); });
  connect(drag_, &QPushButton::toggled, this, [this](bool on) {
    if (on)
      viewport_->installEventFilter(this);
    else
      viewport_->removeEventFilter(this);
  });
  connect(frames_, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Export the frames into a folder");
    if (dir.isEmpty()) return;
    try {
      export_frames(dir);
      status_->setText(QString("Wrote %1 frames and animation.gif to %2").arg(steps_->value() + 1).arg(dir));
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "Export frames", e.what());
    }
  });
  connect(csv_, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getSaveFileName(this, "Export the counts per step", "collisions.csv", "CSV (*.csv)");
    if (file.isEmpty()) return;
    try {
      views::save_bytes(file, csv().toUtf8());
    } catch (const Error& e) {
      QMessageBox::warning(this, "Export CSV", QString::fromStdString(e.what()));
    }
  });
}

// The counting job: its progress, its failure, and the request that waited for it.
void CollisionPanel::connect_jobs() {
  connect(jobs_, &JobRunner::progressed, this, [this](const QString& stage, double f) {
    status_->setText(f >= 0 ? QString("%1 (%2 %)").arg(stage).arg(static_cast<int>(100 * f)) : stage);
  });
  connect(jobs_, &JobRunner::failed, this, [this](const QString&, const QString& why) {
    status_->setText("Cannot test: " + why);
    clear_view();
  });
}

// The panel follows the document: the lists of meshes, and the pair when one of it leaves.
void CollisionPanel::connect_document() {
  connect(doc_, &QAbstractItemModel::rowsInserted, this, [this] { refill_combos(); });
  connect(doc_, &QAbstractItemModel::rowsRemoved, this, [this] { refill_combos(); });
  connect(doc_, &QAbstractItemModel::dataChanged, this, [this] { refill_combos(); });
  connect(doc_, &QAbstractItemModel::modelReset, this, [this] { refill_combos(); });
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    if (id == a_ || id == b_) set_pair(id == a_ ? 0 : a_, id == b_ ? 0 : b_);
  });
}

}  // namespace amesh::app
