#include "app/clip_bar.h"

#include <QComboBox>
#include <QLabel>
#include <QSlider>

#include "app/scene.h"

namespace amesh::app {

ClipBar::ClipBar(Scene* scene, QWidget* parent) : QToolBar("Clipping", parent), scene_(scene) {
  setObjectName("ClipBar");
  addWidget(new QLabel(" Clip along ", this));
  axis_ = new QComboBox(this);
  axis_->addItems({"x", "y", "z"});
  addWidget(axis_);
  position_ = new QSlider(Qt::Horizontal, this);
  position_->setRange(0, 100);
  position_->setValue(50);
  position_->setMinimumWidth(200);
  position_->setMaximumWidth(360);
  addWidget(position_);
  hide();
  connect(axis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { apply(); });
  connect(position_, &QSlider::valueChanged, this, [this] { apply(); });
}

void ClipBar::set_clipping(bool on) {
  on_ = on;
  setVisible(on);
  apply();
}

void ClipBar::apply() { scene_->set_clip(on_, axis_->currentIndex(), position_->value() / 100.0); }

}  // namespace amesh::app
