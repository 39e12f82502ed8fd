// The Clipping toolbar (View > Clipping Plane): the axis and the plane's position along it as a
// share of the visible bounds; every change goes to Scene::set_clip.
#pragma once

#include <QToolBar>

class QComboBox;
class QSlider;

namespace amesh::app {

class Scene;

class ClipBar : public QToolBar {
  Q_OBJECT
 public:
  ClipBar(Scene* scene, QWidget* parent);

  // The plane on or off (the bar is shown while it is on).
  void set_clipping(bool on);
  bool clipping() const { return on_; }

 private:
  void apply();

  Scene* scene_;
  QComboBox* axis_;
  QSlider* position_;
  bool on_ = false;
};

}  // namespace amesh::app
