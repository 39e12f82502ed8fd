#include "app/dialogs.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMessageBox>
#include <QSettings>
#include <QHeaderView>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>

#include <vtkVersion.h>

#include "core/engines/versions.h"
#include "core/io/image_io.h"

namespace amesh::app {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

// Adds OK and Cancel to a form dialog and runs it; true when accepted.
bool run_dialog(QDialog& dialog, QFormLayout* form) {
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  return dialog.exec() == QDialog::Accepted;
}

QDoubleSpinBox* spin(QDialog* parent, const char* name, double lo, double hi, double value, int decimals = 2,
                     const QString& off = {}) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setDecimals(decimals);
  s->setRange(lo, hi);
  s->setValue(value);
  if (!off.isEmpty()) s->setSpecialValueText(off);
  return s;
}

}  // namespace

std::optional<RemeshChoice> ask_remesh(QWidget* parent, const QString& item_name, int dimension) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Remesh " + item_name);
  auto* form = new QFormLayout(&dialog);
  auto* engine = new QComboBox(&dialog);
  engine->setObjectName("engine");
  std::map<QString, engines::Capabilities> capabilities;
  for (const std::string& name : engines::engine_names()) {
    const auto e = engines::make_engine(name);
    engines::Capabilities c = e->capabilities();
    if (c.dimension != dimension) continue;
    engine->addItem(q(name));
    engine->setItemData(engine->count() - 1, q(e->description() + ".\n" + c.guarantees), Qt::ToolTipRole);
    capabilities[q(name)] = std::move(c);
  }
  form->addRow("Engine", engine);
  auto* promise = new QLabel(&dialog);
  promise->setObjectName("guarantees");
  promise->setWordWrap(true);
  promise->setMinimumWidth(420);
  form->addRow(promise);
  // In 2D: the maximum area and the minimum angle in the same fields (no radius-edge bound).
  const bool solid = dimension == 3;
  auto* radius_edge = spin(&dialog, "radius_edge", 0, 100, solid ? 2.0 : 0.0, 2, "off");
  if (solid)
    form->addRow("Radius-edge ratio", radius_edge);
  else
    radius_edge->hide();
  auto* max_volume = spin(&dialog, "max_volume", 0, 1e12, 0, 6, "off");
  form->addRow(solid ? "Maximum volume" : "Maximum area", max_volume);
  auto* min_dihedral = spin(&dialog, "min_dihedral", 0, solid ? 70 : 60, 0, 2, "off");
  form->addRow(solid ? "Minimum dihedral angle" : "Minimum angle", min_dihedral);
  auto* split = new QCheckBox("Steiner points on the boundary allowed", &dialog);
  split->setObjectName("split_boundary");
  split->setChecked(true);
  form->addRow(split);
  // The engine's own settings (Capabilities::option_info): ticked ones are passed, the others
  // keep the engine's default.
  auto* settings_box = new QWidget(&dialog);
  auto* settings_form = new QFormLayout(settings_box);
  settings_form->setContentsMargins(0, 0, 0, 0);
  form->addRow(new QLabel("<b>Engine settings</b> (ticked: given; else the engine's default)", &dialog));
  form->addRow(settings_box);
  struct OptionField {
    std::string name;
    QCheckBox* use;
    QDoubleSpinBox* value;
  };
  std::vector<OptionField> fields;
  double parked_radius_edge = 0, parked_min_dihedral = 0;
  QSettings settings;
  const QString group = solid ? "remesh/" : "remesh2d/";
  auto key = [&group](const QString& e, const std::string& option) { return group + e + "/" + q(option); };
  auto show_engine = [&](const QString& name) {
    const engines::Capabilities& c = capabilities[name];
    promise->setText(c.guarantees.empty() ? QString() : q(c.guarantees));
    // Bounds the engine does not take are off and disabled, with the reason as tooltip.
    auto offer = [&](QWidget* w, bool takes) {
      w->setEnabled(takes);
      w->setToolTip(takes ? QString() : name + " does not take this bound");
    };
    // A bound set aside for an engine that does not take it comes back with the next one that does.
    auto park = [](QDoubleSpinBox* box, bool takes, double& parked) {
      if (!takes && box->isEnabled()) {
        parked = box->value();
        box->setValue(0);
      } else if (takes && !box->isEnabled()) {
        box->setValue(parked);
      }
    };
    const bool angle = solid ? c.min_dihedral : c.min_angle;
    park(radius_edge, c.radius_edge, parked_radius_edge);
    park(min_dihedral, angle, parked_min_dihedral);
    offer(radius_edge, c.radius_edge);
    offer(min_dihedral, angle);
    offer(max_volume, c.max_size);
    offer(split, c.keep_boundary);
    if (!c.keep_boundary) split->setChecked(true);
    while (settings_form->rowCount() > 0) settings_form->removeRow(0);
    fields.clear();
    for (const engines::EngineOption& o : c.option_info) {
      auto* use = new QCheckBox(q(o.name), settings_box);
      use->setObjectName(q("use_" + o.name));
      auto* value = new QDoubleSpinBox(settings_box);
      value->setObjectName(q("option_" + o.name));
      value->setDecimals(o.whole ? 0 : 6);
      // An open minimum (a length above 0): the field's smallest value is its first step above it.
      value->setRange(o.open_min ? std::max(o.min, 0.0) + 1e-6 : o.min, std::min(o.max, 1e12));
      value->setValue(std::isfinite(o.fallback) ? o.fallback
                                                : std::max(value->minimum(), std::min(1.0, value->maximum())));
      const QString what = q(o.what) + (std::isfinite(o.fallback) ? QStringLiteral(" (default %1)").arg(o.fallback)
                                                                  : QStringLiteral(" (default: from the input)"));
      use->setToolTip(what);
      value->setToolTip(what);
      value->setEnabled(false);
      QObject::connect(use, &QCheckBox::toggled, value, &QWidget::setEnabled);
      const QVariant saved = settings.value(key(name, o.name));
      if (saved.isValid()) {
        use->setChecked(true);
        value->setValue(saved.toDouble());
      }
      settings_form->addRow(use, value);
      fields.push_back({o.name, use, value});
    }
    if (c.option_info.empty()) settings_form->addRow(new QLabel("none", settings_box));
  };
  QObject::connect(engine, &QComboBox::currentTextChanged, &dialog, show_engine);
  // The last choice is the starting point.
  if (solid) radius_edge->setValue(settings.value(group + "radius_edge", radius_edge->value()).toDouble());
  max_volume->setValue(settings.value(group + "max_volume", 0.0).toDouble());
  min_dihedral->setValue(settings.value(group + "min_dihedral", 0.0).toDouble());
  split->setChecked(settings.value(group + "split_boundary", true).toBool());
  const QString last = settings.value(group + "engine", engine->currentText()).toString();
  if (last == engine->currentText() || engine->findText(last) < 0)
    show_engine(engine->currentText());
  else
    engine->setCurrentText(last);
  if (!run_dialog(dialog, form)) return std::nullopt;
  const QString chosen = engine->currentText();
  settings.setValue(group + "engine", chosen);
  if (solid) settings.setValue(group + "radius_edge", radius_edge->value());
  settings.setValue(group + "max_volume", max_volume->value());
  settings.setValue(group + "min_dihedral", min_dihedral->value());
  settings.setValue(group + "split_boundary", split->isChecked());
  RemeshChoice c;
  c.engine = chosen.toStdString();
  c.request.radius_edge = solid ? radius_edge->value() : 0.0;
  c.request.max_size = max_volume->value();
  (solid ? c.request.min_dihedral : c.request.min_angle) = min_dihedral->value();
  c.request.split_boundary = split->isChecked();
  for (const OptionField& f : fields) {
    if (f.use->isChecked()) {
      c.request.engine_options[f.name] = f.value->value();
      settings.setValue(key(chosen, f.name), f.value->value());
    } else {
      settings.remove(key(chosen, f.name));
    }
  }
  return c;
}

