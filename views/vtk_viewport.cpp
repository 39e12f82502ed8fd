#include "views/vtk_viewport.h"

#include <QKeyEvent>
#include <QOpenGLContext>
#include <QMouseEvent>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkRenderer.h>

namespace amesh::views {

VtkViewport::VtkViewport(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setMinimumSize(200, 150);
  window_->AddRenderer(renderer_);
  window_->SetMultiSamples(0);  // the widget framebuffer is single-sampled
  window_->SetInteractor(interactor_);
  interactor_->SetRenderWindow(window_);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
  // Renders go through paintGL: the interactor asks for one, Qt schedules it.
  interactor_->EnableRenderOff();
  vtkNew<vtkCallbackCommand> on_render;
  on_render->SetClientData(this);
  on_render->SetCallback(
      [](vtkObject*, unsigned long, void* self, void*) { static_cast<VtkViewport*>(self)->update(); });
  interactor_->AddObserver(vtkCommand::RenderEvent, on_render);
  // VTK makes the context current through the widget.
  vtkNew<vtkCallbackCommand> make_current;
  make_current->SetClientData(this);
  // Only when the context is not current already: QOpenGLWidget::makeCurrent() also binds the
  // widget's framebuffer, and doing that in the middle of a VTK render (VTK asks again after
  // binding its own framebuffers) makes VTK attach its buffers to the widget's framebuffer.
  make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    auto* widget = static_cast<VtkViewport*>(self);
    if (QOpenGLContext::currentContext() != widget->context()) widget->makeCurrent();
  });
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
  vtkNew<vtkCallbackCommand> is_current;
  is_current->SetClientData(this);
  is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* answer) {
    auto* widget = static_cast<VtkViewport*>(self);
    *static_cast<bool*>(answer) = widget->context() && widget->context() == QOpenGLContext::currentContext();
  });
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current);
  renderer_->SetBackground(0.96, 0.96, 0.97);
  renderer_->SetBackground2(0.78, 0.81, 0.86);
  renderer_->GradientBackgroundOn();
  // Faded meshes behind highlighted cells are translucent: sort their fragments properly.
  renderer_->SetUseDepthPeeling(true);
  // Three peels: the faded surface is one colour per cell at 18 % opacity, so the layers behind the
  // third add nothing visible; each peel is a pass over the viewport (in software, tens of ms).
  renderer_->SetMaximumNumberOfPeels(3);
  renderer_->SetOcclusionRatio(0.0);
}

VtkViewport::~VtkViewport() {
  makeCurrent();
  window_->Finalize();
  doneCurrent();
}

void VtkViewport::install_default_format() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setDepthBufferSize(24);
  format.setAlphaBufferSize(8);
  format.setStencilBufferSize(0);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

vtkGenericOpenGLRenderWindow* VtkViewport::render_window() const { return window_; }
vtkGenericRenderWindowInteractor* VtkViewport::interactor() const { return interactor_; }
vtkRenderer* VtkViewport::renderer() const { return renderer_; }
void VtkViewport::set_interactor_style(vtkInteractorStyle* style) { interactor_->SetInteractorStyle(style); }

void VtkViewport::request_render() { update(); }

QImage VtkViewport::snapshot() { return grabFramebuffer(); }

void VtkViewport::initializeGL() {
  window_->SetOwnContext(false);
  window_->SetReadyForRendering(true);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->OpenGLInitContext();
  initialized_ = true;
}

void VtkViewport::resizeGL(int w, int h) {
  const double ratio = devicePixelRatioF();
  const int pw = static_cast<int>(w * ratio), ph = static_cast<int>(h * ratio);
  window_->SetSize(pw, ph);
  interactor_->SetSize(pw, ph);
  interactor_->ConfigureEvent();
}

void VtkViewport::paintGL() {
  if (!initialized_) return;
  // VTK renders into its own framebuffers and blits the result into the framebuffer bound now:
  // this widget's, which Qt composes into the window.
  window_->SetFrameBlitModeToBlitToCurrent();
  window_->Render();
  emit rendered();
}

void VtkViewport::forward_position(const QPointF& position, Qt::KeyboardModifiers modifiers, bool repeat) {
  const double ratio = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(position.x() * ratio), static_cast<int>(position.y() * ratio),
                                        (modifiers & Qt::ControlModifier) ? 1 : 0,
                                        (modifiers & Qt::ShiftModifier) ? 1 : 0, 0, repeat ? 1 : 0);
  interactor_->SetAltKey((modifiers & Qt::AltModifier) ? 1 : 0);
}

