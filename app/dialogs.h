// The studio's dialogs, apart from the window that opens them: remesh parameters, item
// placement, preferences, the usage window, About. Each returns what the user chose; the caller
// hands it to an operation.
#pragma once

#include <QDialog>
#include <QString>

#include <optional>
#include <string>

#include "core/engines/mesher.h"
#include "core/transform.h"

class QWidget;

namespace amesh::app {

struct RemeshChoice {
  std::string engine;
  engines::MeshRequest request;
};
// Engine and bounds for Mesh > Remesh with Engine (nullopt: cancelled). Object names of the
// fields: engine, radius_edge, max_volume, min_dihedral, split_boundary.
std::optional<RemeshChoice> ask_remesh(QWidget* parent, const QString& item_name);

// A translation and a rotation (degrees about an axis through `pivot`) for Edit > Place Item.
std::optional<Transform> ask_placement(QWidget* parent, const QString& item_name, const Transform& current,
                                       const std::array<double, 3>& pivot);

struct Preferences {
  double eyedropper_tolerance = 2.0;
  bool hover_pick = true;
  bool confirm_quit = true;
};
std::optional<Preferences> ask_preferences(QWidget* parent, const Preferences& current);

// Help > Usage: a window of its own with a Close button (Esc closes it too).
QDialog* make_usage_window(QWidget* parent);
void show_about(QWidget* parent);

}  // namespace amesh::app