std::optional<engines::CompareRequest> ask_compare_engines(QWidget* parent, const QString& item_name, int dimension) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Compare engines on " + item_name);
  auto* form = new QFormLayout(&dialog);
  form->addRow(
      new QLabel("Meshes the item with each ticked engine, with the same bounds. An engine that\n"
                 "cannot take the input or a bound says why in its row; the others still run.",
                 &dialog));
  std::vector<std::pair<std::string, QCheckBox*>> ticks;
  for (const std::string& name : engines::engine_names()) {
    const auto e = engines::make_engine(name);
    const engines::Capabilities c = e->capabilities();
    if (c.dimension != dimension) continue;
    auto* box = new QCheckBox(q(name), &dialog);
    box->setObjectName(q("engine_" + name));
    box->setChecked(true);
    box->setToolTip(q(e->description() + ".\n" + c.guarantees));
    form->addRow(box);
    ticks.emplace_back(name, box);
  }
  const bool solid = dimension == 3;
  auto* max_size = spin(&dialog, "max_volume", 0, 1e12, 0, 6, "off");
  form->addRow(solid ? "Maximum volume" : "Maximum area", max_size);
  auto* radius_edge = spin(&dialog, "radius_edge", 0, 100, 0, 2, "off");
  auto* min_angle = spin(&dialog, "min_dihedral", 0, solid ? 70 : 60, 0, 2, "off");
  if (solid)
    form->addRow("Radius-edge ratio", radius_edge);
  else
    radius_edge->hide();  // (no such bound in 2D; unplaced it would sit in the dialog's corner)
  form->addRow(solid ? "Minimum dihedral angle" : "Minimum angle", min_angle);
  if (!run_dialog(dialog, form)) return std::nullopt;
  engines::CompareRequest r;
  for (const auto& [name, box] : ticks)
    if (box->isChecked()) r.engines.push_back(name);
  if (r.engines.empty()) return std::nullopt;
  r.bounds.max_size = max_size->value();
  if (solid) {
    r.bounds.radius_edge = radius_edge->value() >= 1 ? radius_edge->value() : 0;
    r.bounds.min_dihedral = min_angle->value();
  } else {
    r.bounds.min_angle = min_angle->value();
  }
  return r;
}