void VtkViewport::mousePressEvent(QMouseEvent* event) {
  press_position_ = event->position().toPoint();
  dragged_ = false;
  forward_position(event->position(), event->modifiers());
  switch (event->button()) {
    case Qt::LeftButton:
      interactor_->InvokeEvent(vtkCommand::LeftButtonPressEvent);
      break;
    case Qt::MiddleButton:
      interactor_->InvokeEvent(vtkCommand::MiddleButtonPressEvent);
      break;
    case Qt::RightButton:
      interactor_->InvokeEvent(vtkCommand::RightButtonPressEvent);
      break;
    default:
      break;
  }
}

void VtkViewport::mouseMoveEvent(QMouseEvent* event) {
  if ((event->position().toPoint() - press_position_).manhattanLength() > 3) dragged_ = true;
  forward_position(event->position(), event->modifiers());
  interactor_->InvokeEvent(vtkCommand::MouseMoveEvent);
  const double ratio = devicePixelRatioF();
  emit hovered(static_cast<int>(event->position().x() * ratio),
               static_cast<int>((height() - event->position().y() - 1) * ratio));
}

void VtkViewport::mouseReleaseEvent(QMouseEvent* event) {
  forward_position(event->position(), event->modifiers());
  switch (event->button()) {
    case Qt::LeftButton:
      interactor_->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
      break;
    case Qt::MiddleButton:
      interactor_->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent);
      break;
    case Qt::RightButton:
      interactor_->InvokeEvent(vtkCommand::RightButtonReleaseEvent);
      break;
    default:
      break;
  }
  if (event->button() == Qt::LeftButton && !dragged_) {
    const double ratio = devicePixelRatioF();
    emit clicked(static_cast<int>(event->position().x() * ratio),
                 static_cast<int>((height() - event->position().y() - 1) * ratio), event->modifiers());
  }
}

void VtkViewport::mouseDoubleClickEvent(QMouseEvent* event) {
  forward_position(event->position(), event->modifiers(), true);
  if (event->button() == Qt::LeftButton) interactor_->InvokeEvent(vtkCommand::LeftButtonPressEvent);
}

void VtkViewport::wheelEvent(QWheelEvent* event) {
  forward_position(event->position(), event->modifiers());
  const int delta = event->angleDelta().y();
  if (delta > 0) interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
  if (delta < 0) interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
  event->accept();
}

void VtkViewport::keyPressEvent(QKeyEvent* event) {
  const QString text = event->text();
  const char key = text.isEmpty() ? '\0' : text.at(0).toLatin1();
  // The trackball style's own keys would quit (q, e) or change the whole scene (w, s, 3, f, p):
  // the application's menus own those; only 'r' (reset the camera) goes through.
  if (key != 'r') {
    QOpenGLWidget::keyPressEvent(event);
    return;
  }
  interactor_->SetKeyEventInformation((event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                      (event->modifiers() & Qt::ShiftModifier) ? 1 : 0, key,
                                      event->isAutoRepeat() ? 1 : 0, text.toLatin1().constData());
  interactor_->InvokeEvent(vtkCommand::KeyPressEvent);
  interactor_->InvokeEvent(vtkCommand::CharEvent);
}

void VtkViewport::keyReleaseEvent(QKeyEvent* event) { QOpenGLWidget::keyReleaseEvent(event); }

void VtkViewport::enterEvent(QEnterEvent* event) {
  interactor_->InvokeEvent(vtkCommand::EnterEvent);
  QOpenGLWidget::enterEvent(event);
}

void VtkViewport::leaveEvent(QEvent* event) {
  interactor_->InvokeEvent(vtkCommand::LeaveEvent);
  QOpenGLWidget::leaveEvent(event);
}

bool display_to_world(vtkRenderer* renderer, double x, double y, double z, std::array<double, 3>& out) {
  renderer->SetDisplayPoint(x, y, z);
  renderer->DisplayToWorld();
  double world[4];
  renderer->GetWorldPoint(world);
  if (world[3] == 0) return false;
  for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k)] = world[k] / world[3];
  return true;
}

double display_depth(vtkRenderer* renderer, const std::array<double, 3>& world) {
  renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
  renderer->WorldToDisplay();
  double display[3];
  renderer->GetDisplayPoint(display);
  return display[2];
}

}  // namespace amesh::views
