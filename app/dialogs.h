// The studio's dialogs, apart from the window that opens them: remesh parameters, item
// placement, preferences, the usage window, About. Each returns what the user chose; the caller
// hands it to an operation.
#pragma once

#include <QDialog>
#include <QString>

#include <functional>
#include <optional>
#include <string>

#include "core/engines/compare.h"
#include "core/engines/mesher.h"
#include "core/transform.h"

class QWidget;

namespace amesh::app {

struct RemeshChoice {
  std::string engine;
  engines::MeshRequest request;
};
// Engine, bounds and the engine's own settings for Mesh > Remesh with Engine (nullopt:
// cancelled). Each engine's tooltip and the label "guarantees" say what it promises; bounds it
// does not take are disabled. Object names: engine, guarantees, radius_edge, max_volume,
// min_dihedral, split_boundary, and per engine option use_<name> (ticked: given) and option_<name>.
std::optional<RemeshChoice> ask_remesh(QWidget* parent, const QString& item_name, int dimension = 3);

// The engines and common bounds for Mesh > Compare Engines (nullopt: cancelled). Object names:
// engine_<name> (ticked: run), max_volume (the area bound in 2D), radius_edge, min_dihedral (the
// minimum angle in 2D).
// The engines listed are those of the item's `dimension` (2: triangles in the plane, 3).
std::optional<engines::CompareRequest> ask_compare_engines(QWidget* parent, const QString& item_name, int dimension);

// The comparison's table (a window of its own, deleted when closed): one row per engine, as
// amesh compare-engines prints it; `select(row)` is called when a row is clicked. Object names:
// the table "engine_table".
QDialog* engine_table_window(QWidget* parent, const QString& title, const std::vector<engines::EngineRow>& rows,
                             std::function<void(int row)> select);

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
