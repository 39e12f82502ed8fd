// amesh-studio [FILES...]: the desktop application. Options for scripted use (the README's run
// command, the screenshots in docs/): --create-mesh meshes the first image with its parameters,
// --threshold, --vertices, --psnr, --panel, --chart, --sort-cells, --colour-by, --clip, --highlight-classes, --worst,
// --remesh, --hull,
// --size,
// --screenshot. Every step calls an operation or a QAction, as the menus do.
#include <QApplication>
#include <QCoreApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <string>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "app/main_window.h"
#include "core/io/output_file.h"
#include "core/engines/versions.h"

#include <QAction>
#include <QItemSelectionModel>
#include <QTabWidget>
#include <QTableView>
#include <QTreeView>

#include "core/classify.h"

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

void describe_options(QCommandLineParser& parser) {
  parser.setApplicationDescription("Adaptive Mesh Studio: image meshing, mesh quality, hull extraction and remeshing");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("files", "Meshes and images to open");
  parser.addOptions({
      {"create-mesh", "Mesh the first image with its parameters once it is open (no image: the first 3D image)."},
      {"threshold", "Threshold (percent) for the first image.", "percent"},
      {"thin", "Thinning iterations for the first image.", "k"},
      {"vertices", "Error-driven strategy with this vertex budget for the first image.", "n"},
      {"psnr", "Error-driven strategy with this PSNR target (dB) for the first image.", "dB"},
      {"mode", "fill or holes for the first image.", "mode"},
      {"panel", "Panel to show: image, quality, hull or volume.", "panel"},
      {"colour-by", "solid, quality, class, image or region.", "colouring"},
      {"clip", "Clipping plane AXIS:FRACTION, e.g. x:0.5.", "plane"},
      {"highlight-classes", "Highlight these classes (comma separated) in the selected mesh.", "classes"},
      {"min-degree", "Minimum degree (percent) for --highlight-classes.", "percent", "0"},
      {"worst", "Fly to the worst cell of the selected mesh."},
      {"select", "Select the item with this 1-based position in the document.", "n"},
      {"compare", "Compare the items at these 1-based positions side by side, e.g. 1,2.", "n,m"},
      {"view", "Look from +x, -x, +y, -y, +z or -z.", "axis"},
      {"chart", "Chart tab to show: quality, angles, classes, cells, refinement or rate-distortion.", "tab"},
      {"sort-cells", "Sort the Cells table by this column (cell, region, shape, ..., volume), :desc for descending.",
       "column"},
      {"size", "Window size WxH.", "size", "1600x1000"},
      {"remesh", "Remesh the selected mesh with this engine (radius-edge 2).", "engine"},
      {"hull", "Extract boundary, interfaces or both of the selected mesh.", "what"},
      {"screenshot", "Save a screenshot of the window to this PNG when done.", "png"},
      {"quit", "Quit after the screenshot."},
  });
}

// --help and --version need no display: answers them before the GUI application exists. Returns
// the exit code when one of them was asked for.
std::optional<int> answer_without_display(int& argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "--version" || a == "-v") {
      std::printf("amesh-studio %s\n", amesh::engines::amesh_version().c_str());
      return 0;
    }
    if (a == "--help" || a == "-h" || a == "--help-all") {
      QCoreApplication core(argc, argv);
      QCoreApplication::setApplicationName("amesh-studio");
      QCommandLineParser help;
      describe_options(help);
      std::printf("%s", help.helpText().toLocal8Bit().constData());
      return 0;
    }
  }
  return std::nullopt;
}

// The parsed command line as the steps read it. It refers to main's parser, which lives until the
// application ends.
struct Args {
  const QCommandLineParser* parser;
  bool option(const char* name) const { return parser->isSet(QString::fromLatin1(name)); }
  QString value(const char* name) const { return parser->value(QString::fromLatin1(name)); }
};

using Steps = std::vector<std::function<void()>>;

// Numbers for the first image: refused before the window opens when they are not numbers. False
// (with the message written) when one is refused.
bool numbers_valid(const Args& args) {
  for (const char* name : {"vertices", "psnr", "threshold"}) {
    bool ok = true;
    if (args.option(name)) {
      const double v = args.value(name).toDouble(&ok);
      ok = ok && v > 0 && (std::string(name) != "vertices" || v == std::floor(v));
      if (std::string(name) == "threshold") ok = ok || args.value(name).toDouble() == 0.0;
    }
    if (!ok) {
      std::fprintf(stderr, "amesh-studio: --%s needs a positive number%s, not '%s'\n", name,
                   std::string(name) == "vertices" ? " (whole)" : "", qPrintable(args.value(name)));
      return false;
    }
  }
  if (args.option("vertices") && args.option("psnr")) {
    std::fprintf(stderr, "amesh-studio: --vertices and --psnr exclude each other (a budget or a target)\n");
    return false;
  }
  return true;
}

