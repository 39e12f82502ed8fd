// amesh-studio [FILES...]: the desktop application. Options for scripted use (the README's run
// command, the screenshots in docs/): --create-mesh meshes the first image with its parameters,
// --threshold, --panel, --colour-by, --clip, --highlight-classes, --worst, --remesh, --size, --screenshot.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QTimer>

#include <cstdio>
#include <functional>
#include <memory>

#include "app/main_window.h"
#include "core/engines/versions.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QTabWidget>
#include <QTreeView>
#include <QItemSelectionModel>

using amesh::app::MainWindow;

namespace {

// Runs the steps one after another, each after the job of the previous one has finished.
class Script : public QObject {
 public:
  Script(MainWindow* window, std::vector<std::function<void()>> steps) : window_(window), steps_(std::move(steps)) {}
  void run_next() {
    if (next_ >= steps_.size()) return;
    auto step = steps_[next_++];
    step();
    // Let the step's job (if any) start, then wait for the job runner to become idle.
    QTimer::singleShot(50, this, [this] { wait_idle(); });
  }

 private:
  void wait_idle() {
    if (window_->jobs()->busy()) {
      QTimer::singleShot(50, this, [this] { wait_idle(); });
      return;
    }
    QTimer::singleShot(150, this, [this] { run_next(); });
  }
  MainWindow* window_;
  std::vector<std::function<void()>> steps_;
  std::size_t next_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  amesh::views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudio");
  QApplication::setApplicationName("amesh-studio");
  QApplication::setApplicationVersion(QString::fromStdString(amesh::engines::amesh_version()));

  QCommandLineParser parser;
  parser.setApplicationDescription("Adaptive Mesh Studio: image meshing, mesh quality, hull extraction and remeshing");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("files", "Meshes and images to open");
  QCommandLineOption create(QStringLiteral("create-mesh"), "Mesh the first image with its parameters once it is open.");
  QCommandLineOption threshold(QStringLiteral("threshold"), "Threshold (percent) for the first image.", "percent");
  QCommandLineOption thinning(QStringLiteral("thin"), "Thinning iterations for the first image.", "k");
  QCommandLineOption mode(QStringLiteral("mode"), "fill or holes for the first image.", "mode");
  QCommandLineOption panel(QStringLiteral("panel"), "Panel to show: image or quality.", "panel");
  QCommandLineOption colour(QStringLiteral("colour-by"), "solid, quality, class, image or region.", "colouring");
  QCommandLineOption clip(QStringLiteral("clip"), "Clipping plane AXIS:FRACTION, e.g. x:0.5.", "plane");
  QCommandLineOption classes(QStringLiteral("highlight-classes"), "Highlight these classes (comma separated) in the last mesh.", "classes");
  QCommandLineOption degree(QStringLiteral("min-degree"), "Minimum degree (percent) for --highlight-classes.", "percent", "0");
  QCommandLineOption worst(QStringLiteral("worst"), "Fly to the worst cell of the selected mesh.");
  QCommandLineOption select(QStringLiteral("select"), "Select the item with this 1-based position in the document.", "n");
  QCommandLineOption compare(QStringLiteral("compare"), "Compare the items at these 1-based positions side by side, e.g. 1,2.", "n,m");
  QCommandLineOption view(QStringLiteral("view"), "Look from +x, -x, +y, -y, +z or -z.", "axis");
  QCommandLineOption size(QStringLiteral("size"), "Window size WxH.", "size", "1600x1000");
  QCommandLineOption remesh(QStringLiteral("remesh"), "Remesh the selected mesh with this engine (radius-edge 2).", "engine");
  QCommandLineOption screenshot(QStringLiteral("screenshot"), "Save a screenshot of the window to this PNG when done.", "png");
  QCommandLineOption quit(QStringLiteral("quit"), "Quit after the screenshot.");
  for (const auto& o : {create, threshold, thinning, mode, panel, colour, clip, classes, degree, worst, select, compare, view, size, remesh, screenshot, quit}) parser.addOption(o);
  parser.process(app);

  auto* window = new MainWindow;
  window->setAttribute(Qt::WA_DeleteOnClose);
  const QStringList wh = parser.value(size).split('x');
  if (wh.size() == 2) window->resize(wh[0].toInt(), wh[1].toInt());
  window->show();

