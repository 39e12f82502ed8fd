// The engine worker process (core/engines/worker_process.h): a started program, never a fork;
// workers that hang, crash, are killed or answer garbage; workers kept between jobs and ended
// with their caller.
#include <QProcess>
#include <QThread>
#include <QtTest>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/engines/mesher.h"
#include "core/engines/worker_process.h"
#include "core/errors.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::engines;

namespace {

MeshResult run(const std::string& engine, const MeshRequest& r) { return make_engine(engine)->mesh(r, nullptr); }

// The unit cube's surface as a request.
MeshRequest unit_cube() {
  BoxSampleParams coarse;
  coarse.nx = coarse.ny = coarse.nz = 2;
  MeshRequest r;
  r.input = plc_from_surface(hull(box_tetrahedra(coarse)));
  return r;
}

// The unit square as a PSLG request for a 2D engine.
MeshRequest unit_square() {
  MeshRequest r;
  r.input.dimension = 2;
  r.input.points = {0, 0, 1, 0, 1, 1, 0, 1};
  r.input.segments = {0, 1, 1, 2, 2, 3, 3, 0};
  r.max_size = 0.01;
  return r;
}

// A process's parent and name from /proc/PID/stat; false when it has gone (or is a zombie).
bool process_info(int pid, int& parent, std::string& name) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  const auto open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close + 4 >= line.size()) return false;
  name = line.substr(open + 1, close - open - 1);
  const char state = line[close + 2];
  parent = std::atoi(line.c_str() + close + 4);
  return state != 'Z' && state != 'X';
}

bool process_alive(int pid) {
  int parent = 0;
  std::string name;
  return process_info(pid, parent, name);
}

// A living child of `parent` called `name` (its first 15 characters), 0 when there is none.
int child_named(int parent, const std::string& name) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string id = entry.path().filename().string();
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) continue;
    int p = 0;
    std::string n;
    if (process_info(std::stoi(id), p, n) && p == parent && n == name.substr(0, 15)) return std::stoi(id);
  }
  return 0;
}

}  // namespace

class TestWorker : public QObject {
  Q_OBJECT

 private slots:
  // (A test that failed half-way must not leave the next one with a wrapper script as its worker.)
  void init() { qunsetenv("AMESH_WORKER"); }

