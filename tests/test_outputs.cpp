// What the programs write: every output replaces its target whole or not at all (a full disk, a
// kill, a signal), an output never overwrites an input or another output, interrupted writes leave
// nothing behind, and a .node/.ele pair from two writes is not read as one mesh (issue 28).
#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QThread>

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "core/io/output_file.h"
#include "test_support.h"

using namespace amesh;
namespace fs = std::filesystem;

namespace {

struct Run {
  int code = -1;  // -1: ended by a signal
  QString out, err;
};

Run run_amesh(const QStringList& args) {
  QProcess p;
  p.start(AMESH_BINARY, args);
  p.waitForFinished(120000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardOutput()),
          QString::fromUtf8(p.readAllStandardError())};
}

// amesh with a file size limit of `kib` KiB (writes beyond it fail as on a full disk).
Run run_amesh_limited(int kib, const QStringList& args) {
  QString command = QStringLiteral("trap '' XFSZ; ulimit -f %1; exec \"$0\" \"$@\"").arg(kib);
  QProcess p;
  p.start("/bin/sh", QStringList{"-c", command, AMESH_BINARY} + args);
  p.waitForFinished(120000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardOutput()),
          QString::fromUtf8(p.readAllStandardError())};
}

std::string content(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Hidden folders of writes in `dir`.
int staging_folders(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".amesh-write-", 0) == 0) ++n;
  return n;
}

