#include "app/collision_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QMessageBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QMouseEvent>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>

#include <vtkRenderer.h>

#include "views/save_file.h"
#include "app/scene.h"
#include "core/io/image_io.h"
#include "views/bar_chart.h"
#include "views/vtk_viewport.h"

namespace amesh::app {
namespace {

QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }

std::vector<Index> indices_of(const std::vector<std::uint8_t>& flags) {
  std::vector<Index> out;
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i]) out.push_back(static_cast<Index>(i));
  return out;
}

image::Image to_image(const QImage& picture) {
  const QImage rgba = picture.convertToFormat(QImage::Format_RGBA8888);
  image::Image out = image::make_image(rgba.width(), rgba.height());
  for (int y = 0; y < rgba.height(); ++y) {
    const uchar* row = rgba.constScanLine(y);
    for (int x = 0; x < rgba.width(); ++x)
      for (int k = 0; k < 4; ++k)
        out.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(rgba.width()) + static_cast<std::size_t>(x)) *
                     4 +
                 static_cast<std::size_t>(k)] = row[4 * x + k];
  }
  return out;
}

}  // namespace

CollisionPanel::CollisionPanel(Document* document, Operations* operations, Scene* scene, views::VtkViewport* viewport,
                               QWidget* parent)
    : QWidget(parent),
      doc_(document),
      ops_(operations),
      scene_(scene),
      viewport_(viewport),
      jobs_(new JobRunner(this)) {
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel("Cells of A that collide with B while B moves along a path.", this);
  intro->setWordWrap(true);
  layout->addWidget(intro);
  auto* form = new QFormLayout;
  build_mesh_rows(form);
  build_path_rows(form);
  layout->addLayout(form);
  drag_ = new QPushButton("Drag B in the view", this);
  drag_->setCheckable(true);
  drag_->setToolTip("While on, dragging with the left button in the view moves B: the path ends where B is dropped");
  layout->addWidget(drag_);

  build_playback(layout);
  build_results(layout);
  build_exports(layout);
  timer_ = new QTimer(this);

  connect_inputs();
  connect_playback();
  connect_actions();
  connect_jobs();
  connect_document();
  refill_combos();
}

CollisionPanel::~CollisionPanel() {
  jobs_->cancel();
  jobs_->wait();
}

void CollisionPanel::refill_combos() {
  filling_ = true;
  for (QComboBox* box : {a_box_, b_box_}) {
    const ItemId keep = box == a_box_ ? a_ : b_;
    box->clear();
    box->addItem("(choose a mesh)", 0ULL);
    for (const Item& item : doc_->items()) {
      if (!item.mesh || (item.mesh->cell_dimension != 2 && item.mesh->cell_dimension != 3)) continue;
      box->addItem(item.name + "  (" + count(item.mesh->cell_count()) + " " +
                       QString::fromStdString(std::string(cell_kind_plural(item.mesh->cell_dimension))) + ")",
                   static_cast<qulonglong>(item.id));
    }
    const int at = box->findData(static_cast<qulonglong>(keep));
    box->setCurrentIndex(at >= 0 ? at : 0);
  }
  filling_ = false;
}

void CollisionPanel::set_pair(ItemId a, ItemId b) {
  const Item* ia = doc_->find(a);
  const Item* ib = doc_->find(b);
  a_ = ia && ia->mesh ? a : 0;
  b_ = ib && ib->mesh ? b : 0;
  filling_ = true;
  a_box_->setCurrentIndex(std::max(0, a_box_->findData(static_cast<qulonglong>(a_))));
  b_box_->setCurrentIndex(std::max(0, b_box_->findData(static_cast<qulonglong>(b_))));
  filling_ = false;
  rebuild();
  if (a_ && b_ && a_ != b_) scene_->frame({a_, b_}, false);
}

void CollisionPanel::set_mode(collision::Mode mode, bool contact) {
  const QSignalBlocker block_mode(mode_), block_contact(contact_);
  mode_->setCurrentIndex(mode_->findData(static_cast<int>(mode)));
  contact_->setChecked(contact);
  rebuild();
}