MainWindow* open_window(const Args& args) {
  auto* window = new MainWindow;
  window->setAttribute(Qt::WA_DeleteOnClose);
  // Scripted runs do not stop to ask about unsaved results.
  if (args.option("quit")) window->set_confirm_quit(false);
  const QStringList wh = args.value("size").split('x');
  if (wh.size() == 2) window->resize(wh[0].toInt(), wh[1].toInt());
  window->show();
  return window;
}

// The files, the first image's parameters, --create-mesh.
void add_image_steps(Steps& steps, MainWindow* window, const Args& args) {
  for (const QString& file : args.parser->positionalArguments())
    steps.push_back([window, file] { window->operations()->open_file(file); });
  auto first_image = [window]() -> amesh::app::ItemId {
    for (const auto& item : window->document()->items())
      if (item.kind == amesh::app::ItemKind::Image) return item.id;
    return 0;
  };
  if (args.option("threshold") || args.option("thin") || args.option("mode") || args.option("vertices") ||
      args.option("psnr")) {
    steps.push_back([=] {
      const auto id = first_image();
      const auto* item = window->document()->find(id);
      if (!item) return;
      auto p = item->params;
      if (args.option("threshold")) p.threshold_percent = args.value("threshold").toDouble();
      if (args.option("thin")) p.thinning_iterations = args.value("thin").toInt();
      if (args.option("vertices") || args.option("psnr")) {
        p.strategy = amesh::image::Strategy::Error;
        p.vertices = args.option("vertices") ? args.value("vertices").toULongLong() : 0;
        p.psnr_db = args.option("psnr") && !args.option("vertices") ? args.value("psnr").toDouble() : 0.0;
      }
      if (args.option("mode")) p.remesh.mode = amesh::image::parse_fill_mode(args.value("mode").toStdString());
      window->select_item(id);
      window->operations()->set_image_params(id, p);
    });
  }
  // The first image's mesh, or with no image the first 3D image's (with the Volume panel's settings).
  if (args.option("create-mesh")) {
    steps.push_back([=] {
      if (const auto image = first_image()) {
        window->operations()->create_image_mesh(image);
        return;
      }
      for (const auto& item : window->document()->items())
        if (item.kind == amesh::app::ItemKind::Volume) {
          window->select_item(item.id);
          window->volume_panel()->create_mesh();
          return;
        }
    });
  }
}

// --select, --remesh, --hull.
void add_item_steps(Steps& steps, MainWindow* window, const Args& args) {
  if (args.option("select")) {
    steps.push_back([=] {
      const int n = args.value("select").toInt();
      const auto& items = window->document()->items();
      if (n >= 1 && n <= static_cast<int>(items.size())) window->select_item(items[static_cast<std::size_t>(n - 1)].id);
    });
  }
  if (args.option("remesh")) {
    steps.push_back([=] {
      amesh::engines::MeshRequest request;
      request.radius_edge = 2.0;
      window->operations()->remesh(window->selected_item(), args.value("remesh").toStdString(), request);
    });
  }
  if (args.option("hull")) {
    steps.push_back([=] {
      const QString v = args.value("hull");
      const auto s = v == "interfaces" ? amesh::app::HullSelection::Interfaces
                     : v == "both"     ? amesh::app::HullSelection::Both
                                       : amesh::app::HullSelection::Boundary;
      window->show_panel(amesh::app::Panel::Hull);
      window->hull_panel()->set_selection(s);
      window->operations()->extract_hull(window->selected_item(), s);
    });
  }
}

// --colour-by, --clip, --highlight-classes.
void add_colour_steps(Steps& steps, MainWindow* window, const Args& args) {
  if (args.option("colour-by")) {
    steps.push_back([=] {
      // Every item (and those made later) in this colouring.
      const QString c = args.value("colour-by");
      const auto colouring = c == "quality"  ? amesh::views::Colouring::Quality
                             : c == "class"  ? amesh::views::Colouring::Class
                             : c == "image"  ? amesh::views::Colouring::ImageColour
                             : c == "region" ? amesh::views::Colouring::Region
                                             : amesh::views::Colouring::Solid;
      window->scene()->set_colouring(colouring);
      window->display_bar()->refresh();
    });
  }
  if (args.option("clip")) {
    steps.push_back([=] {
      const QStringList parts = args.value("clip").split(':');
      const int axis = parts.value(0) == "y" ? 1 : parts.value(0) == "z" ? 2 : 0;
      const double fraction = parts.size() > 1 ? parts[1].toDouble() : 0.5;
      window->action("clip")->setChecked(true);
      window->scene()->set_clip(true, axis, fraction);
    });
  }
  if (args.option("highlight-classes")) {
    steps.push_back([=] {
      std::vector<amesh::CellClass> wanted;
      for (const QString& name : args.value("highlight-classes").split(',')) {
        try {
          wanted.push_back(amesh::parse_cell_class(name.trimmed().toStdString()));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "amesh-studio: %s\n", e.what());
        }
      }
      window->quality_panel()->highlight_classes(wanted, args.value("min-degree").toDouble());
    });
  }
}

