// MainWindow's dialog glue: what the menus ask the user before they call an operation (file
// names, export formats, remesh bounds, placement), the chart and screenshot exports, and drag
// and drop.
#include <QApplication>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMimeData>
#include <QPainter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QTreeView>

#include "views/save_file.h"
#include "app/main_window.h"
#include "core/errors.h"
#include "core/io/image_io.h"

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }
QString filter_of(const io::FormatInfo& f) { return QStringLiteral("%1 (*%2)").arg(q(f.description), q(f.extension)); }

}  // namespace

void MainWindow::open_dialog(bool images) {
  QStringList patterns;
  if (images) {
    for (const std::string& e : io::image_extensions()) patterns << "*" + q(e);
  } else {
    for (const auto& f : io::mesh_formats()) patterns << "*" + q(f.extension);
    patterns << "*.ele"
             << "*.face";
    patterns.removeDuplicates();
  }
  // 3D images open from the mesh dialog too (the Volume Meshing panel meshes them).
  const QString volumes = "3D images (*.inr *.inr.gz *.nii *.nii.gz *.mha *.mhd *.nrrd *.nhdr)";
  const QString filter = (images ? "Images (" : "Meshes (") + patterns.join(' ') + ");;" +
                         (images ? QString() : volumes + ";;") + "All files (*)";
  // Every file chosen is opened, in order.
  const QStringList paths =
      QFileDialog::getOpenFileNames(this, images ? "Open images" : "Open meshes", recent_->last_dir(), filter);
  ops_->open_files(paths);
}

void MainWindow::export_dialog() {
  const Item* item = doc_.find(selected_item());
  if (!item || !item->mesh) return;  // the action is disabled then
  const ItemId id = item->id;
  QStringList filters;
  for (const auto& f : io::mesh_formats()) filters << filter_of(f);
  QString selected = filters.front();
  const QString path =
      QFileDialog::getSaveFileName(this, "Export mesh", recent_->last_dir() + "/" + file_name_for(item->name) + ".vtu",
                                   filters.join(";;"), &selected);
  if (path.isEmpty()) return;
  std::optional<io::MeshFormat> format;
  for (const auto& f : io::mesh_formats())
    if (selected == filter_of(f)) format = f.format;
  try {
    const ExportTarget target = export_target(path, format);
    // The quality and class of every cell travel with the mesh where the format holds attributes.
    std::vector<Attribute> extra;
    if (const QualitySummary* s = quality_panel_->item() == id ? quality_panel_->summary() : nullptr)
      extra.push_back(
          {std::string("quality_") + std::string(measure_name(s->measure)), 1, cell_quality(*item->mesh, s->measure)});
    ops_->export_mesh(id, target, extra);
    recent_->set_folder_of(target.path);  // (Open Recent keeps what the user opened)
    statusBar()->showMessage(
        QStringLiteral("Exported %1 as %2").arg(target.path, q(io::format_info(target.format).description)), 8000);
  } catch (const std::exception& e) {
    show_error("Export mesh", QString::fromUtf8(e.what()));
  }
}

void MainWindow::export_chart(const QString& kind) {
  auto* chart = qobject_cast<views::BarChart*>(charts_->currentWidget());
  if (!chart || chart->categories().isEmpty()) {
    show_error("Export chart", "The chart is empty: select a mesh first.");
    return;
  }
  const QString filter = kind == "png"   ? "PNG image (*.png)"
                         : kind == "svg" ? "SVG drawing (*.svg)"
                                         : "CSV table (*.csv)";
  QString path = QFileDialog::getSaveFileName(this, "Export chart", recent_->last_dir() + "/chart." + kind, filter);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += "." + kind;
  try {
    if (kind == "png") {
      chart->save_png(path);
    } else if (kind == "svg") {
      chart->save_svg(path);
    } else {
      chart->save_csv(path);
    }
  } catch (const Error& e) {
    show_error("Export chart", QString::fromStdString(e.what()));
  }
}

