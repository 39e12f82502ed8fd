// Studio benchmarks under Xvfb, driving the real window:
//
//   bench_studio slider IMAGE   the threshold slider of the Image Meshing panel, moved with mouse
//                               events on the slider: value change -> redrawn overlay (single
//                               moves), and a fast 20-step drag -> settled after release, with
//                               what a frame costs when nothing changes.
//   bench_studio open MESH [PVPYTHON]
//                               start to first picture of a mesh (read, evaluate, actors,
//                               histogram), then a histogram-bar click to its highlighted cells on
//                               screen; side by side with ParaView (pvpython: read the same file,
//                               MeshQuality shape, render, 20-bin histogram), each a fresh process
//                               timed from its launch by this program.
//   bench_studio open-child MESH   (internal) the studio's half of `open`.
//   bench_studio table MESH     the Cells table on MESH: building it for the selected item,
//                               sorting by shape, filtering shape <= 0.3, all rows selected ->
//                               highlighted cells on screen, a jump to the last row, the CSV.
//   bench_studio volume VOLUME  the Volume panel with the thesis method: 20 moves of the slice
//                               slider and 10 of the threshold, each from the value change to the
//                               next frame (the important voxels of the slice computed and drawn).
//   bench_studio collide A B    the Collision panel: a 60-step path, each step from show_step()
//                               to its frame on screen (ghosts, then removed cells hidden).
#include <QApplication>
#include <QCheckBox>
#include <QFile>
#include <QChart>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMouseEvent>
#include <QProcess>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTableView>
#include <QTreeView>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <vector>

#include "app/main_window.h"
#include "app/volume_panel.h"
#include "views/layers.h"

using amesh::app::MainWindow;

namespace {

double now_ms(const QElapsedTimer& t) { return static_cast<double>(t.nsecsElapsed()) * 1e-6; }

// Runs the event loop until `done()` holds (checked after every frame and every 5 ms).
bool wait_for(const std::function<bool()>& done, int timeout_ms = 30000) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_ms) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

QPoint handle_centre(QSlider* s) {
  QStyleOptionSlider o;
  o.initFrom(s);
  o.orientation = s->orientation();
  o.minimum = s->minimum();
  o.maximum = s->maximum();
  o.sliderPosition = s->value();
  o.sliderValue = s->value();
  return s->style()->subControlRect(QStyle::CC_Slider, &o, QStyle::SC_SliderHandle, s).center();
}

// Pixels per slider step.
double pixels_per_step(QSlider* s) {
  QStyleOptionSlider o;
  o.initFrom(s);
  o.orientation = s->orientation();
  const QRect groove = s->style()->subControlRect(QStyle::CC_Slider, &o, QStyle::SC_SliderGroove, s);
  const QRect handle = s->style()->subControlRect(QStyle::CC_Slider, &o, QStyle::SC_SliderHandle, s);
  return double(groove.width() - handle.width()) / double(s->maximum() - s->minimum());
}

void mouse(QWidget* w, QEvent::Type type, const QPoint& p, bool post) {
  const Qt::MouseButton button = type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton;
  const Qt::MouseButtons buttons = type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::LeftButton;
  auto* e = new QMouseEvent(type, p, w->mapToGlobal(p), button, buttons, Qt::NoModifier);
  if (post) {
    QCoreApplication::postEvent(w, e);
  } else {
    QApplication::sendEvent(w, e);
    delete e;
  }
}

struct Stats {
  double median, p90, max;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)], v.back()};
}

// The median time of `n` frames of the viewport with nothing changed (`frames` counts them).
double median_frame(MainWindow& w, const int& frames, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) {
    const int before = frames;
    QElapsedTimer f;
    f.start();
    w.viewport()->update();
    wait_for([&] { return frames > before; });
    v.push_back(now_ms(f));
  }
  return stats(v).median;
}

// The window as the benchmarks use it: 1600 x 1000, no question on closing, `frames` counting
// the frames drawn.
void show_counting_frames(MainWindow& w, int& frames) {
  w.set_confirm_quit(false);
  w.resize(1600, 1000);
  w.show();
  QObject::connect(w.viewport(), &amesh::views::VtkViewport::rendered, [&frames] { ++frames; });
}