QString q(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

class TestOutputs : public QObject {
  Q_OBJECT
 private slots:
  // Item 8 and 9: a write that fails part way (here at a file size limit, as on a full disk) is
  // an error naming the file, and the old file stays as it was, for every kind of output. (image's
  // --mask goes through the same image writer as render and generate picture; its mesh, written
  // first, is always the larger file, so a size limit cannot reach the mask alone; refine's --history is written by the
  // same io::write_file as quality's --cells.)
  void failed_writes_keep_the_old_file() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu"), pic = dir.file("pic.png");
    QCOMPARE(run_amesh({"generate", "box", "--n", "12", "-o", q(box)}).code, 0);
    QCOMPARE(run_amesh({"generate", "picture", "-o", q(pic)}).code, 0);
    const std::string out = dir.file("out");
    struct Case {
      const char* target;
      QStringList args;  // (the target appended)
    };
    const std::vector<Case> cases = {
        {"r.png", {"render", q(box), "--size", "1500", "-o"}},
        {"g.png", {"generate", "picture", "--width", "3000", "--height", "3000", "-o"}},
        {"c.csv", {"quality", q(box), "--cells"}},
        {"b.msh", {"convert", q(box)}},
        {"b.vtu", {"convert", q(box)}},
        {"b.ele", {"convert", q(box)}},
    };
    for (const Case& c : cases) {
      const std::string target = dir.file(c.target);
      put(target, "old");
      const Run r = run_amesh_limited(8, c.args + QStringList{q(target)});
      QVERIFY2(r.code == 2, qPrintable(QString(c.target) + ": rc " + QString::number(r.code) + " " + r.err));
      // (The message names the file that failed: b.ele's pair fails at b.node.)
      const QString stem = QString(c.target).section('.', 0, 0) + ".";
      QVERIFY2(r.err.contains("/" + stem) && r.err.contains("cannot write"), qPrintable(r.err));
      QCOMPARE(content(target), std::string("old"));
      QCOMPARE(staging_folders(dir.file("")), 0);
    }
    QVERIFY(io::write_failure(ENOSPC).find("the disk is full") != std::string::npos);
  }

  // Item 11: an output equal to an input or to another output is refused before any work.
  void outputs_never_overwrite_inputs() {
    test::TempDir dir;
    const std::string box = dir.file("q.vtu"), pic = dir.file("pic.png");
    QCOMPARE(run_amesh({"generate", "box", "--n", "3", "-o", q(box)}).code, 0);
    QCOMPARE(run_amesh({"generate", "picture", "-o", q(pic)}).code, 0);
    fs::create_symlink(box, dir.file("link.vtu"));
    const std::string before = content(box), picture = content(pic);
    const std::vector<QStringList> refused = {
        {"quality", q(box), "--cells", q(box)},
        {"refine", q(box), "-o", q(dir.file("x.vtu")), "--history", q(dir.file("x.vtu"))},
        {"refine", q(box), "-o", q(dir.file("link.vtu"))},
        {"refine", q(box), "-o", q(dir.file("sub/../q.vtu"))},
        {"image", q(pic), "-o", q(dir.file("x.vtu")), "--mask", q(pic)},
        {"convert", q(box), q(dir.file("link.vtu"))},
        {"hull", q(box), "-o", q(box)},
        {"remesh", q(box), "-o", q(box)},
        {"render", q(box), "-o", q(box)},
        {"collide", q(box), q(dir.file("link.vtu")), "-o", q(box)},
    };
    for (const QStringList& args : refused) {
      const Run r = run_amesh(args);
      QVERIFY2(r.code == 1 && r.err.contains("overwrite"), qPrintable(args.join(' ') + ": " + r.err));
    }
    QCOMPARE(content(box), before);
    QCOMPARE(content(pic), picture);
    QVERIFY(!fs::exists(dir.file("x.vtu")));
  }

  // From the adversarial pass after the fixes: a device or a pipe as the output was replaced by a
  // regular file (/dev/null among them), a link by a file, a read-only file's mode lost, and
  // `convert t.node t.vtk --to node` rewrote the input pair.
  void outputs_land_on_regular_files_only() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu");
    QCOMPARE(run_amesh({"generate", "box", "--n", "2", "-o", q(box)}).code, 0);
    const std::string fifo = dir.file("pipe.vtu");
    QCOMPARE(::mkfifo(fifo.c_str(), 0644), 0);
    Run r = run_amesh({"convert", q(box), q(fifo)});
    QVERIFY2(r.code == 2 && r.err.contains("not a regular file"), qPrintable(r.err));
    QVERIFY(fs::is_fifo(fifo));
    const std::string device = dir.file("null.vtu");
    if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {  // (needs root)
      r = run_amesh({"convert", q(box), q(device)});
      QVERIFY2(r.code == 2 && r.err.contains("not a regular file"), qPrintable(r.err));
      QVERIFY(fs::is_character_file(device));
    }
    // A link: the file it points to is replaced, the link stays, and so does the mode.
    const std::string target = dir.file("target.vtu"), link = dir.file("link.vtu");
    put(target, "old");
    fs::permissions(target, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    fs::create_symlink(target, link);
    QCOMPARE(run_amesh({"convert", q(box), q(link)}).code, 0);
    QVERIFY(fs::is_symlink(link));
    QCOMPARE(io::read_mesh(target).cell_count(), io::read_mesh(box).cell_count());
    QCOMPARE(fs::status(target).permissions() & fs::perms::all,
             fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    // TetGen pairs: another extension is refused; the pair of the input is the input.
    QCOMPARE(run_amesh({"convert", q(box), q(dir.file("t.ele"))}).code, 0);
    const std::string node = content(dir.file("t.node"));
    r = run_amesh({"convert", q(dir.file("t.node")), q(dir.file("t.vtk")), "--to", "node"});
    QVERIFY2(r.code == 2 && r.err.contains("name the output NAME.ele"), qPrintable(r.err));
    r = run_amesh({"convert", q(dir.file("t.node")), q(dir.file("t.ele"))});
    QVERIFY2(r.code == 1 && r.err.contains("overwrite the input"), qPrintable(r.err));
    QCOMPARE(content(dir.file("t.node")), node);
    r = run_amesh({"convert", q(box), ""});
    QVERIFY2(r.code == 2 && r.err.contains("the file name is empty"), qPrintable(r.err));
  }

  // Item 12: SIGINT, SIGTERM and SIGHUP during a write remove its partial files; the process
  // still ends by the signal. The old target stays.
  void signals_during_a_write_leave_nothing() {
    test::TempDir dir;
    const std::string target = dir.file("big.vtu");
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
      put(target, "old");
      QProcess p;
      p.start(AMESH_BINARY, {"generate", "box", "--n", "60", "-o", q(target)});
      QVERIFY(p.waitForStarted());
      // Watched closely (a signal right after the folder appears found the window in which it
      // was not yet known to the handler), and patiently: under ASan on a loaded machine the
      // mesh takes more than 10 s before its write starts.
      bool writing = false;
      QElapsedTimer waited;
      for (waited.start(); !writing && !p.waitForFinished(0) && waited.elapsed() < 180000;) {
        writing = staging_folders(dir.file("")) > 0;
        if (!writing) QThread::usleep(500);
      }
      QVERIFY2(writing, "the write never started");
      const auto pid = static_cast<pid_t>(p.processId());
      QVERIFY(pid > 0);
      ::kill(pid, signal);
      QVERIFY(p.waitForFinished(30000));
      QCOMPARE(p.exitStatus(), QProcess::CrashExit);  // ended by the signal
      QCOMPARE(staging_folders(dir.file("")), 0);
      QCOMPARE(content(target), std::string("old"));
    }
  }

  // Item 12: SIGKILL cannot be caught: its leftover folder goes at the next write into that folder;
  // a kill at any moment leaves either the old or the new mesh, whole.
  void killed_writes_leave_a_whole_file_and_their_leftovers_go() {
    test::TempDir dir;
    const std::string big = dir.file("big.vtu"), small = dir.file("small.vtk"), target = dir.file("out.msh");
    QCOMPARE(run_amesh({"generate", "box", "--n", "40", "-o", q(big)}).code, 0);
    QCOMPARE(run_amesh({"generate", "box", "--n", "2", "-o", q(small)}).code, 0);
    const std::size_t big_cells = io::read_mesh(big).cell_count(), small_cells = io::read_mesh(small).cell_count();
    for (int delay : {150, 300, 450, 600, 800}) {
      QCOMPARE(run_amesh({"convert", q(small), q(target)}).code, 0);  // (removes earlier leftovers)
      QCOMPARE(staging_folders(dir.file("")), 0);
      QProcess p;
      p.start(AMESH_BINARY, {"convert", q(big), q(target)});
      QVERIFY(p.waitForStarted());
      QThread::msleep(static_cast<unsigned long>(delay));
      p.kill();
      p.waitForFinished();
      const std::size_t cells = io::read_mesh(target).cell_count();  // throws on a truncated file
      QVERIFY(cells == small_cells || cells == big_cells);
    }
    // A folder of a process that runs is left alone; of one that does not, removed.
    fs::create_directory(dir.file(".amesh-write-999999999-abcdef"));
    put(dir.file(".amesh-write-999999999-abcdef/part.vtu"), "partial");
    fs::create_directory(dir.file(".amesh-write-1-abcdef"));  // (pid 1 runs)
    QCOMPARE(run_amesh({"convert", q(small), q(target)}).code, 0);
    QVERIFY(!fs::exists(dir.file(".amesh-write-999999999-abcdef")));
    QVERIFY(fs::exists(dir.file(".amesh-write-1-abcdef")));
  }

  // Item 10: the .node and .ele of one write carry the same stamp; a pair from two writes is
  // refused by name; pairs without stamps (TetGen's own) are read as before.
  void tetgen_pairs_from_two_writes_are_refused() {
    test::TempDir dir;
    const std::string a = dir.file("a.vtu"), b = dir.file("b.vtu");
    QCOMPARE(run_amesh({"generate", "box", "--n", "2", "-o", q(a)}).code, 0);
    QCOMPARE(run_amesh({"generate", "box", "--n", "3", "-o", q(b)}).code, 0);
    io::write_mesh(io::read_mesh(a), dir.file("m.ele"));
    io::write_mesh(io::read_mesh(b), dir.file("other.ele"));
    QCOMPARE(io::read_mesh(dir.file("m.ele")).cell_count(), io::read_mesh(a).cell_count());
    fs::copy_file(dir.file("other.node"), dir.file("m.node"), fs::copy_options::overwrite_existing);
    try {
      io::read_mesh(dir.file("m.ele"));
      QFAIL("a mixed pair was read");
    } catch (const FileError& e) {
      QVERIFY2(QString(e.what()).contains("different writes"), e.what());
    }
    // Without the stamps (as TetGen writes them): read.
    auto unstamped = [&](const std::string& from, const std::string& to) {
      const std::string text = content(dir.file(from));
      QVERIFY(text.rfind("# amesh pair ", 0) == 0);
      put(dir.file(to), text.substr(text.find('\n') + 1));
    };
    unstamped("other.node", "m.node");
    unstamped("other.ele", "m.ele");
    QCOMPARE(io::read_mesh(dir.file("m.ele")).cell_count(), io::read_mesh(b).cell_count());
  }
};

QTEST_APPLESS_MAIN(TestOutputs)
#include "test_outputs.moc"