void MainWindow::save_screenshot(const QString& path) {
  QApplication::processEvents();
  // The window, with the viewport's OpenGL framebuffer drawn in (QWidget::grab does not always
  // include it).
  QPixmap shot = grab();
  // (Opaque: where translucent layers leave the framebuffer's alpha below 1, the screen shows its
  // stored colours as they are; drawn with their alpha over the grab they came out lighter.)
  QImage gl = viewport_->snapshot().convertToFormat(QImage::Format_ARGB32_Premultiplied);
  gl.reinterpretAsFormat(QImage::Format_RGB32);  // (the stored colours as they are, alpha ignored)
  QPainter painter(&shot);
  painter.drawImage(QRect(viewport_->mapTo(this, QPoint(0, 0)), viewport_->size()), gl);
  painter.end();
  views::save_png(path, shot.toImage());
}

void MainWindow::remesh_dialog() {
  const Item* item = doc_.find(selected_item());
  if (!item || !item->mesh) return;
  const ItemId id = item->id;
  const int dimension = item->mesh->dimension == 2 ? 2 : 3;
  if (auto choice = ask_remesh(this, item->name, dimension)) ops_->remesh(id, choice->engine, choice->request);
}

void MainWindow::compare_engines_dialog() {
  const Item* item = doc_.find(selected_item());
  if (!item || !item->mesh) return;
  const ItemId id = item->id;
  const int dimension = item->mesh->dimension == 2 ? 2 : 3;
  if (auto request = ask_compare_engines(this, item->name, dimension)) ops_->compare_engines(id, *request);
}

void MainWindow::place_dialog() {
  const Item* item = doc_.find(selected_item());
  if (!item) return;
  std::array<double, 3> pivot{0, 0, 0};
  if (views::MeshLayer* layer = scene_->mesh_layer(item->id)) {
    const auto b = layer->bounds();
    pivot = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  } else if (item->image) {
    pivot = {item->image->width / 2.0, item->image->height / 2.0, 0};
  }
  const ItemId id = item->id;
  if (auto t = ask_placement(this, item->name, item->transform, pivot)) ops_->set_transform(id, *t);
}

void MainWindow::export_cell_table() {
  const Item* item = doc_.find(cell_table_->item());
  if (!item) {
    show_error("Export cell table", "The cell table is empty: select a mesh with triangles or tetrahedra first.");
    return;
  }
  QString path = QFileDialog::getSaveFileName(this, "Export cell table",
                                              recent_->last_dir() + "/" + file_name_for(item->name) + "-cells.csv",
                                              "CSV table (*.csv)");
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += ".csv";
  try {
    cell_table_->export_csv(path);
    statusBar()->showMessage(QStringLiteral("Exported %1 rows to %2").arg(cell_table_->model()->rowCount()).arg(path));
  } catch (const Error& e) {
    show_error("Export cell table", QString::fromStdString(e.what()));
  }
}

void MainWindow::compare_selected() {
  std::vector<ItemId> meshes;
  for (ItemId id : selected_items())
    if (const Item* item = doc_.find(id); item && item->mesh) meshes.push_back(id);
  if (meshes.size() != 2) {
    show_error("Compare", "Select exactly two mesh items (Ctrl+click in the document).");
    return;
  }
  scene_->compare(meshes[0], meshes[1]);
  quality_panel_->set_item(meshes[0]);
  quality_panel_->set_compare(meshes[1]);
  update_actions();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  // One job at a time: open the files one after another.
  auto queue = std::make_shared<QStringList>(paths);
  auto next = std::make_shared<std::function<void()>>();
  *next = [this, queue, next] {
    if (queue->isEmpty()) return;
    ops_->open_file(queue->takeFirst());
    auto* c = new QMetaObject::Connection;
    *c = connect(jobs_, &JobRunner::idle, this, [this, c, next] {
      disconnect(*c);
      delete c;
      QTimer::singleShot(0, this, [next] { (*next)(); });
    });
  };
  (*next)();
  event->acceptProposedAction();
}

}  // namespace amesh::app
