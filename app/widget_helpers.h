// Small widget behaviours the main window puts together: panels in scroll areas that do not steal
// the wheel, and window shortcuts that win over a widget's own keys.
#pragma once

#include <vector>

class QAction;
class QObject;
class QWidget;

namespace amesh::app {

// `panel` in a frameless scroll area. The wheel over the panel scrolls it: a spin box or slider
// that passes under the cursor takes the wheel only once the user has clicked it, a combo box
// never.
QWidget* scrolled_panel(QWidget* panel, QWidget* parent);

// The given (enabled) actions' shortcuts run while `widget` has the focus, although the widget
// would take those keys itself (a tree view takes Home for navigation and digits for its search).
void give_shortcuts_priority(QWidget* widget, std::vector<QAction*> actions);

}  // namespace amesh::app
