// What the pointer does in the viewport: the world position and the cell under it in the status
// bar (picking while hovering is a preference), a click selects that cell in the Quality panel (or
// clears the highlight), and an armed eyedropper takes the image colour under a click instead.
#pragma once

#include <QObject>

#include <cstdint>

class QLabel;
class QStatusBar;
class QTimer;

namespace amesh::views {
class VtkViewport;
}

namespace amesh::app {

class ImagePanel;
class QualityPanel;
class Scene;

class PointerReadout : public QObject {
  Q_OBJECT
 public:
  PointerReadout(views::VtkViewport* viewport, Scene* scene, ImagePanel* image_panel, QualityPanel* quality_panel,
                 QStatusBar* bar, QObject* parent);

  void set_hover_pick(bool on) { hover_pick_ = on; }
  // Forgets the cell described (its item may be gone).
  void clear_cell();
  // The cell's description shown (empty: none), and the item it belongs to.
  QString cell_text() const;

 private:
  void clicked(int x, int y);
  void hovered(int x, int y);

  views::VtkViewport* viewport_;
  Scene* scene_;
  ImagePanel* image_panel_;
  QualityPanel* quality_panel_;
  QLabel* position_;
  QLabel* cell_;
  QTimer* hover_timer_;
  int hover_x_ = 0, hover_y_ = 0;
  bool hover_pick_ = true;
  std::uint64_t described_ = 0;  // the item whose cell the status bar describes (0: none)
};

}  // namespace amesh::app