int slider_bench(const QString& image) {
  MainWindow w;
  int frames = 0;
  show_counting_frames(w, frames);
  auto frame_alone = [&] { return median_frame(w, frames, 10); };
  wait_for([&] { return frames > 0; });
  const double empty_frame = frame_alone();
  w.operations()->open_file(image);
  if (!wait_for([&] { return !w.jobs()->busy() && w.document()->size() == 1; })) return 1;
  auto* panel = w.image_panel();
  panel->live_preview()->setChecked(false);  // the overlay alone (the preview runs on its own thread anyway)
  QSlider* slider = panel->threshold_slider();
  slider->setValue(8);  // 4 %
  auto overlay_shows = [&](double threshold) {
    return !panel->overlay_pending() && panel->overlay_threshold() == threshold;
  };
  wait_for([&] { return overlay_shows(4.0); });
  QApplication::processEvents();
  const double step_px = pixels_per_step(slider);

  // Single moves: press the handle, move one step, release; time to the frame with that overlay.
  std::vector<double> single, counts;
  QElapsedTimer t;
  for (int k = 0; k < 30; ++k) {
    const int target = slider->value() + (k % 2 == 0 ? 3 : -2);
    const QPoint a = handle_centre(slider);
    const QPoint b = a + QPoint(static_cast<int>(std::lround((target - slider->value()) * step_px)), 0);
    mouse(slider, QEvent::MouseButtonPress, a, false);
    t.start();
    mouse(slider, QEvent::MouseMove, b, false);
    const double threshold = slider->value() / 2.0;
    const int before = frames;
    wait_for([&] { return overlay_shows(threshold) && frames > before; });
    single.push_back(now_ms(t));
    counts.push_back(static_cast<double>(panel->thinned_count()));
    mouse(slider, QEvent::MouseButtonRelease, b, false);
    wait_for([&] { return !panel->overlay_pending(); });
  }
  // What a frame costs alone (nothing changed), empty and with the image, and the overlay
  // computation of the last move.
  std::printf(
      "a frame alone: %.1f ms empty, %.1f ms with the image and overlay; overlay computation (mask and dots) of the "
      "last move %.1f ms\n",
      empty_frame, frame_alone(), panel->last_overlay_ms());
  // Fast drags: 20 moves queued at once (as a fast mouse delivers them), then the release; time
  // from the release being handled to the frame showing the final value, nothing left queued.
  std::vector<double> settle, drag_frames;
  for (int k = 0; k < 10; ++k) {
    slider->setValue(8);
    wait_for([&] { return overlay_shows(4.0); });
    QApplication::processEvents();
    const QPoint a = handle_centre(slider);
    mouse(slider, QEvent::MouseButtonPress, a, false);
    QPoint p = a;
    for (int i = 1; i <= 20; ++i) {
      p = a + QPoint(static_cast<int>(std::lround(i * 2 * step_px)), 0);
      mouse(slider, QEvent::MouseMove, p, true);
    }
    mouse(slider, QEvent::MouseButtonRelease, p, true);
    QElapsedTimer released;
    bool seen_release = false;
    struct Filter : QObject {
      std::function<void()> on_release;
      bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() == QEvent::MouseButtonRelease) on_release();
        return false;
      }
    } filter;
    filter.on_release = [&] {
      released.start();
      seen_release = true;
    };
    slider->installEventFilter(&filter);
    const int start_frames = frames;
    wait_for([&] { return seen_release; });
    const double final_threshold = slider->value() / 2.0;
    const int before = frames;
    wait_for([&] { return overlay_shows(final_threshold) && frames > before; });
    settle.push_back(now_ms(released));
    drag_frames.push_back(frames - start_frames);
    slider->removeEventFilter(&filter);
  }
  const Stats s = stats(single), d = stats(settle);
  const amesh::app::Item* item = &w.document()->items()[0];
  std::printf("slider on %s (%d x %d), %.0f important vertices per move (median)\n",
              QFileInfo(image).fileName().toLocal8Bit().constData(), item->image->width, item->image->height,
              stats(counts).median);
  std::printf("| measure | median | p90 | max | target |\n|---|---|---|---|---|\n");
  std::printf("| value change -> overlay on screen (30 single moves) | %.1f ms | %.1f ms | %.1f ms | <= 50 ms |\n",
              s.median, s.p90, s.max);
  std::printf(
      "| 20-step drag: release -> settled (10 drags, %.0f frames each) | %.1f ms | %.1f ms | %.1f ms | <= 100 ms |\n",
      stats(drag_frames).median, d.median, d.p90, d.max);
  return 0;
}

