// Helpers of the GUI tests: answering dialogs, waiting for jobs, mouse drags on charts and
// sliders as a user makes them, a window of the usual size.
#pragma once

#include <QApplication>
#include <QChart>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTest>
#include <QTimer>
#include <QTreeView>

#include <cmath>
#include <functional>
#include <memory>

#include "app/main_window.h"
#include "core/image/image.h"
#include "core/io/image_io.h"
#include "test_support.h"

namespace amesh::test {

// The shipped samples the studio tests open.
inline const QString kBox = QString(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh";
inline const QString kSquare = QString(AMESH_SOURCE_DIR) + "/resources/samples/square-bad-cells.msh";

using amesh::app::MainWindow;

// Calls `act` on the first modal dialog of type T that appears (polling), within a few seconds.
template <class T>
void when_dialog(std::function<void(T*)> act) {
  auto tries = std::make_shared<int>(0);
  auto poll = std::make_shared<std::function<void()>>();
  *poll = [act, tries, poll] {
    if (auto* dialog = qobject_cast<T*>(QApplication::activeModalWidget())) {
      act(dialog);
      return;
    }
    if (++*tries < 100) QTimer::singleShot(50, *poll);
  };
  QTimer::singleShot(50, *poll);
}

inline void answer_file_dialog(const QString& path, const QString& filter = {}) {
  when_dialog<QFileDialog>([path, filter](QFileDialog* d) {
    if (!filter.isEmpty()) d->selectNameFilter(filter);
    // Type the path into the dialog's file name field and press Enter, as a user would.
    auto* edit = d->findChild<QLineEdit*>("fileNameEdit");
    if (!edit) {
      d->selectFile(path);
      QMetaObject::invokeMethod(d, "accept", Qt::QueuedConnection);
      return;
    }
    edit->setText(path);
    QTest::keyClick(edit, Qt::Key_Return);
  });
}

inline bool wait_idle(MainWindow& w, int ms = 60000) {
  QTest::qWait(100);
  QElapsedTimer t;
  t.start();
  while (w.jobs()->busy() && t.elapsed() < ms) QTest::qWait(20);
  QTest::qWait(50);
  return !w.jobs()->busy();
}

inline QString sample_picture(const test::TempDir& dir) {
  const std::string path = dir.file("shapes.png");
  io::write_image(path, image::sample_picture());
  return QString::fromStdString(path);
}

inline void open_through_menu(MainWindow& w, const QString& action, const QString& path) {
  answer_file_dialog(path);
  w.action(action)->trigger();
  QVERIFY(wait_idle(w));
}

inline QMessageBox* visible_message_box() {
  for (QWidget* widget : QApplication::topLevelWidgets())
    if (auto* box = qobject_cast<QMessageBox*>(widget); box && box->isVisible()) return box;
  return nullptr;
}

// A left-button drag across a chart from one category to another, as mouse events.
inline void drag_chart(views::BarChart* chart, int from, int to) {
  const QRectF area = chart->chart()->plotArea();
  const double step = area.width() / chart->categories().size();
  auto point = [&](int k) {
    return chart->mapFromScene(chart->chart()->mapToScene(QPointF(area.left() + (k + 0.5) * step, area.center().y())));
  };
  // Mouse events of a QGraphicsView arrive at its viewport, in viewport coordinates.
  QWidget* target = chart->viewport();
  const QPoint a = point(from), b = point(to);
  QMouseEvent press(QEvent::MouseButtonPress, a, target->mapToGlobal(a), Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(target, &press);
  for (int i = 1; i <= 5; ++i) {
    const QPoint p = a + (b - a) * i / 5;
    QMouseEvent move(QEvent::MouseMove, p, target->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(target, &move);
  }
  QMouseEvent release(QEvent::MouseButtonRelease, b, target->mapToGlobal(b), Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(target, &release);
}

// Presses the slider's handle with the mouse, drags it pixel by pixel until the slider shows
// `target` and releases it there: one continuous drag, as a user makes it.
inline void drag_slider(QSlider* slider, int target) {
  QStyleOptionSlider option;
  option.initFrom(slider);
  option.orientation = slider->orientation();
  option.minimum = slider->minimum();
  option.maximum = slider->maximum();
  option.sliderPosition = slider->value();
  option.sliderValue = slider->value();
  const QRect handle = slider->style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderHandle, slider);
  const QPoint start = handle.center();
  QTest::mousePress(slider, Qt::LeftButton, Qt::NoModifier, start);
  const int direction = target >= slider->value() ? 1 : -1;
  QPoint p = start;
  for (int dx = 1; dx < 2 * slider->width() && slider->value() != target; ++dx) {
    p = start + QPoint(direction * dx, 0);
    QMouseEvent move(QEvent::MouseMove, p, slider->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(slider, &move);
  }
  QTest::mouseRelease(slider, Qt::LeftButton, Qt::NoModifier, p);
}

inline void click_chart(views::BarChart* chart, int k) {
  const QRectF area = chart->chart()->plotArea();
  const double step = area.width() / chart->categories().size();
  const QPoint p =
      chart->mapFromScene(chart->chart()->mapToScene(QPointF(area.left() + (k + 0.5) * step, area.center().y())));
  QWidget* target = chart->viewport();
  QMouseEvent press(QEvent::MouseButtonPress, p, target->mapToGlobal(p), Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(target, &press);
  QMouseEvent release(QEvent::MouseButtonRelease, p, target->mapToGlobal(p), Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(target, &release);
}

// Selects exactly these items in the document tree, as a Ctrl+click on each would.
inline void select_items(MainWindow& w, std::initializer_list<app::ItemId> ids) {
  auto* selection = w.tree()->selectionModel();
  selection->clearSelection();
  for (app::ItemId id : ids)
    selection->select(w.document()->index_of(id), QItemSelectionModel::Select | QItemSelectionModel::Rows);
}

inline app::ItemId open_and_wait(MainWindow& w, const QString& path) {
  const std::size_t before = w.document()->size();
  w.operations()->open_file(path);
  if (!wait_idle(w) || w.document()->size() != before + 1) return 0;
  return w.document()->items().back().id;
}

inline std::unique_ptr<MainWindow> make_window() {
  auto w = std::make_unique<MainWindow>();
  w->resize(1400, 900);
  w->show();
  if (!QTest::qWaitForWindowExposed(w.get())) qWarning("window not exposed");
  return w;
}

}  // namespace amesh::test