void CollisionPanel::set_path(const std::array<double, 3>& move, double degrees, int axis, int steps) {
  {
    const QSignalBlocker b1(dx_), b2(dy_), b3(dz_), b4(degrees_), b5(axis_), b6(steps_), b7(timeline_);
    dx_->setValue(move[0]);
    dy_->setValue(move[1]);
    dz_->setValue(move[2]);
    degrees_->setValue(degrees);
    axis_->setCurrentIndex(axis_->findData(axis));
    steps_->setValue(steps);
    timeline_->setRange(0, steps);
  }
  recount();
}

collision::Path CollisionPanel::path() const {
  collision::Path p;
  p.move = {dx_->value(), dy_->value(), dz_->value()};
  p.degrees = degrees_->value();
  const int axis = axis_->currentData().toInt();
  p.axis = {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0, axis == 2 ? 1.0 : 0.0};
  p.pivot = b_centre();
  p.steps = steps_->value();
  return p;
}

Transform CollisionPanel::b_start() const {
  const Item* b = doc_->find(b_);
  return b ? b->transform : Transform{};
}

Transform CollisionPanel::a_placement() const {
  const Item* a = doc_->find(a_);
  return a ? a->transform : Transform{};
}

std::array<double, 3> CollisionPanel::b_centre() const {
  const Item* b = doc_->find(b_);
  if (!b || !b->mesh) return {0, 0, 0};
  const auto box = collision::mesh_box(*b->mesh);
  return b->transform.apply({0.5 * (box[0] + box[3]), 0.5 * (box[1] + box[4]), 0.5 * (box[2] + box[5])});
}

int CollisionPanel::step() const { return timeline_->value(); }

bool CollisionPanel::playing() const { return timer_->isActive(); }

void CollisionPanel::set_playing(bool on) {
  {
    const QSignalBlocker block(play_);
    play_->setChecked(on);
  }
  play_->setText(on ? "Pause" : "Play");
  if (on && collider_)
    timer_->start();
  else
    timer_->stop();
}

void CollisionPanel::set_hide_removed(bool on) { removed_->setCurrentIndex(on ? 1 : 0); }

void CollisionPanel::rebuild() {
  collider_.reset();
  result_.reset();
  counts_.clear();
  update_chart();
  const Item* ia = doc_->find(a_);
  const Item* ib = doc_->find(b_);
  mesh_a_ = ia ? ia->mesh : nullptr;
  mesh_b_ = ib ? ib->mesh : nullptr;
  create_->setEnabled(false);
  if (!mesh_a_ || !mesh_b_) {
    status_->setText(a_ || b_ ? "Choose the other mesh too." : "Choose two meshes of the document.");
    set_playing(false);
    clear_view();
    return;
  }
  if (a_ == b_) {
    status_->setText(
        "A and B are the same item: choose two (duplicate an item to test a mesh against a copy of itself).");
    clear_view();
    return;
  }
  start_job(true);
}

void CollisionPanel::recount() {
  if (!mesh_a_ || !mesh_b_ || a_ == b_) return;
  start_job(false);
}

void CollisionPanel::start_job(bool new_tree) {
  // One job at a time: the newest request runs when this one ends (with a new tree if any request
  // since the last count asked for one).
  needs_tree_ = needs_tree_ || new_tree;
  jobs_->request_latest("Counting collisions", [this] { return count_work(); });
}