// The studio's half of `open`: prints the milliseconds since launch (as the parent measures them,
// the parent adds the process start) at the first picture and at the highlighted bar.
int open_child(const QString& mesh) {
  QElapsedTimer since_main;
  since_main.start();
  MainWindow w;
  int frames = 0;
  show_counting_frames(w, frames);
  const double window_ready = now_ms(since_main);
  // When each stage of the open job was reported (signals from the job's thread, queued).
  QString stages;
  QString last_stage;
  QObject::connect(w.jobs(), &amesh::app::JobRunner::progressed, &w, [&](const QString& stage, double) {
    if (stage == last_stage) return;
    last_stage = stage;
    stages += QStringLiteral(" %1 at %2;").arg(stage).arg(now_ms(since_main), 0, 'f', 0);
  });
  w.operations()->open_file(mesh);
  if (!wait_for([&] { return !w.jobs()->busy() && w.document()->size() == 1; }, 120000)) return 1;
  const double opened = now_ms(since_main);
  const int after_open = frames;
  if (!wait_for([&] { return frames > after_open && !w.histogram_chart()->categories().isEmpty(); })) return 1;
  std::printf("FIRST_PICTURE %.1f (window %.0f, job and layers %.0f, frame %.0f ms; stages:%s item at %.0f)\n",
              now_ms(since_main), window_ready, opened - window_ready, now_ms(since_main) - opened,
              stages.toLocal8Bit().constData(), opened);
  std::fflush(stdout);
  // A bar click: the largest bin, through mouse events on the chart.
  auto* chart = w.histogram_chart();
  const auto& values = chart->series_data()[0].values;
  const int bin = static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
  const QRectF area = chart->chart()->plotArea();
  const double step = area.width() / chart->categories().size();
  const QPoint p =
      chart->mapFromScene(chart->chart()->mapToScene(QPointF(area.left() + (bin + 0.5) * step, area.center().y())));
  std::vector<double> clicks, handled_ms;
  for (int k = 0; k < 5; ++k) {
    w.quality_panel()->clear_highlight();
    QApplication::processEvents();
    QElapsedTimer t;
    t.start();
    mouse(chart->viewport(), QEvent::MouseButtonPress, p, false);
    mouse(chart->viewport(), QEvent::MouseButtonRelease, p, false);
    const double handled = now_ms(t);  // the click's handler has run (events are sent, not posted)
    const int before = frames;
    wait_for([&] { return !w.quality_panel()->highlighted().empty() && frames > before; });
    clicks.push_back(now_ms(t));
    handled_ms.push_back(handled);
  }
  // What a frame of this view costs with nothing changed.
  std::printf("FRAME_ALONE %.1f\n", median_frame(w, frames, 5));
  std::printf("BAR_CLICK %.1f %zu (handled %.1f ms, then the frame)\n", stats(clicks).median,
              w.quality_panel()->highlighted().size(), stats(handled_ms).median);
  return 0;
}

// Runs `program args` and returns the milliseconds from its launch to each "KEY value" line.
std::map<QString, double> timed_run(const QString& program, const QStringList& args, QString* output) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  QElapsedTimer t;
  std::map<QString, double> at;
  QObject::connect(&p, &QProcess::readyRead, [&] {
    while (p.canReadLine()) {
      const QString line = QString::fromUtf8(p.readLine()).trimmed();
      *output += line + "\n";
      const QString key = line.section(' ', 0, 0);
      if (key == "FIRST_PICTURE" || key == "BAR_CLICK" || key == "HISTOGRAM") at[key] = now_ms(t);
    }
  });
  t.start();
  p.start(program, args);
  p.waitForStarted();
  while (p.state() != QProcess::NotRunning) {
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    p.waitForFinished(5);
  }
  QApplication::processEvents();
  return at;
}

