#include "app/widget_helpers.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QKeyEvent>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>

namespace amesh::app {
namespace {

class WheelGuard : public QObject {
 public:
  explicit WheelGuard(QScrollArea* scroll) : QObject(scroll), scroll_(scroll) {}
  bool eventFilter(QObject* watched, QEvent* event) override {
    auto* w = qobject_cast<QWidget*>(watched);
    // A combo box never takes the wheel (its popup chooses): it keeps the focus after a choice,
    // and scrolling the panel on then changed it (a helper saw boundary free turn into keep).
    if (event->type() != QEvent::Wheel || !w || (w->hasFocus() && !qobject_cast<QComboBox*>(w))) return false;
    QApplication::sendEvent(scroll_->verticalScrollBar(), event);
    return true;
  }

 private:
  QScrollArea* scroll_;
};

class ShortcutsFirst : public QObject {
 public:
  ShortcutsFirst(QObject* parent, std::vector<QAction*> actions) : QObject(parent), actions_(std::move(actions)) {}
  bool eventFilter(QObject*, QEvent* event) override {
    if (event->type() != QEvent::ShortcutOverride) return false;
    const auto* key = static_cast<QKeyEvent*>(event);
    const QKeySequence pressed(key->keyCombination());
    for (QAction* a : actions_)
      if (a->isEnabled() && a->shortcut() == pressed) {
        event->ignore();  // not overridden: the window's shortcut runs
        return true;
      }
    return false;
  }

 private:
  std::vector<QAction*> actions_;
};

}  // namespace

QWidget* scrolled_panel(QWidget* panel, QWidget* parent) {
  auto* scroll = new QScrollArea(parent);
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* guard = new WheelGuard(scroll);
  for (QWidget* child : panel->findChildren<QWidget*>()) {
    if (qobject_cast<QComboBox*>(child) || qobject_cast<QAbstractSpinBox*>(child) || qobject_cast<QSlider*>(child)) {
      child->setFocusPolicy(Qt::StrongFocus);
      child->installEventFilter(guard);
    }
  }
  return scroll;
}

void give_shortcuts_priority(QWidget* widget, std::vector<QAction*> actions) {
  widget->installEventFilter(new ShortcutsFirst(widget, std::move(actions)));
}

}  // namespace amesh::app
