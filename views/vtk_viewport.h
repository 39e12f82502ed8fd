// The Qt6 <-> VTK bridge: a QOpenGLWidget that owns a vtkGenericOpenGLRenderWindow (VTK renders
// into the widget's framebuffer inside paintGL) and forwards mouse, wheel and key events to a
// vtkGenericRenderWindowInteractor. Debian's VTK Qt module is built for Qt5, hence this class.
#pragma once

#include <QOpenGLWidget>
#include <QPoint>

#include <array>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkInteractorStyle;

namespace amesh::views {

// The world point under display position (x, y) at display depth z in [0, 1] (false at
// infinity): the one conversion the studio's pointer readout, picking and dragging use.
bool display_to_world(vtkRenderer* renderer, double x, double y, double z, std::array<double, 3>& out);
// The display depth of a world point (for a drag that keeps a point at its depth).
double display_depth(vtkRenderer* renderer, const std::array<double, 3>& world);

class VtkViewport : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkViewport(QWidget* parent = nullptr);
  ~VtkViewport() override;

  // The OpenGL 3.2 core profile VTK needs; set as the default before the QApplication exists.
  static void install_default_format();

  vtkGenericOpenGLRenderWindow* render_window() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  // The renderer created with the widget (more can be added for side-by-side views).
  vtkRenderer* renderer() const;
  void set_interactor_style(vtkInteractorStyle* style);

  // Schedules a repaint (VTK renders in paintGL).
  void request_render();
  // Renders now and returns the framebuffer.
  QImage snapshot();

 signals:
  // A frame was drawn (after paintGL's render): benchmarks time what reaches the screen by it.
  void rendered();
  // A left click without a drag (for picking), in VTK display coordinates (y up).
  void clicked(int x, int y, Qt::KeyboardModifiers modifiers);
  // The mouse moved over the viewport (display coordinates, y up).
  void hovered(int x, int y);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void keyReleaseEvent(QKeyEvent* event) override;
  void enterEvent(QEnterEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void forward_position(const QPointF& position, Qt::KeyboardModifiers modifiers, bool repeat = false);
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkGenericRenderWindowInteractor> interactor_;
  vtkNew<vtkRenderer> renderer_;
  QPoint press_position_;
  bool dragged_ = false;
  bool initialized_ = false;
};

}  // namespace amesh::views