  std::vector<std::function<void()>> steps;
  for (const QString& file : parser.positionalArguments()) steps.push_back([window, file] { window->open_file(file); });
  auto first_image = [window]() -> amesh::app::ItemId {
    for (const auto& item : window->document()->items())
      if (item.kind == amesh::app::ItemKind::Image) return item.id;
    return 0;
  };
  if (parser.isSet(threshold) || parser.isSet(thinning) || parser.isSet(mode)) {
    steps.push_back([=, &parser] {
      const auto id = first_image();
      const auto* item = window->document()->find(id);
      if (!item) return;
      auto p = item->params;
      if (parser.isSet(threshold)) p.threshold_percent = parser.value(threshold).toDouble();
      if (parser.isSet(thinning)) p.thinning_iterations = parser.value(thinning).toInt();
      if (parser.isSet(mode)) p.remesh.mode = amesh::image::parse_fill_mode(parser.value(mode).toStdString());
      window->select_item(id);
      window->document()->set_params(id, p);
    });
  }
  if (parser.isSet(create)) {
    steps.push_back([=] {
      window->select_item(first_image());
      window->image_panel()->create_button()->click();
    });
  }
  if (parser.isSet(select)) {
    steps.push_back([=, &parser] {
      const int n = parser.value(select).toInt();
      const auto& items = window->document()->items();
      if (n >= 1 && n <= static_cast<int>(items.size())) window->select_item(items[static_cast<std::size_t>(n - 1)].id);
    });
  }
  if (parser.isSet(remesh)) {
    steps.push_back([=, &parser] {
      const QModelIndexList rows = window->tree()->selectionModel()->selectedRows();
      if (rows.isEmpty()) return;
      amesh::engines::MeshRequest request;
      request.radius_edge = 2.0;
      window->remesh(window->document()->id_of(rows.front()), parser.value(remesh).toStdString(), request);
    });
  }
  if (parser.isSet(colour)) {
    steps.push_back([=, &parser] {
      const QString c = parser.value(colour);
      const QString name = c == "image" ? "colour_image" : "colour_" + c;
      if (QAction* a = window->action(name)) a->trigger();
    });
  }
  if (parser.isSet(clip)) {
    steps.push_back([=, &parser] {
      const QStringList parts = parser.value(clip).split(':');
      const int axis = parts.value(0) == "y" ? 1 : parts.value(0) == "z" ? 2 : 0;
      const double fraction = parts.size() > 1 ? parts[1].toDouble() : 0.5;
      window->action("clip")->setChecked(true);
      window->scene()->set_clip(true, axis, fraction);
    });
  }
  if (parser.isSet(classes)) {
    steps.push_back([=, &parser] {
      const QStringList wanted = parser.value(classes).split(',');
      for (QCheckBox* check : window->quality_panel()->class_checks()) check->setChecked(wanted.contains(check->text()));
      window->quality_panel()->min_degree_spin()->setValue(parser.value(degree).toDouble());
      for (QPushButton* b : window->quality_panel()->findChildren<QPushButton*>())
        if (b->text() == "Highlight classes") b->click();
    });
  }
  if (parser.isSet(compare)) {
    steps.push_back([=, &parser] {
      const QStringList parts = parser.value(compare).split(',');
      const auto& items = window->document()->items();
      auto* selection = window->tree()->selectionModel();
      selection->clearSelection();
      for (const QString& part : parts) {
        const int n = part.toInt();
        if (n >= 1 && n <= static_cast<int>(items.size()))
          selection->select(window->document()->index_of(items[static_cast<std::size_t>(n - 1)].id), QItemSelectionModel::Select | QItemSelectionModel::Rows);
      }
      window->action("compare")->trigger();
    });
  }
  if (parser.isSet(view)) {
    steps.push_back([=, &parser] {
      const QString v = parser.value(view);
      const int sign = v.startsWith('-') ? -1 : 1;
      const QChar axis = v.back();
      window->scene()->view_along(axis == 'y' ? 1 : axis == 'z' ? 2 : 0, sign);
    });
  }
  if (parser.isSet(worst)) steps.push_back([=] { window->quality_panel()->go_to_worst(); });
  if (parser.isSet(panel)) {
    steps.push_back([=, &parser] {
      auto* tabs = window->findChild<QTabWidget*>();
      if (tabs) tabs->setCurrentIndex(parser.value(panel) == "quality" ? 1 : 0);
    });
  }
  if (parser.isSet(screenshot)) {
    const QString path = QFileInfo(parser.value(screenshot)).absoluteFilePath();
    const bool and_quit = parser.isSet(quit);
    steps.push_back([=] {
      QTimer::singleShot(400, window, [=] {
        if (window->save_screenshot(path)) {
          std::printf("amesh-studio: screenshot saved to %s\n", path.toLocal8Bit().constData());
        } else {
          std::fprintf(stderr, "amesh-studio: cannot write %s\n", path.toLocal8Bit().constData());
        }
        std::fflush(stdout);
        if (!window->last_error().isEmpty()) std::fprintf(stderr, "amesh-studio: %s\n", window->last_error().toLocal8Bit().constData());
        if (and_quit) window->close();
      });
    });
  }
  auto* script = new Script(window, steps);
  script->setParent(window);
  QTimer::singleShot(0, window, [script] { script->run_next(); });
  return QApplication::exec();
}