QDialog* engine_table_window(QWidget* parent, const QString& title, const std::vector<engines::EngineRow>& rows,
                             std::function<void(int row)> select) {
  auto* window = new QDialog(parent);
  window->setAttribute(Qt::WA_DeleteOnClose);
  window->setWindowTitle(title);
  auto* layout = new QVBoxLayout(window);
  auto* table = new QTableWidget(static_cast<int>(rows.size()), 10, window);
  table->setObjectName("engine_table");
  // Dihedral angles of tetrahedra, angles of triangles.
  const bool triangles = std::any_of(rows.begin(), rows.end(),
                                     [](const engines::EngineRow& r) { return r.mesh && r.mesh->cell_dimension == 2; });
  const QString angle = triangles ? "angle" : "dihedral";
  table->setHorizontalHeaderLabels({"engine", "cells", "vertices", "min " + angle, "max " + angle, "min shape",
                                    "bad cells", "seconds", "peak memory", "note"});
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::SingleSelection);
  table->verticalHeader()->hide();
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const engines::EngineRow& row = rows[static_cast<std::size_t>(r)];
    auto set = [&](int column, const QString& text, bool number = true) {
      auto* cell = new QTableWidgetItem(text);
      if (number) cell->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table->setItem(r, column, cell);
    };
    set(0, q(row.engine), false);
    if (row.outcome != engines::EngineRow::Outcome::Meshed) {
      set(9, q(std::string(engines::outcome_name(row.outcome)) + ": " + row.why), false);
      table->item(r, 9)->setToolTip(q(row.why));
      continue;
    }
    set(1, QString::number(row.cells));
    set(2, QString::number(row.vertices));
    set(3, QString::number(row.min_angle, 'f', 2));
    set(4, QString::number(row.max_angle, 'f', 2));
    set(5, QString::number(row.min_shape, 'f', 4));
    QStringList bad;
    for (const ClassCount& c : row.classes)
      if (c.count) bad << QStringLiteral("%1 %2").arg(q(std::string(class_name(c.cell_class)))).arg(c.count);
    set(6, bad.isEmpty() ? "none" : bad.join(", "), false);
    set(7, QString::number(row.seconds, 'f', 3));
    set(8, row.peak_bytes ? QStringLiteral("%1 MB").arg(static_cast<double>(row.peak_bytes) / 1048576.0, 0, 'f', 1)
                          : QStringLiteral("in process"));
    QStringList notes;
    for (const std::string& w : row.report.warnings) notes << q(w);
    set(9, notes.join("; "), false);
    table->item(r, 0)->setToolTip(q(row.report.options));
  }
  table->resizeColumnsToContents();
  QObject::connect(table, &QTableWidget::cellClicked, window, [select](int row, int) { select(row); });
  layout->addWidget(
      new QLabel("Click a row to select its mesh (each is an item under the input; tick two and use "
                 "Compare to see them side by side).",
                 window));
  layout->addWidget(table);
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close, window);
  QObject::connect(close, &QDialogButtonBox::rejected, window, &QDialog::close);
  layout->addWidget(close);
  window->resize(std::min(1500, table->horizontalHeader()->length() + 60), 120 + 32 * static_cast<int>(rows.size()));
  return window;
}