int open_bench(const QString& mesh, const QString& pvpython, const QString& self) {
  QString studio_out, pv_out;
  const auto studio = timed_run(self, {"open-child", mesh}, &studio_out);
  QTemporaryDir dir;
  const QString script = dir.filePath("paraview_open.py");
  {
    QFile f(script);
    f.open(QIODevice::WriteOnly);
    f.write(
        "import sys\n"
        "from paraview.simple import *\n"
        "r = OpenDataFile(sys.argv[1])\n"
        "q = MeshQuality(Input=r)\n"
        "q.TetQualityMeasure = 'Shape'\n"
        "q.TriangleQualityMeasure = 'Shape'\n"
        "view = CreateView('RenderView')\n"
        "view.ViewSize = [1600, 1000]\n"
        "d = Show(q, view)\n"
        "ColorBy(d, ('CELLS', 'Quality'))\n"
        "ResetCamera(view)\n"
        "Render(view)\n"
        "print('FIRST_PICTURE', flush=True)\n"
        "h = Histogram(Input=q)\n"
        "h.SelectInputArray = ['CELLS', 'Quality']\n"
        "h.BinCount = 20\n"
        "h.UpdatePipeline()\n"
        "print('HISTOGRAM', flush=True)\n");
  }
  const auto pv = pvpython.isEmpty() ? std::map<QString, double>{}
                                     : timed_run(pvpython, {"--force-offscreen-rendering", script, mesh}, &pv_out);
  std::printf("open %s (each a fresh process, timed from its launch)\n",
              QFileInfo(mesh).fileName().toLocal8Bit().constData());
  std::printf(
      "| | start -> first picture | start -> histogram | bar click -> highlighted cells on screen "
      "|\n|---|---|---|---|\n");
  const double bar =
      studio.count("BAR_CLICK") ? studio_out.section("BAR_CLICK ", 1).section(' ', 0, 0).toDouble() : NAN;
  auto get = [](const std::map<QString, double>& m, const char* k) { return m.count(k) ? m.at(k) : NAN; };
  std::printf("| amesh-studio | %.0f ms | (with the picture) | %.1f ms |\n", get(studio, "FIRST_PICTURE"), bar);
  if (!pvpython.isEmpty())
    std::printf("| ParaView (pvpython) | %.0f ms | %.0f ms | |\n", get(pv, "FIRST_PICTURE"), get(pv, "HISTOGRAM"));
  if (!studio.count("FIRST_PICTURE")) std::printf("studio output:\n%s\n", studio_out.toLocal8Bit().constData());
  if (!pvpython.isEmpty() && !pv.count("FIRST_PICTURE"))
    std::printf("pvpython output:\n%s\n", pv_out.toLocal8Bit().constData());
  return 0;
}

// The Collision panel's animation: A and B opened, the pair set, a path of 60 steps; each step from
// show_step() (B moved, A's tagged cells recomputed from last step's answers, the highlights
// rebuilt) to its frame on screen.
int collide_bench(const QString& a, const QString& b) {
  MainWindow w;
  int frames = 0;
  show_counting_frames(w, frames);
  for (const QString& f : {a, b}) {
    const std::size_t before = w.document()->size();
    w.operations()->open_file(f);
    if (!wait_for([&] { return !w.jobs()->busy() && w.document()->size() == before + 1; }, 120000)) return 1;
  }
  wait_for([&] { return false; }, 300);
  std::printf("collide: a frame of A and B before the preview %.1f ms\n", median_frame(w, frames, 10));
  w.show_panel(amesh::app::Panel::Collision);
  auto* panel = w.collision_panel();
  panel->set_pair(w.document()->items()[0].id, w.document()->items()[1].id);
  panel->set_path({0.8, 0.5, 0.4}, 60, 2, 60);
  if (!wait_for([&] { return panel->ready() && panel->counts().size() == 61; }, 120000)) return 1;
  wait_for([&] { return false; }, 500);
  for (const bool hidden : {false, true}) {
    panel->set_hide_removed(hidden);
    std::vector<double> steps;
    for (int k = 0; k <= 60; ++k) {
      const int before = frames;
      QElapsedTimer t;
      t.start();
      panel->show_step(k);
      wait_for([&] { return frames > before; });
      steps.push_back(now_ms(t));
    }
    const Stats st = stats(steps);
    const double frame = median_frame(w, frames, 10);
    std::printf(
        "collide %s: step to frame median %.1f ms, p90 %.1f ms; the frame alone %.1f ms (A %zu cells, B %zu cells)\n",
        hidden ? "hidden" : "ghosts", st.median, st.p90, frame, w.document()->items()[0].mesh->cell_count(),
        w.document()->items()[1].mesh->cell_count());
  }
  return 0;
}

}  // namespace