  // Issue 12: the engines ran in a fork of the caller (in the studio a multi-threaded Qt process,
  // whose other threads' locks a forked child can wait on for ever); they run in the freshly
  // started program amesh-worker, and without it they say so. Errors keep their kind across.
  void engines_run_in_a_fresh_worker_program() {
    AMESH_REQUIRE_SHARED_DATA();
    MeshRequest r;
    r.input = io::read_poly(test::shared_file("meshes/tet/example.poly"));
    r.max_size = 0.5;
    const MeshResult ok = run("tetgen", r);
    QVERIFY(ok.mesh.cell_count() > 0);
    QVERIFY(!ok.report.options.empty());
    qputenv("AMESH_WORKER", "/nonexistent/amesh-worker");
    try {
      run("tetgen", r);
      QFAIL("tetgen ran without its worker program");
    } catch (const EngineError& e) {
      QVERIFY2(QString(e.what()).contains("/nonexistent/amesh-worker"), e.what());
    }
    qunsetenv("AMESH_WORKER");
    MeshRequest bad = r;
    bad.max_size = 1e-12;  // the cell budget refuses it up front, in the worker: still the input's fault
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, run("tetgen", bad));
    QCOMPARE(run("tetgen", r).mesh.cell_count(), ok.mesh.cell_count());  // deterministic across workers
  }

  // Issue 28: a worker that does not answer is stopped at the request's time limit (the engine's
  // strategy of refine ends at it with the input); a worker killed from outside is not blamed on
  // the input; an engine's last words (an assertion) come in the message, not raw on the terminal.
  void workers_that_hang_are_stopped_and_outside_kills_are_named() {
    test::TempDir dir;
    auto script = [&](const std::string& name, const std::string& body) {
      const std::string path = dir.file(name);
      std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
      std::filesystem::permissions(path, std::filesystem::perms::owner_all);
      return path;
    };
    BoxSampleParams small;
    small.nx = small.ny = small.nz = 3;
    small.bad_fraction = 0.5;
    const Mesh box = box_tetrahedra(small);
    MeshRequest request;
    request.input.dimension = 3;
    request.time_limit = 1.0;
    const auto tetgen = make_engine("tetgen");
    qputenv("AMESH_WORKER", script("hang", "exec sleep 100").c_str());
    const auto t0 = std::chrono::steady_clock::now();
    QVERIFY_THROWS_EXCEPTION(TimeLimitError, tetgen->refine_mesh(box, request));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    QVERIFY2(seconds < 2.0, qPrintable(QString("took %1 s").arg(seconds)));
    refine::RefineParams params;
    params.strategy = refine::Strategy::Engine;
    params.time_limit = 1.0;
    const refine::RefineResult r = refine::refine(box, params);
    QVERIFY2(r.stop == refine::StopReason::TimeLimit, r.reason.c_str());
    QCOMPARE(r.mesh.cells, box.cells);
    qputenv("AMESH_WORKER", script("killed", "kill -9 $$").c_str());
    try {
      tetgen->refine_mesh(box, request);
      QFAIL("a killed worker gave a mesh");
    } catch (const WorkerError& e) {
      QVERIFY2(QString(e.what()).contains("stopped from outside"), e.what());
      QVERIFY2(!QString(e.what()).contains("invalid input"), e.what());
    }
    QVERIFY_THROWS_EXCEPTION(WorkerError, refine::refine(box, params));  // not "the input is returned"
    qputenv("AMESH_WORKER", script("abort", "echo 'predicates.cxx:634: Assertion failed' >&2; kill -6 $$").c_str());
    try {
      tetgen->refine_mesh(box, request);
      QFAIL("an aborted worker gave a mesh");
    } catch (const EngineError& e) {
      QVERIFY2(QString(e.what()).contains("crashed (signal 6") && QString(e.what()).contains("Assertion failed"),
               e.what());
    }
    // Garbage or endless output is not a reply: a short message, a bounded read; stopping a worker
    // stops what it started (its process group).
    qputenv("AMESH_WORKER", script("garbage", "head -c 100000 /dev/urandom").c_str());
    try {
      tetgen->refine_mesh(box, request);
      QFAIL("garbage was read as a reply");
    } catch (const WorkerError& e) {
      QVERIFY2(QString(e.what()).contains("reply is not valid") && std::strlen(e.what()) < 300, e.what());
    }
    qputenv("AMESH_WORKER", script("endless", "printf R; exec yes 1").c_str());
    MeshRequest bounded = request;
    bounded.max_cells = 1000;
    try {
      tetgen->refine_mesh(box, bounded);
      QFAIL("an endless reply was read");
    } catch (const WorkerError& e) {
      QVERIFY2(QString(e.what()).contains("more than a mesh within the cell budget"), e.what());
    }
    const std::string marker = dir.file("child-alive");
    qputenv("AMESH_WORKER", script("parent", "(sleep 2; touch " + marker + ") & exec sleep 100").c_str());
    QVERIFY_THROWS_EXCEPTION(TimeLimitError, tetgen->refine_mesh(box, request));
    QThread::msleep(2500);
    QVERIFY2(!std::filesystem::exists(marker), "the worker's child outlived it");
    qunsetenv("AMESH_WORKER");
    // The real worker again: it works. (With a limit of its own: under ASan on a loaded machine the
    // 1 s above was once not enough for a real run, which is not what this test is about.)
    MeshRequest real = request;
    real.time_limit = 120.0;
    QVERIFY(tetgen->refine_mesh(box, real).mesh.cell_count() > 0);
  }

  // Issue 31: a worker that gave a result serves the next job of its engine (no new process, no
  // engine library opened again), also when the thread that started it has ended; a job that
  // failed leaves no worker behind for the next one.
  void a_worker_is_kept_between_jobs_and_serves_other_threads() {
    std::vector<int> first;
    std::thread([&] {
      QVERIFY(run("tetgen", unit_cube()).mesh.cell_count() > 0);
      first = kept_workers("tetgen");
    }).join();
    QCOMPARE(first.size(), std::size_t{1});
    const int worker = first.front();
    QThread::msleep(200);  // (a worker tied to its starting thread would be gone by now)
    QVERIFY2(process_alive(worker), "the kept worker ended with the thread that started it");
    // Four engines in turn (as an engine comparison runs them): each keeps its own worker.
    const MeshRequest square = unit_square();
    std::vector<int> round_one;
    for (int i = 0; i < 3; ++i) {
      QVERIFY(run("tetgen", unit_cube()).mesh.cell_count() > 0);
      QVERIFY(run("cgal2d", square).mesh.cell_count() > 0);  // (another engine: another worker)
      QVERIFY(run("netgen", unit_cube()).mesh.cell_count() > 0);
      QVERIFY(run("gmsh", unit_cube()).mesh.cell_count() > 0);
      if (i == 0) round_one = kept_workers();
    }
    std::vector<int> kept = kept_workers();
    QVERIFY2(std::count(kept.begin(), kept.end(), worker) == 1, "the tetgen worker was not kept");
    QCOMPARE(std::set<int>(kept.begin(), kept.end()), std::set<int>(round_one.begin(), round_one.end()));
    // A job stopped at its time limit: its worker is not kept, the next job gets a new one.
    MeshRequest long_job = unit_cube();
    long_job.max_size = 1e-6;  // (seconds of TetGen)
    long_job.time_limit = 0.3;
    QVERIFY_THROWS_EXCEPTION(TimeLimitError, run("tetgen", long_job));
    kept = kept_workers();
    QVERIFY(std::count(kept.begin(), kept.end(), worker) == 0);
    QVERIFY(!process_alive(worker));
    QVERIFY(kept_workers("tetgen").empty());
    QVERIFY(run("tetgen", unit_cube()).mesh.cell_count() > 0);
    QCOMPARE(kept_workers("tetgen").size(), std::size_t{1});
    const int second = kept_workers("tetgen").front();
    QVERIFY2(second != worker, "no new worker after the time limit");
    // An error reply (TetGen fails on the cow's intersecting facets): the same.
    if (!test::have_shared_data()) return;
    MeshRequest cow;
    cow.input = plc_from_surface(io::read_mesh(test::shared_file("meshes/surface/cow.off")));
    QVERIFY_THROWS_EXCEPTION(EngineError, run("tetgen", cow));
    kept = kept_workers();
    QVERIFY2(std::count(kept.begin(), kept.end(), second) == 0, "the worker that failed was kept");
    QVERIFY(!process_alive(second));
  }

  // A kept worker's report is its job's: the peak memory of a small job after a large one is
  // measured from the small job's start, and a memory limit of one job does not stay for the next.
  void a_kept_workers_peak_and_memory_limit_are_per_job() {
    MeshRequest large = unit_cube();
    large.max_size = 2e-5;  // about 100k tetrahedra (a peak below the 256 MB up to which workers are kept)
    large.max_cells = 5'000'000;
    const MeshResult big = run("tetgen", large);
    const std::vector<int> after_big = kept_workers("tetgen");
    MeshRequest small = unit_cube();
    small.max_cells = 0;  // (no budget: no memory limit)
    const MeshResult little = run("tetgen", small);
    QCOMPARE(kept_workers("tetgen"), after_big);  // (the same worker ran both)
    QCOMPARE(after_big.size(), std::size_t{1});
    QVERIFY(big.report.worker_peak_bytes > 0 && little.report.worker_peak_bytes > 0);
    qInfo("peaks %zu and %zu MB", big.report.worker_peak_bytes >> 20, little.report.worker_peak_bytes >> 20);
    // Without the reset the small job's peak would be the large one's (VmHWM only grows). With
    // it, the small job starts from what the worker still holds of the large one's heap (kept,
    // not trimmed: 10-21 MB of 39 here), below the large one's peak. (Not under AddressSanitizer,
    // whose quarantine holds freed memory resident.)
#if !defined(__SANITIZE_ADDRESS__)
    QVERIFY2(little.report.worker_peak_bytes + (2u << 20) < big.report.worker_peak_bytes,
             qPrintable(QString("peaks %1 and %2 MB")
                            .arg(big.report.worker_peak_bytes >> 20)
                            .arg(little.report.worker_peak_bytes >> 20)));
#endif
    for (const int pid : after_big) {
      std::ifstream limits("/proc/" + std::to_string(pid) + "/limits");
      std::string line;
      while (std::getline(limits, line))
        if (line.rfind("Max address space", 0) == 0)
          QVERIFY2(line.find("unlimited") != std::string::npos && line.find("unlimited") < 40, line.c_str());
    }
  }

  // The worker ends with its caller: killed in the middle of a job, the caller's worker goes too
  // (within a second), also though it was started by a thread of its own.
  void a_worker_ends_with_its_caller() {
    test::TempDir dir;
    const std::string poly = dir.file("cube.poly");
    io::write_poly(unit_cube().input, poly);
    QProcess cli;
    cli.start(AMESH_BINARY, {"mesh", QString::fromStdString(poly), "-o", QString::fromStdString(dir.file("out.vtu")),
                             "--engine", "tetgen", "--max-volume", "1e-7"});
    QVERIFY(cli.waitForStarted());
    int worker = 0;
    for (int i = 0; i < 100 && worker == 0; ++i) {
      QThread::msleep(50);
      worker = child_named(static_cast<int>(cli.processId()), "amesh-worker");
    }
    QVERIFY2(worker > 0, "no worker started");
    ::kill(static_cast<pid_t>(cli.processId()), SIGKILL);
    cli.waitForFinished();
    bool gone = false;
    for (int i = 0; i < 20 && !gone; ++i) {
      QThread::msleep(50);
      gone = !process_alive(worker);
    }
    QVERIFY2(gone, "the worker outlived its caller by a second");
  }

  // A kept worker that has ended between jobs (it leaves after five idle minutes; here it is told
  // to) is waited for at the pool's next look, whatever the engine, or by reap_kept_workers: it
  // used to stay a zombie until a job of its own engine came.
  void an_ended_kept_worker_is_not_left_a_zombie() {
    for (const bool by_reap : {false, true}) {
      QVERIFY(run("tetgen", unit_cube()).mesh.cell_count() > 0);
      const std::vector<int> kept = kept_workers("tetgen");
      QCOMPARE(kept.size(), std::size_t{1});
      const int pid = kept.front();
      ::kill(pid, SIGTERM);
      // (Ended and not waited for: a zombie, which process_alive does not count.)
      for (int i = 0; i < 2000 && process_alive(pid); ++i) QThread::msleep(5);
      QVERIFY(!process_alive(pid));
      QVERIFY(std::filesystem::exists("/proc/" + std::to_string(pid)));
      if (by_reap) {
        reap_kept_workers();
      } else {
        (void)kept_workers("netgen");  // (a look at another engine's workers)
      }
      QVERIFY2(!std::filesystem::exists("/proc/" + std::to_string(pid)), "the ended worker is still a zombie");
      QVERIFY(kept_workers("tetgen").empty());
    }
  }

  // A kept worker that crashes on a job (SIGSEGV, as Gmsh once did in CI in a worker that had
  // meshed before) is not the engine's verdict: the job goes once more to a new worker. A new
  // worker's crash is reported (the abort above). (Last: the new worker it leaves has held a
  // large job, which under AddressSanitizer keeps the next large job's worker from being kept.)
  void a_kept_workers_crash_sends_the_job_to_a_new_worker() {
    QVERIFY(run("tetgen", unit_cube()).mesh.cell_count() > 0);
    QCOMPARE(kept_workers("tetgen").size(), std::size_t{1});
    const int kept = kept_workers("tetgen").front();
    MeshRequest job = unit_cube();
    job.max_size = 2e-5;  // (about a second of TetGen: the crash comes while it works)
    job.max_cells = 5'000'000;
    std::thread crash([kept] {
      QThread::msleep(100);
      ::kill(kept, SIGSEGV);
    });
    MeshResult r;
    std::string error;
    try {
      r = run("tetgen", job);
    } catch (const std::exception& e) {
      error = e.what();
    }
    crash.join();
    QVERIFY2(error.empty(), error.c_str());
    QVERIFY(r.mesh.cell_count() > 10000);
    QVERIFY(!process_alive(kept));
    const std::vector<int> now = kept_workers("tetgen");
    QVERIFY(std::count(now.begin(), now.end(), kept) == 0);
  }
};

QTEST_GUILESS_MAIN(TestWorker)
#include "test_worker.moc"