std::optional<Transform> ask_placement(QWidget* parent, const QString& item_name, const Transform& current,
                                       const std::array<double, 3>& pivot) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Place " + item_name);
  auto* form = new QFormLayout(&dialog);
  form->addRow(new QLabel(QStringLiteral("<b>%1</b>: moves and turns the layer; the mesh itself is not changed.")
                              .arg(item_name.toHtmlEscaped()),
                          &dialog));
  const char* names[] = {"dx", "dy", "dz"};
  QDoubleSpinBox* shift[3];
  for (int k = 0; k < 3; ++k) {
    shift[k] = spin(&dialog, names[k], -1e12, 1e12, current.m[static_cast<std::size_t>(4 * k + 3)], 6);
    form->addRow(QStringLiteral("Translate %1").arg(QChar('x' + k)), shift[k]);
  }
  auto* angle = spin(&dialog, "angle", -360, 360, 0, 2);
  angle->setSuffix(" deg");
  form->addRow("Then rotate by", angle);
  auto* axis = new QComboBox(&dialog);
  axis->setObjectName("axis");
  axis->addItems({"z", "y", "x"});
  form->addRow(QStringLiteral("about the axis through the centre (%1, %2, %3)")
                   .arg(pivot[0], 0, 'g', 4)
                   .arg(pivot[1], 0, 'g', 4)
                   .arg(pivot[2], 0, 'g', 4),
               axis);
  auto* reset = new QCheckBox("Reset to the original placement first", &dialog);
  reset->setObjectName("reset");
  form->addRow(reset);
  if (!run_dialog(dialog, form)) return std::nullopt;
  // The current turn (or none after a reset) with the typed translation, then the new rotation
  // about the moved centre.
  Transform base = reset->isChecked() ? Transform{} : current;
  for (int k = 0; k < 3; ++k) base.m[static_cast<std::size_t>(4 * k + 3)] = shift[k]->value();
  if (angle->value() == 0) return base;
  const std::array<double, 3> ax = axis->currentText() == "z"   ? std::array<double, 3>{0, 0, 1}
                                   : axis->currentText() == "y" ? std::array<double, 3>{0, 1, 0}
                                                                : std::array<double, 3>{1, 0, 0};
  return Transform::rotation(angle->value(), ax, base.apply(pivot)) * base;
}

std::optional<Preferences> ask_preferences(QWidget* parent, const Preferences& current) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Preferences");
  auto* form = new QFormLayout(&dialog);
  auto* tolerance = spin(&dialog, "eyedropper_tolerance", 0, 100, current.eyedropper_tolerance);
  tolerance->setSuffix(" %");
  form->addRow("Eyedropper tolerance", tolerance);
  auto* hover = new QCheckBox("Describe the cell under the cursor", &dialog);
  hover->setChecked(current.hover_pick);
  form->addRow(hover);
  auto* confirm = new QCheckBox("Ask before quitting with results that were not exported", &dialog);
  confirm->setChecked(current.confirm_quit);
  form->addRow(confirm);
  if (!run_dialog(dialog, form)) return std::nullopt;
  return Preferences{tolerance->value(), hover->isChecked(), confirm->isChecked()};
}