JobRunner::Work CollisionPanel::count_work() {
  if (!mesh_a_ || !mesh_b_ || a_ == b_) return {};
  const bool new_tree = needs_tree_ || !collider_;
  needs_tree_ = false;
  const collision::Options options{static_cast<collision::Mode>(mode_->currentData().toInt()), contact_->isChecked()};
  auto a = mesh_a_;
  auto b = mesh_b_;
  std::shared_ptr<collision::Collider> collider = new_tree ? nullptr : collider_;
  collider_.reset();  // the job owns it until it hands it back
  const collision::Path p = path();
  const Transform start = b_start(), place_a = a_placement();
  return [this, a, b, options, collider, p, start, place_a](Progress& progress) mutable -> JobRunner::Apply {
    const bool build_tree = !collider;
    Progress build = progress.part(0.0, build_tree ? 0.3 : 0.0);
    if (build_tree) collider = std::make_shared<collision::Collider>(*a, *b, options, &build);
    std::vector<std::size_t> counts;
    Progress sweep = progress.part(build_tree ? 0.3 : 0.0, 1.0);
    for (int k = 0; k <= p.steps; ++k) {
      sweep.stage("step " + std::to_string(k) + " of " + std::to_string(p.steps));
      Progress one = sweep.part(static_cast<double>(k) / (p.steps + 1), static_cast<double>(k + 1) / (p.steps + 1));
      counts.push_back(collider->run(p.at_step(k, start), place_a, &one).tagged_count);
    }
    return [this, collider, counts, a, b] {
      if (a != mesh_a_ || b != mesh_b_) return;  // the pair changed meanwhile
      collider_ = collider;
      counts_ = counts;
      update_chart();
      create_->setEnabled(true);
      show_step(timeline_->value());
      if (play_->isChecked()) timer_->start();
    };
  };
}

void CollisionPanel::show_step(int k) {
  shown_step_ = std::clamp(k, 0, steps_->value());
  if (timeline_->value() != shown_step_) {
    const QSignalBlocker block(timeline_);
    timeline_->setValue(shown_step_);
  }
  if (!collider_) return;
  QElapsedTimer clock;
  clock.start();
  const collision::Path p = path();
  result_ = collider_->run(p.at_step(shown_step_, b_start()), a_placement());
  draw();
  const auto& r = *result_;
  QString text =
      QString(
          "Step %1 of %2: <b>%3</b> of %4 cells of A collide, held by %5 cells of B (%6 vertices of A inside B); %7 ms")
          .arg(shown_step_)
          .arg(p.steps)
          .arg(count(r.tagged_count), count(mesh_a_->cell_count()), count(r.involved_count), count(r.vertices_inside))
          .arg(clock.elapsed());
  if (collider_->options().mode == collision::Mode::Overlap)
    text += QString("<br>The thesis' vertex test finds %1 of them; %2 only the overlap test.")
                .arg(count(r.vertex_rule_count), count(r.tagged_count - r.vertex_rule_count));
  status_->setText(text);
  chart_->set_selected({shown_step_});
}

void CollisionPanel::draw() {
  if (!result_ || !collider_ || !isVisible()) return;
  CollisionView view;
  view.a = a_;
  view.b = b_;
  view.b_placement = path().at_step(shown_step_, b_start());
  view.tagged = indices_of(result_->tagged);
  view.involved = indices_of(result_->involved);
  if (removed_->currentIndex() == 1)
    view.a_free = std::make_shared<const Mesh>(collision::collision_free(*mesh_a_, *result_));
  scene_->set_collision_view(std::move(view));
}

void CollisionPanel::clear_view() { scene_->clear_collision_view(); }

void CollisionPanel::update_chart() {
  QStringList categories;
  std::vector<double> values;
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    categories << QString::number(k);
    values.push_back(static_cast<double>(counts_[k]));
  }
  chart_->set_data(counts_.empty() ? QString() : "Colliding cells of A per step", categories,
                   {{"colliding cells", values, QColor(220, 40, 40)}});
  std::size_t worst = 0, at = 0;
  for (std::size_t k = 0; k < counts_.size(); ++k)
    if (counts_[k] > worst) {
      worst = counts_[k];
      at = k;
    }
  summary_->setText(counts_.empty()
                        ? QString()
                        : QString("Most collisions at step %1: %2 cells. Steps free of collisions: %3 of %4.")
                              .arg(at)
                              .arg(count(worst))
                              .arg(std::count(counts_.begin(), counts_.end(), std::size_t{0}))
                              .arg(counts_.size()));
}

