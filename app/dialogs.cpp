#include "app/dialogs.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMessageBox>
#include <QSettings>
#include <QTextBrowser>
#include <QVBoxLayout>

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

std::optional<RemeshChoice> ask_remesh(QWidget* parent, const QString& item_name) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Remesh " + item_name);
  auto* form = new QFormLayout(&dialog);
  auto* engine = new QComboBox(&dialog);
  engine->setObjectName("engine");
  for (const std::string& name : engines::engine_names())
    if (engines::make_engine(name)->capabilities().dimension == 3) engine->addItem(q(name));
  form->addRow("Engine", engine);
  auto* radius_edge = spin(&dialog, "radius_edge", 0, 100, 2.0, 2, "off");
  form->addRow("Radius-edge ratio", radius_edge);
  auto* max_volume = spin(&dialog, "max_volume", 0, 1e12, 0, 6, "off");
  form->addRow("Maximum volume", max_volume);
  auto* min_dihedral = spin(&dialog, "min_dihedral", 0, 70, 0, 2, "off");
  form->addRow("Minimum dihedral angle", min_dihedral);
  auto* split = new QCheckBox("Steiner points on the boundary allowed", &dialog);
  split->setObjectName("split_boundary");
  split->setChecked(true);
  form->addRow(split);
  // The last choice is the starting point.
  QSettings settings;
  engine->setCurrentText(settings.value("remesh/engine", engine->currentText()).toString());
  radius_edge->setValue(settings.value("remesh/radius_edge", radius_edge->value()).toDouble());
  max_volume->setValue(settings.value("remesh/max_volume", 0.0).toDouble());
  min_dihedral->setValue(settings.value("remesh/min_dihedral", 0.0).toDouble());
  split->setChecked(settings.value("remesh/split_boundary", true).toBool());
  if (!run_dialog(dialog, form)) return std::nullopt;
  settings.setValue("remesh/engine", engine->currentText());
  settings.setValue("remesh/radius_edge", radius_edge->value());
  settings.setValue("remesh/max_volume", max_volume->value());
  settings.setValue("remesh/min_dihedral", min_dihedral->value());
  settings.setValue("remesh/split_boundary", split->isChecked());
  RemeshChoice c;
  c.engine = engine->currentText().toStdString();
  c.request.radius_edge = radius_edge->value();
  c.request.max_size = max_volume->value();
  c.request.min_dihedral = min_dihedral->value();
  c.request.split_boundary = split->isChecked();
  return c;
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
