#include "app/pointer_readout.h"

#include <QLabel>
#include <QStatusBar>
#include <QTimer>
#include <array>

#include <vtkRenderer.h>

#include "app/image_panel.h"
#include "app/quality_panel.h"
#include "app/scene.h"
#include "views/vtk_viewport.h"

namespace amesh::app {
using views::display_to_world;

PointerReadout::PointerReadout(views::VtkViewport* viewport, Scene* scene, ImagePanel* image_panel,
                               QualityPanel* quality_panel, QStatusBar* bar, QObject* parent)
    : QObject(parent), viewport_(viewport), scene_(scene), image_panel_(image_panel), quality_panel_(quality_panel) {
  position_ = new QLabel(bar);
  position_->setMinimumWidth(200);
  cell_ = new QLabel(bar);
  bar->addWidget(position_);
  bar->addWidget(cell_, 1);
  hover_timer_ = new QTimer(this);
  hover_timer_->setSingleShot(true);
  hover_timer_->setInterval(60);
  connect(viewport_, &views::VtkViewport::clicked, this, [this](int x, int y) { clicked(x, y); });
  connect(viewport_, &views::VtkViewport::hovered, this, [this](int x, int y) {
    hover_x_ = x;
    hover_y_ = y;
    hover_timer_->start();
  });
  connect(hover_timer_, &QTimer::timeout, this, [this] { hovered(hover_x_, hover_y_); });
  // A cell of an item no longer drawn (hidden, or gone) is not described (issue 27).
  connect(scene_, &Scene::layers_changed, this, [this] {
    if (described_ && !scene_->drawn(described_)) clear_cell();
  });
}

void PointerReadout::clear_cell() {
  cell_->clear();
  described_ = 0;
}

QString PointerReadout::cell_text() const { return cell_->text(); }

void PointerReadout::clicked(int x, int y) {
  if (image_panel_->eyedropper_armed()) {
    std::array<double, 3> world{};
    if (display_to_world(viewport_->renderer(), x, y, 0.0, world)) image_panel_->pick_colour_at(world[0], world[1]);
    return;
  }
  if (auto p = scene_->pick(x, y)) {
    quality_panel_->cell_picked(p->item, p->cell);
    cell_->setText(quality_panel_->describe(p->item, p->cell));
    described_ = p->item;
  } else {
    quality_panel_->clear_highlight();
  }
}

void PointerReadout::hovered(int x, int y) {
  std::array<double, 3> position{};
  QString cell_text;
  if (auto p = hover_pick_ ? scene_->pick(x, y) : std::nullopt) {
    position = p->position;
    cell_text = quality_panel_->describe(p->item, p->cell);
    described_ = p->item;
  } else {
    display_to_world(viewport_->renderer(), x, y, 0.5, position);
  }
  position_->setText(QStringLiteral("x %1  y %2  z %3")
                         .arg(position[0], 0, 'g', 5)
                         .arg(position[1], 0, 'g', 5)
                         .arg(position[2], 0, 'g', 5));
  cell_->setText(cell_text);
}

}  // namespace amesh::app