QDialog* make_usage_window(QWidget* parent) {
  auto* window = new QDialog(parent, Qt::Window);
  window->setObjectName("usage_window");
  window->setWindowTitle("Adaptive Mesh Studio: usage");
  window->resize(660, 600);
  auto* layout = new QVBoxLayout(window);
  auto* browser = new QTextBrowser(window);
  browser->setHtml(
      "<h2>Adaptive Mesh Studio</h2>"
      "<h3>Viewing</h3><ul><li>Left drag: rotate; middle drag or Shift+left drag: pan; wheel or right drag: zoom.</li>"
      "<li>Click a cell: select it; its quality, class and angles appear in the status bar and its bars light up in "
      "the charts.</li>"
      "<li>View menu: reset the camera (Home), look along an axis, parallel projection (automatic for 2D), edges, "
      "wireframe, "
      "a clipping plane that keeps whole cells (so the inside of a tetrahedral mesh shows), colouring, side-by-side "
      "comparison of "
      "two selected items with one camera, and the docks (Document, Panels, Charts).</li>"
      "<li>Unchecking an item in the document hides it with everything made from it.</li></ul>"
      "<h3>Image meshing</h3><ol><li>File &gt; Open Image (or drop an image on the window).</li>"
      "<li>Move the threshold: the red pixels are the important vertices (pixels where a colour channel changes by "
      "more than the "
      "threshold, percent of 256). Thinning peels thick transitions symmetrically. One drag is one undo step.</li>"
      "<li>Ignore colours: Add..., or Pick in view and click the image. Transparent pixels are ignored by default.</li>"
      "<li>With live preview on, the remeshed result is drawn in blue shortly after each change. Create mesh adds it "
      "to the "
      "document.</li></ol>"
      "<h3>Quality</h3><ul><li>Choose the measure; the histogram, the angle histogram and the class chart follow the "
      "selected "
      "mesh.</li><li>Click a bar or drag across bars to highlight those cells; click a class bar to highlight the "
      "class (with the "
      "minimum degree). Highlight cells under a threshold, or classes of a minimum degree (e.g. slivers of 90 % and "
      "above).</li>"
      "<li>Go to worst cell (Ctrl+G) flies to it and marks it with a magenta ring and cross.</li></ul>"
      "<h3>Hull extraction</h3><ul><li>The Hull panel extracts the boundary, the region interfaces or both, reports "
      "faces, "
      "vertices, components, Euler characteristic and genus, closedness and the enclosed volume, and adds the hull to "
      "the document.</li></ul>"
      "<h3>Quality refinement</h3><ul><li>Mesh &gt; Refine Quality (Ctrl+Shift+R) opens the Refinement panel: choose "
      "the target "
      "(a measure below a threshold, or classes of a minimum degree), the boundary policy (keep, shape, free) and the "
      "strategy.</li>"
      "<li>Step runs one iteration, Run iterates and adds the best mesh under the input, Stop cancels and leaves the "
      "document as "
      "it was. The worst cell never gets worse.</li><li>The Refinement tab of the charts shows the history (click an "
      "iteration to "
      "see its mesh in place of the input) and the input and the best mesh overlaid.</li></ul>"
      "<h3>Collision previews</h3><ul><li>Select two meshes, Mesh &gt; Collision Preview (Ctrl+Shift+L): A is tested, "
      "B moves "
      "along the path set in the Collision panel or by dragging B in the view; the timeline and Play show every "
      "step.</li>"
      "<li>Create collision-free mesh adds A without its colliding cells; frames and CSV can be exported.</li></ul>"
      "<h3>Meshes</h3><ul><li>Mesh &gt; Remesh with Engine (TetGen or CGAL) adds its result under its input.</li>"
      "<li>Edit &gt; Place Item moves and turns a layer without changing its mesh.</li>"
      "<li>Long jobs run in the background with a progress bar; Cancel in the status bar stops them and leaves the "
      "document as it was.</li>"
      "<li>Everything that changes the document can be undone (Ctrl+Z).</li></ul>");
  layout->addWidget(browser);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, window);
  QObject::connect(buttons, &QDialogButtonBox::rejected, window, &QDialog::close);
  layout->addWidget(buttons);
  return window;
}

void show_about(QWidget* parent) {
  const QString text =
      QStringLiteral(
          "<h3>Adaptive Mesh Studio %1</h3><p>Image meshing, mesh quality, hull extraction, quality refinement, "
          "collision previews and remeshing.</p>"
          "<p>Qt %2<br>VTK %3<br>CGAL %4<br>TetGen %5<br>OpenImageIO %6</p><p>AGPL-3.0-or-later.</p>")
          .arg(q(engines::amesh_version()), qVersion(), vtkVersion::GetVTKVersion(), q(engines::cgal_version()),
               q(engines::tetgen_version()), q(io::image_library_version()));
  QMessageBox::about(parent, "About Adaptive Mesh Studio", text);
}

}  // namespace amesh::app