bool CollisionPanel::create_collision_free(bool merge) {
  if (!result_ || !collider_) return false;
  const Item* ia = doc_->find(a_);
  const Item* ib = doc_->find(b_);
  if (!ia || !ib) return false;
  const QString name = QString("%1 without %2 (step %3)").arg(ia->name, ib->name).arg(shown_step_);
  const QString source = "collision-free at step " + QString::number(shown_step_);
  if (!merge) return ops_->create_collision_free(a_, *result_, name, source);
  return ops_->create_collision_free(a_, *result_, name + " + " + ib->name, source, b_,
                                     ia->transform.inverse() * path().at_step(shown_step_, b_start()));
}

QString CollisionPanel::csv() const {
  QString out = "step,t,tagged\n";
  const int n = steps_->value();
  for (std::size_t k = 0; k < counts_.size(); ++k)
    out += QString("%1,%2,%3\n").arg(k).arg(n > 0 ? static_cast<double>(k) / n : 0.0).arg(counts_[k]);
  return out;
}

void CollisionPanel::export_frames(const QString& directory) {
  if (!collider_) throw Error("the collisions are not counted yet");
  if (!QDir().mkpath(directory)) throw FileError(directory.toStdString() + ": cannot create the folder");
  const bool was_playing = playing();
  set_playing(false);
  const int keep = shown_step_;
  std::vector<image::Image> frames;
  for (int k = 0; k <= steps_->value(); ++k) {
    show_step(k);
    scene_->render();
    const QImage picture = viewport_->grabFramebuffer();
    const QString file = QDir(directory).filePath(QString("frame_%1.png").arg(k, 3, 10, QChar('0')));
    views::save_png(file, picture);
    frames.push_back(to_image(picture.scaledToWidth(std::min(picture.width(), 640), Qt::SmoothTransformation)));
  }
  io::write_animation(QDir(directory).filePath("animation.gif").toStdString(), frames, speed_->value());
  show_step(keep);
  set_playing(was_playing);
}

std::array<double, 3> CollisionPanel::world_at(int x, int y, const std::array<double, 3>& reference) const {
  vtkRenderer* r = viewport_->renderer();
  std::array<double, 3> world = reference;  // (at infinity: the reference itself)
  views::display_to_world(r, x, y, views::display_depth(r, reference), world);
  return world;
}

bool CollisionPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched != viewport_ || !drag_->isChecked() || !collider_) return QWidget::eventFilter(watched, event);
  const auto type = event->type();
  if (type != QEvent::MouseButtonPress && type != QEvent::MouseMove && type != QEvent::MouseButtonRelease)
    return QWidget::eventFilter(watched, event);
  auto* mouse = static_cast<QMouseEvent*>(event);
  const double ratio = viewport_->devicePixelRatioF();
  const int x = static_cast<int>(mouse->position().x() * ratio);
  const int y = static_cast<int>((viewport_->height() - mouse->position().y()) * ratio);
  if (type == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) {
    dragging_ = true;
    drag_move_ = {dx_->value(), dy_->value(), dz_->value()};
    drag_from_ = world_at(x, y, path().at_step(steps_->value(), b_start()).apply(b_centre()));
    timeline_->setValue(steps_->value());  // the end of the path is what moves
    return true;
  }
  if (type == QEvent::MouseMove && dragging_) {
    const auto now = world_at(x, y, drag_from_);
    const bool flat = mesh_a_->dimension == 2 && mesh_b_->dimension == 2;
    const QSignalBlocker b1(dx_), b2(dy_), b3(dz_);
    dx_->setValue(drag_move_[0] + now[0] - drag_from_[0]);
    dy_->setValue(drag_move_[1] + now[1] - drag_from_[1]);
    dz_->setValue(flat ? 0.0 : drag_move_[2] + now[2] - drag_from_[2]);
    show_step(steps_->value());  // live: B follows the mouse, the tagged cells with it
    return true;
  }
  if (type == QEvent::MouseButtonRelease && dragging_) {
    dragging_ = false;
    recount();
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

void CollisionPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  draw();
}

void CollisionPanel::hideEvent(QHideEvent* event) {
  QWidget::hideEvent(event);
  set_playing(false);
  clear_view();
}

}  // namespace amesh::app