// --compare, --view, --worst, --panel.
void add_view_steps(Steps& steps, MainWindow* window, const Args& args) {
  if (args.option("compare")) {
    steps.push_back([=] {
      const QStringList parts = args.value("compare").split(',');
      const auto& items = window->document()->items();
      auto* selection = window->tree()->selectionModel();
      selection->clearSelection();
      for (const QString& part : parts) {
        const int n = part.toInt();
        if (n >= 1 && n <= static_cast<int>(items.size()))
          selection->select(window->document()->index_of(items[static_cast<std::size_t>(n - 1)].id),
                            QItemSelectionModel::Select | QItemSelectionModel::Rows);
      }
      window->action("compare")->trigger();
    });
  }
  if (args.option("view")) {
    steps.push_back([=] {
      const QString v = args.value("view");
      const QChar axis = v.back();
      window->scene()->view_along(axis == 'y' ? 1 : axis == 'z' ? 2 : 0, v.startsWith('-') ? -1 : 1);
    });
  }
  if (args.option("sort-cells")) {
    steps.push_back([=] {
      const QStringList parts = args.value("sort-cells").split(':');
      amesh::app::CellTableModel* model = window->cell_table()->model();
      for (int c = 0; c < amesh::app::CellTableModel::ColumnCount; ++c)
        if (model->column_name(c).compare(parts.front(), Qt::CaseInsensitive) == 0)
          window->cell_table()->view()->sortByColumn(
              c, parts.value(1) == "desc" ? Qt::DescendingOrder : Qt::AscendingOrder);
    });
  }
  if (args.option("worst")) steps.push_back([=] { window->action("worst")->trigger(); });
  if (args.option("chart")) {
    steps.push_back([=] {
      for (int k = 0; k < window->charts()->count(); ++k)
        if (window->charts()->tabText(k).compare(args.value("chart"), Qt::CaseInsensitive) == 0)
          window->charts()->setCurrentIndex(k);
    });
  }
  if (args.option("panel")) {
    steps.push_back([=] {
      const QString p = args.value("panel");
      window->show_panel(p == "quality"  ? amesh::app::Panel::Quality
                         : p == "hull"   ? amesh::app::Panel::Hull
                         : p == "volume" ? amesh::app::Panel::Volume
                                         : amesh::app::Panel::Image);
    });
  }
}

// --screenshot (and --quit after it).
void add_screenshot_step(Steps& steps, MainWindow* window, const Args& args) {
  if (args.option("screenshot")) {
    const QString path = QFileInfo(args.value("screenshot")).absoluteFilePath();
    const bool and_quit = args.option("quit");
    steps.push_back([=] {
      QTimer::singleShot(400, window, [=] {
        try {
          window->save_screenshot(path);
          std::printf("amesh-studio: screenshot saved to %s\n", path.toLocal8Bit().constData());
        } catch (const amesh::Error& e) {
          std::fprintf(stderr, "amesh-studio: %s\n", e.what());
        }
        std::fflush(stdout);
        if (!window->last_error().isEmpty())
          std::fprintf(stderr, "amesh-studio: %s\n", window->last_error().toLocal8Bit().constData());
        if (and_quit) window->close();
      });
    });
  }
}

// What the options ask for, in the order the steps run.
Steps scripted_steps(MainWindow* window, const Args& args) {
  Steps steps;
  add_image_steps(steps, window, args);
  add_item_steps(steps, window, args);
  add_colour_steps(steps, window, args);
  add_view_steps(steps, window, args);
  add_screenshot_step(steps, window, args);
  return steps;
}

// Runs the steps once the event loop runs, then the application until its last window closes.
int run(MainWindow* window, Steps steps) {
  auto* script = new Script(window, steps);
  script->setParent(window);
  QTimer::singleShot(0, window, [script] { script->run_next(); });
  return QApplication::exec();
}

}  // namespace

int main(int argc, char** argv) {
  amesh::io::clean_up_on_signals();  // (an interrupted export leaves no partial file)
  if (const std::optional<int> code = answer_without_display(argc, argv)) return *code;
  amesh::views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudio");
  QApplication::setApplicationName("amesh-studio");
  QApplication::setApplicationVersion(QString::fromStdString(amesh::engines::amesh_version()));

  QCommandLineParser parser;
  describe_options(parser);
  parser.process(app);
  const Args args{&parser};
  if (!numbers_valid(args)) return 1;
  MainWindow* window = open_window(args);
  return run(window, scripted_steps(window, args));
}
