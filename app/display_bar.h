// The Display toolbar: the display properties (app/scene.h Display) of the selected items, the
// way ParaView's toolbars edit the active one: the colouring, edges and wireframe (the View
// menu's actions, shown here as buttons), the opacity and the point size. It shows the current
// item's properties and applies a change to every selected item, or to every item and the default
// for new ones when nothing is selected. Colourings an item has no data for are disabled.
#pragma once

#include <QToolBar>

#include <functional>
#include <vector>

#include "app/document.h"
#include "app/scene.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace amesh::app {

class DisplayBar : public QToolBar {
  Q_OBJECT
 public:
  // `targets`: the selected items, the current one first. `colour_actions`: one per
  // views::Colouring in its order; `edges`, `wireframe`: the View menu's checkable actions.
  DisplayBar(Document* document, Scene* scene, std::function<std::vector<ItemId>()> targets,
             std::vector<QAction*> colour_actions, QAction* edges, QAction* wireframe, QWidget* parent);

  // Applies `change` to the targets' display properties (see above) and shows the result.
  void edit(const std::function<void(Display&)>& change);
  // Shows the current item's properties (after a selection change or an edit elsewhere).
  void refresh();

  QComboBox* colour_combo() const { return colour_; }
  QSpinBox* opacity_spin() const { return opacity_; }
  QDoubleSpinBox* point_size_spin() const { return point_size_; }

 private:
  Document* doc_;
  Scene* scene_;
  std::function<std::vector<ItemId>()> targets_;
  std::vector<QAction*> colour_actions_;
  QAction *edges_, *wireframe_;
  QLabel* name_;
  QComboBox* colour_;
  QSpinBox* opacity_;
  QDoubleSpinBox* point_size_;
  bool refreshing_ = false;
};

}  // namespace amesh::app