int table_bench(const QString& mesh) {
  MainWindow w;
  int frames = 0;
  show_counting_frames(w, frames);
  w.operations()->open_file(mesh);
  if (!wait_for([&] { return !w.jobs()->busy() && w.document()->size() == 1; }, 120000)) return 1;
  const amesh::app::ItemId id = w.document()->items()[0].id;
  amesh::app::CellTable* table = w.cell_table();
  w.charts()->setCurrentWidget(table);
  // The step and the table's repaint (events processed); with `frame`, until the viewport's next
  // frame (the highlight on screen).
  auto timed = [&](const char* what, const std::function<void()>& step, bool frame = false) {
    QElapsedTimer t;
    t.start();
    const int before = frames;
    step();
    QApplication::processEvents();
    const double handled = now_ms(t);
    if (frame) {
      wait_for([&] { return frames > before; }, 5000);
      std::printf("%-36s %8.1f ms handled, %8.1f ms to the frame\n", what, handled, now_ms(t));
    } else {
      std::printf("%-36s %8.1f ms\n", what, handled);
    }
    std::fflush(stdout);
  };
  timed("select the item (table built)", [&] {
    w.tree()->clearSelection();
    w.select_item(id);
  });
  std::printf("rows %d\n", table->model()->rowCount());
  timed("sort by shape (header click)",
        [&] { table->view()->sortByColumn(amesh::app::CellTableModel::Shape, Qt::AscendingOrder); });
  timed("sort by class, descending",
        [&] { table->view()->sortByColumn(amesh::app::CellTableModel::Class, Qt::DescendingOrder); });
  timed("filter shape <= 0.3", [&] {
    table->filter_column()->setCurrentIndex(table->filter_column()->findData(amesh::app::CellTableModel::Shape));
    table->filter_value()->setText("0.3");
    emit table->filter_value()->editingFinished();
  });
  std::printf("rows %d\n", table->model()->rowCount());
  timed(
      "select all rows -> highlight", [&] { table->view()->selectAll(); }, true);
  std::printf("highlighted %zu\n", w.quality_panel()->highlighted().size());
  timed("jump to the last row", [&] { table->view()->scrollToBottom(); });
  timed("filter off", [&] { table->filter_column()->setCurrentIndex(0); });
  timed(
      "select every row -> highlight", [&] { table->view()->selectAll(); }, true);
  std::printf("highlighted %zu\n", w.quality_panel()->highlighted().size());
  QElapsedTimer t;
  t.start();
  const QByteArray csv = table->model()->csv();
  std::printf("%-36s %8.1f ms (%lld bytes)\n", "CSV of every row", now_ms(t), static_cast<long long>(csv.size()));
  return 0;
}

int volume_bench(const QString& path) {
  MainWindow w;
  int frames = 0;
  show_counting_frames(w, frames);
  w.operations()->open_file(path);
  if (!wait_for([&] { return !w.jobs()->busy() && w.document()->size() == 1; }, 120000)) return 1;
  const amesh::app::ItemId id = w.document()->items()[0].id;
  w.select_item(id);
  amesh::app::VolumePanel* panel = w.volume_panel();
  panel->method_combo()->setCurrentIndex(panel->method_combo()->findData("thesis"));
  QApplication::processEvents();
  const auto& v = *w.document()->find(id)->volume;
  std::printf("%lld x %lld x %lld voxels\n", static_cast<long long>(v.dims[0]), static_cast<long long>(v.dims[1]),
              static_cast<long long>(v.dims[2]));
  auto frame_after = [&](const std::function<void()>& step) {
    QElapsedTimer t;
    t.start();
    const int before = frames;
    step();
    wait_for([&] { return frames > before; }, 5000);
    return now_ms(t);
  };
  // The first move makes the region codes (once per choice of labels or isovalue).
  std::printf("%-40s %8.1f ms\n", "first slice move (codes made)",
              frame_after([&] { panel->slice_slider()->setValue(panel->slice_slider()->value() - 1); }));
  std::vector<double> slices, thresholds;
  const int middle = panel->slice_slider()->maximum() / 2;
  for (int k = 0; k < 20; ++k) slices.push_back(frame_after([&] { panel->slice_slider()->setValue(middle - 10 + k); }));
  for (int k = 0; k < 10; ++k) thresholds.push_back(frame_after([&] { panel->threshold_spin()->setValue(2.0 + k); }));
  auto report = [](const char* what, std::vector<double> ms) {
    std::sort(ms.begin(), ms.end());
    std::printf("%-40s median %6.1f ms, max %6.1f ms (%zu moves)\n", what, ms[ms.size() / 2], ms.back(), ms.size());
  };
  report("slice slider -> marks on screen", slices);
  report("threshold -> marks on screen", thresholds);
  std::printf("marks on the last slice %zu\n", w.scene()->volume_layer(id)->marks_shown());
  return 0;
}

int main(int argc, char** argv) {
  amesh::views::VtkViewport::install_default_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AdaptiveMeshStudioBench");
  const QStringList args = QApplication::arguments();
  if (args.size() >= 3 && args[1] == "slider") return slider_bench(args[2]);
  if (args.size() >= 3 && args[1] == "open-child") return open_child(args[2]);
  if (args.size() >= 4 && args[1] == "collide") return collide_bench(args[2], args[3]);
  if (args.size() >= 3 && args[1] == "table") return table_bench(args[2]);
  if (args.size() >= 3 && args[1] == "volume") return volume_bench(args[2]);
  if (args.size() >= 3 && args[1] == "open") return open_bench(args[2], args.value(3), args[0]);
  std::fprintf(stderr,
               "usage: bench_studio slider IMAGE | open MESH [PVPYTHON] | table MESH | volume VOLUME | collide A B\n");
  return 1;
}
