// The amesh command, run as a user runs it: exit codes, help, tables, JSON that agrees with the
// core library, and clear errors for bad input.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QElapsedTimer>
#include <QProcess>
#include <QFile>
#include <QDir>
#include <QRegularExpression>
#include <QThread>

#include <algorithm>
#include <fstream>

#include "core/classify.h"
#include "core/errors.h"
#include "core/image/image_mesher.h"
#include "core/collision/collision.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/numbers.h"
#include "core/quality.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"
#include <QFileInfo>

#include "core/geometry.h"
#include "cli_support.h"

using namespace amesh;
using namespace amesh::test;

class TestCli : public QObject {
  Q_OBJECT
 private slots:
  void help_and_usage_errors() {
    QCOMPARE(amesh_cli({"--help"}).code, 0);
    for (const char* c : {"info", "quality", "classify", "hull", "convert", "generate", "formats", "image", "render",
                          "mesh", "remesh"}) {
      const Run r = amesh_cli({c, "--help"});
      QCOMPARE(r.code, 0);
      QVERIFY2(r.out.contains("usage: amesh"), qPrintable(r.out));
    }
    QCOMPARE(amesh_cli({}).code, 1);
    QCOMPARE(amesh_cli({"frobnicate"}).code, 1);
    const Run missing = amesh_cli({"quality"});
    QCOMPARE(missing.code, 1);
    QVERIFY(missing.err.contains("missing FILE"));
    QCOMPARE(amesh_cli({"quality", "x.vtu", "--measure", "beauty"}).code, 1);
    QCOMPARE(amesh_cli({"quality", "x.vtu", "--bins", "zero"}).code, 1);
    QCOMPARE(amesh_cli({"quality", "x.vtu", "--colour"}).code, 1);
    QCOMPARE(amesh_cli({"hull", "x.vtu"}).code, 1);  // no -o
  }

  void input_errors_exit_with_2() {
    test::TempDir dir;
    const Run missing = amesh_cli({"info", dir.file("missing.vtu").c_str()});
    QCOMPARE(missing.code, 2);
    QVERIFY(missing.err.contains("no such file"));
    {
      std::ofstream f(dir.file("bad.off"));
      f << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
    }
    const Run bad = amesh_cli({"quality", dir.file("bad.off").c_str()});
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains("bad.off:6: vertex id 9 is out of range"), qPrintable(bad.err));
    const Run ext = amesh_cli({"info", dir.file("mesh.xyz").c_str()});
    QCOMPARE(ext.code, 2);
    QVERIFY(ext.err.contains("unknown mesh file extension"));
  }

  // OpenImageIO (about 260 shared libraries) is a plugin opened on the first image call: the CLI
  // does not link it, mesh commands never load it, and without it an image command fails with a
  // message naming the plugin and where it was looked for.
  void image_support_is_a_plugin() {
    QProcess ldd;
    ldd.start("ldd", {AMESH_BINARY});
    QVERIFY(ldd.waitForFinished(30000));
    const QString libs = QString::fromUtf8(ldd.readAllStandardOutput());
    QVERIFY2(libs.contains("libc.so") && !libs.contains("OpenImageIO") && !libs.contains("libvtk"), qPrintable(libs));
    test::TempDir dir;
    const QString picture = QString::fromStdString(dir.file("shapes.png"));
    QCOMPARE(amesh_cli({"generate", "picture", "-o", picture}).code, 0);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("AMESH_PLUGIN_DIR", QString::fromStdString(dir.file("no-plugins-here")));
    const Run r = amesh_cli({"image", picture, "-o", QString::fromStdString(dir.file("x.vtu"))}, env);
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("shapes.png") && r.err.contains("libamesh_oiio.so") && r.err.contains("no-plugins-here"),
             qPrintable(r.err));
    QVERIFY(!QFileInfo::exists(QString::fromStdString(dir.file("x.vtu"))));
    // Mesh files other than .vtu need no plugin; .vtu (VTK's XML I/O) is a plugin too.
    const QString box = QString::fromStdString(dir.file("box.msh"));
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", box}, env).code, 0);
    QCOMPARE(amesh_cli({"info", box}, env).code, 0);
    const QString vtu = QString::fromStdString(dir.file("box.vtu"));
    const Run v = amesh_cli({"convert", box, vtu}, env);
    QCOMPARE(v.code, 2);
    QVERIFY2(v.err.contains("box.vtu") && v.err.contains("libamesh_vtu.so") && v.err.contains("no-plugins-here"),
             qPrintable(v.err));
    QVERIFY(!QFileInfo::exists(vtu));
    QCOMPARE(amesh_cli({"convert", box, vtu}).code, 0);
    QCOMPARE(amesh_cli({"info", vtu}).code, 0);
  }

  // Issue 14: the manual page says every command and option --help says (it is made from the same
  // texts; groff renders it without warnings); bash completion offers the commands and a
  // command's options; the desktop entry, the AppStream metadata and the MIME types validate.
  void man_page_completion_and_desktop_files() {
    const Run man = amesh_cli({"--manpage"});
    QCOMPARE(man.code, 0);
    const Run overview = amesh_cli({"--help"});
    QStringList names;
    for (const QString& line : overview.out.split('\n'))
      if (line.startsWith("  ") && line.size() > 2 && line[2].isLower()) names << line.trimmed().section(' ', 0, 0);
    QVERIFY(names.size() >= 12);
    const QRegularExpression option("--[a-z][a-z0-9-]*");
    for (const QString& name : names) {
      QVERIFY2(man.out.contains(".SS " + name + "\n"), qPrintable(name));
      const Run help = amesh_cli({name, "--help"});
      for (auto it = option.globalMatch(help.out); it.hasNext();) {
        const QString o = it.next().captured(0);
        QVERIFY2(man.out.contains(QString(o).replace("-", "\\-")), qPrintable(name + " " + o));
      }
    }
    test::TempDir dir;
    const QString page = QString::fromStdString(dir.file("amesh.1"));
    QCOMPARE(amesh_cli({"--manpage", page}).code, 0);
    QProcess groff;
    groff.start("groff", {"-man", "-ww", "-z", page});
    QVERIFY(groff.waitForFinished(30000));
    QCOMPARE(groff.exitCode(), 0);
    QVERIFY2(groff.readAllStandardError().isEmpty(), "groff warns about the manual page");
    // Completion: bash with the script sourced, as the shell calls it.
    const QString completion = QStringLiteral(AMESH_SOURCE_DIR) + "/packaging/desktop/amesh.bash-completion";
    auto complete = [&](const QString& words, int cword) {
      QProcess bash;
      bash.start("bash",
                 {"-c", QStringLiteral("source '%1'; COMP_WORDS=(%2); COMP_CWORD=%3; _amesh; echo \"${COMPREPLY[*]}\"")
                            .arg(completion, words)
                            .arg(cword)});
      bash.waitForFinished(30000);
      return QString::fromUtf8(bash.readAllStandardOutput()).trimmed().split(' ');
    };
    QVERIFY(complete(QStringLiteral("'%1' qu").arg(AMESH_BINARY), 1).contains("quality"));
    QVERIFY(complete(QStringLiteral("'%1' compare").arg(AMESH_BINARY), 1).contains("compare-engines"));
    QVERIFY(names.contains("compare-engines"));
    QVERIFY(complete(QStringLiteral("'%1' quality --me").arg(AMESH_BINARY), 2).contains("--measure"));
    QVERIFY(complete(QStringLiteral("'%1' convert a.vtu --to ms").arg(AMESH_BINARY), 4).contains("msh2"));
    // The desktop files.
    const QString desktop = QStringLiteral(AMESH_SOURCE_DIR) + "/packaging/desktop/";
    auto passes = [](const QString& program, const QStringList& args) {
      QProcess p;
      p.start(program, args);
      if (!p.waitForFinished(60000)) return false;
      if (p.exitCode() != 0) qWarning() << program << p.readAllStandardOutput() << p.readAllStandardError();
      return p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
    };
    QVERIFY(passes("desktop-file-validate", {desktop + "io.github.amesh.Studio.desktop"}));
    QVERIFY(passes("appstreamcli", {"validate", "--no-net", desktop + "io.github.amesh.Studio.metainfo.xml"}));
    const QString mime = QString::fromStdString(dir.file("mime"));
    QVERIFY(QDir().mkpath(mime + "/packages"));
    QVERIFY(QFile::copy(desktop + "amesh-mime.xml", mime + "/packages/amesh.xml"));
    QVERIFY(passes("update-mime-database", {mime}));
    QFile globs(mime + "/globs2");
    QVERIFY(globs.open(QIODevice::ReadOnly));
    const QString known = QString::fromUtf8(globs.readAll());
    for (const char* glob : {"*.vtu", "*.msh", "*.mesh", "*.off", "*.ply", "*.node", "*.vtk"})
      QVERIFY2(known.contains(glob), glob);
  }

  void generate_quality_json_agrees_with_core() {
    test::TempDir dir;
    const std::string path = dir.file("box.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "5", "-o", path.c_str()}).code, 0);
    const Mesh m = io::read_mesh(path);
    BoxSampleParams p;
    p.nx = p.ny = p.nz = 5;
    const Mesh direct = box_tetrahedra(p);
    QCOMPARE(m.cells, direct.cells);
    QCOMPARE(m.points, direct.points);

    const Run r = amesh_cli({"quality", path.c_str(), "--json", "--bins", "8"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    const auto values = cell_quality(m);
    HistogramOptions eight;
    eight.bins = 8;
    const QualitySummary s = quality_summary(values, QualityMeasure::Shape, eight);
    QCOMPARE(j["count"].toInt(), static_cast<int>(s.count));
    QCOMPARE(j["min"].toDouble(), s.min);
    QCOMPARE(j["worst_cell"].toInt(), static_cast<int>(s.worst_cell));
    const QJsonArray counts = j["histogram"].toObject()["counts"].toArray();
    QCOMPARE(counts.size(), 8);
    for (int i = 0; i < 8; ++i) QCOMPARE(counts[i].toInteger(), s.histogram.counts[static_cast<std::size_t>(i)]);
    const Classification c = classify_cells(m);
    const QJsonArray classes = j["classes"].toArray();
    const auto expected = class_counts(c);
    QCOMPARE(classes.size(), static_cast<int>(expected.size()));
    for (int i = 0; i < classes.size(); ++i) {
      QCOMPARE(classes[i].toObject()["class"].toString().toStdString(),
               std::string(class_name(expected[static_cast<std::size_t>(i)].cell_class)));
      QCOMPARE(classes[i].toObject()["count"].toInteger(),
               static_cast<qint64>(expected[static_cast<std::size_t>(i)].count));
    }
    const QJsonArray dihedral = j["dihedral_angles"].toObject()["counts"].toArray();
    qint64 angles = 0;
    for (const auto& v : dihedral) angles += v.toInteger();
    QCOMPARE(angles, static_cast<qint64>(6 * m.cell_count()));
  }

  void quality_table_and_cells_csv() {
    test::TempDir dir;
    const std::string path = dir.file("square.msh");
    QCOMPARE(amesh_cli({"generate", "square", "--n", "6", "-o", path.c_str()}).code, 0);
    const std::string csv = dir.file("cells.csv");
    const Run r = amesh_cli({"quality", path.c_str(), "--measure", "min-angle", "--cells", csv.c_str()});
    QCOMPARE(r.code, 0);
    QVERIFY(r.out.contains("worst cell"));
    QVERIFY(r.out.contains("classification"));
    QVERIFY(r.out.contains("dagger"));
    std::ifstream f(csv);
    std::string line;
    int rows = 0;
    std::getline(f, line);
    QVERIFY(line.rfind("cell,region,min-angle,shape", 0) == 0);
    while (std::getline(f, line)) ++rows;
    QCOMPARE(rows, 72);
  }

  // The sample PLCs of flat facets at oblique angles (issue 30's case class): written as .poly,
  // they are the library's house and prism, which amesh mesh then meshes.
  void generate_writes_the_sample_plcs() {
    test::TempDir dir;
    for (const auto& [kind, plc] : {std::pair{"house", house_plc()}, std::pair{"prism", slanted_prism_plc()}}) {
      const std::string path = dir.file(std::string(kind) + ".poly"), out = dir.file(std::string(kind) + ".vtu");
      QCOMPARE(amesh_cli({"generate", kind, "-o", path.c_str()}).code, 0);
      const Plc read = io::read_poly(path);
      QCOMPARE(read.points, plc.points);
      QCOMPARE(read.facets.size(), plc.facets.size());
      QCOMPARE(amesh_cli({"mesh", path.c_str(), "-o", out.c_str(), "--max-volume", "0.01"}).code, 0);
      QVERIFY(io::read_mesh(out).cell_count() > 50);
    }
    QCOMPARE(amesh_cli({"generate", "teapot", "-o", dir.file("t.poly").c_str()}).code, 1);
  }

  void classify_filters() {
    test::TempDir dir;
    const std::string path = dir.file("box.mesh");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "6", "--bad-fraction", "0.3", "-o", path.c_str()}).code, 0);
    const Run r = amesh_cli({"classify", path.c_str(), "--class", "sliver", "--min-degree", "50", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    const Classification c = classify_cells(io::read_mesh(path));
    QCOMPARE(j["selected"].toArray().size(), static_cast<int>(filter_cells(c, {CellClass::Sliver}, 50.0).size()));
    QCOMPARE(amesh_cli({"classify", path.c_str(), "--class", "teapot"}).code, 1);
  }

  // Issue 12.7: killing amesh convert during a write left a truncated file at the target and
  // destroyed the old one. Killed at several moments, the target is the old file or the new one,
  // whole.
  // Issue 12.3: absurd size bounds grew in memory until killed; now refused at once with the
  // estimate, and a mesh passing the budget anyway stops with an error.
  void absurd_size_bounds_are_refused() {
    AMESH_REQUIRE_SHARED_DATA();
    const std::string a = test::shared_file("meshes/pslg2d/A.poly"),
                      example = test::shared_file("meshes/tet/example.poly");
    QElapsedTimer t;
    t.start();
    const Run two = amesh_cli({"mesh", a.c_str(), "-o", "/tmp/never.vtu", "--max-area", "1e-12"});
    QCOMPARE(two.code, 1);
    QVERIFY2(two.err.contains("more than the cell budget of 50000000"), qPrintable(two.err));
    const Run three =
        amesh_cli({"mesh", example.c_str(), "-o", "/tmp/never.vtu", "--engine", "tetgen", "--max-volume", "1e-12"});
    QCOMPARE(three.code, 1);
    QVERIFY(three.err.contains("--max-cells"));
    QVERIFY(t.elapsed() < 20000);
    const Run over = amesh_cli({"mesh", a.c_str(), "-o", "/tmp/never.vtu", "--min-angle", "33", "--max-cells", "50"});
    QCOMPARE(over.code, 2);
    QVERIFY2(over.err.contains("more than the cell budget of 50"), qPrintable(over.err));
    QVERIFY(!QFileInfo::exists("/tmp/never.vtu"));
  }

  // A core error says what is wrong; the CLI adds its remedy in its own terms (flags), once.
  // Issue 28.15: one number parser with ranges for every option (core/numbers.h): no truncation, no
  // hex, no zero that means "no budget", bounds printed short; --to/--from/--format decide the
  // format of a file without an extension.
  void numbers_are_read_one_way_and_formats_override_extensions() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu"), out = dir.file("out.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", box.c_str()}).code, 0);
    const std::vector<std::pair<QStringList, QString>> refused = {
        {{"remesh", box.c_str(), "-o", out.c_str(), "--max-cells", "3.5"}, "--max-cells needs a whole number"},
        {{"remesh", box.c_str(), "-o", out.c_str(), "--max-cells", "1e-320"}, "--max-cells needs a whole number"},
        {{"remesh", box.c_str(), "-o", out.c_str(), "--option", "refinement_passes=0x10"},
         "needs a number, not '0x10'"},
        {{"remesh", box.c_str(), "-o", out.c_str(), "--radius-edge", "0"}, "--radius-edge must be between 1 and"},
        {{"remesh", box.c_str(), "-o", out.c_str(), "--min-angle", "1e308"}, "not 1e+308"},
        {{"refine", box.c_str(), "-o", out.c_str(), "--below", "3.5"}, "at most 1"},
        {{"refine", box.c_str(), "-o", out.c_str(), "--also", "shape=0x1"}, "needs a number"},
        {{"collide", box.c_str(), box.c_str(), "--move", "nan,0,0"}, "is not a number"},
        {{"collide", box.c_str(), box.c_str(), "--move", "1,0,0", "--steps", "200000"}, "between 0 and 100000"},
    };
    for (const auto& [args, message] : refused) {
      const Run r = amesh_cli(args);
      QVERIFY2(r.code == 1 && r.err.contains(message), qPrintable(args.join(' ') + ": " + r.err));
      QVERIFY2(r.err.size() < 4000, "a runaway message");
    }
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_real("inf", "x"));
    QCOMPARE(parse_real("+2.5e1", "x"), 25.0);
    QCOMPARE(parse_whole("1e6", "x"), std::int64_t{1000000});
    QCOMPARE(number_text(1e308), std::string("1e+308"));
    QCOMPARE(number_text(0.1), std::string("0.1"));
    // Files without an extension.
    const std::string bare = dir.file("bare");
    QCOMPARE(amesh_cli({"convert", box.c_str(), bare.c_str(), "--to", "msh"}).code, 0);
    QCOMPARE(amesh_cli({"info", bare.c_str(), "--format", "msh"}).code, 0);
    QCOMPARE(amesh_cli({"convert", bare.c_str(), out.c_str(), "--from", "msh"}).code, 0);
    QCOMPARE(io::read_mesh(out).cell_count(), io::read_mesh(box).cell_count());
    QCOMPARE(amesh_cli({"generate", "box", "-o", dir.file("gen").c_str(), "--to", "vtu"}).code, 0);
    QCOMPARE(amesh_cli({"info", bare.c_str()}).code, 2);  // (without --format: the unknown extension, named)
    // From the adversarial pass: a sweep of countless rows, a sample past the cell budget.
    const std::string pic = dir.file("pic.png");
    QCOMPARE(amesh_cli({"generate", "picture", "-o", pic.c_str()}).code, 0);
    Run r = amesh_cli({"image", pic.c_str(), "--sweep", "0:100:1e-10"});
    QVERIFY2(r.code == 1 && r.err.contains("at most 1000"), qPrintable(r.err));
    r = amesh_cli({"generate", "box", "--n", "300", "-o", out.c_str()});
    QVERIFY2(r.code == 1 && r.err.contains("between 1 and 200"), qPrintable(r.err));
    r = amesh_cli({"remesh", box.c_str(), "-o", out.c_str(), "--max-volume", "1e-320"});
    QVERIFY2(r.code == 1 && r.err.contains("countless cells"), qPrintable(r.err));
  }

  void errors_give_the_remedy_in_cli_terms() {
    test::TempDir dir;
    const std::string a = dir.file("a.vtu"), b = dir.file("b.vtu"), hull = dir.file("hull.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", a.c_str()}).code, 0);
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", b.c_str()}).code, 0);
    QCOMPARE(amesh_cli({"hull", b.c_str(), "-o", hull.c_str()}).code, 0);
    const Run r = amesh_cli({"collide", a.c_str(), hull.c_str()});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("never strictly inside"), qPrintable(r.err));
    QVERIFY2(r.err.contains("--mode overlap") && r.err.contains("amesh remesh"), qPrintable(r.err));
    QCOMPARE(r.err.count("overlap"), 1);  // (the advice once: the core's text has none)
    // The size bound's estimate over the cell budget: the budget's flag.
    const Run m = amesh_cli({"remesh", b.c_str(), "-o", dir.file("r.vtu").c_str(), "--max-volume", "1e-12"});
    QVERIFY(m.code != 0);
    QVERIFY2(m.err.contains("--max-cells"), qPrintable(m.err));
  }

  void hull_and_convert() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtk");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", box.c_str()}).code, 0);
    const std::string surface = dir.file("hull.stl");
    const Run h = amesh_cli({"hull", box.c_str(), "-o", surface.c_str(), "--json"});
    QCOMPARE(h.code, 0);
    const QJsonObject j = json_of(h);
    QCOMPARE(j["faces"].toInt(), 6 * 9 * 2);
    QCOMPARE(j["euler_characteristic"].toInt(), 2);
    QVERIFY(j["closed"].toBool());
    QVERIFY(std::abs(j["mesh_measure"].toDouble() - j["enclosed_measure"].toDouble()) < 1e-12);
    const std::string ply = dir.file("hull.ply");
    QCOMPARE(amesh_cli({"convert", surface.c_str(), ply.c_str(), "--to", "ply-ascii"}).code, 0);
    QCOMPARE(io::read_mesh(ply).cell_count(), std::size_t{108});
    const Run wrong = amesh_cli({"convert", box.c_str(), dir.file("box.off").c_str()});
    QCOMPARE(wrong.code, 2);
    QVERIFY(wrong.err.contains("OFF cannot hold tetrahedra in R^3"));
    const Run interfaces =
        amesh_cli({"hull", box.c_str(), "-o", dir.file("i.vtu").c_str(), "--interfaces", "--no-boundary", "--json"});
    QCOMPARE(json_of(interfaces)["interface_faces"].toInt(), 18);
  }

  void elephant_quality_report() {
    AMESH_REQUIRE_SHARED_DATA();
    const std::string path = test::shared_file("meshes/tet/elephant.1.ele");
    const Run r = amesh_cli({"quality", path.c_str()});
    QCOMPARE(r.code, 0);
    QVERIFY(r.out.contains("8284 tetrahedra"));
    QVERIFY(r.out.contains("distribution of shape"));
    QVERIFY(r.out.contains("worst cell"));
    QVERIFY(r.out.contains("sliver"));
    const Mesh m = io::read_mesh(path);
    const QualitySummary s = quality_summary(cell_quality(m), QualityMeasure::Shape);
    QVERIFY(r.out.contains(QString("(cell %1)").arg(s.worst_cell)));
    const Run info = amesh_cli({"info", test::shared_file("meshes/tet/example.poly").c_str(), "--json"});
    QCOMPARE(json_of(info)["regions"].toInt(), 2);
  }

  // The studio-flow issue's CLI defects: one column per quantity, one region is no region to keep,
  // an input the engine cannot take is an input error, the hull report, the progress line.
  void cells_csv_has_one_column_per_quantity() {
    test::TempDir dir;
    const std::string path = dir.file("square.vtu");
    QCOMPARE(amesh_cli({"generate", "square", "--n", "4", "-o", path.c_str()}).code, 0);
    const std::string csv = dir.file("cells.csv");
    QCOMPARE(amesh_cli({"quality", path.c_str(), "--cells", csv.c_str()}).code, 0);
    std::ifstream f(csv);
    std::string header;
    std::getline(f, header);
    QCOMPARE(QString::fromStdString(header), QString("cell,region,shape,min_angle,max_angle,class,degree,degenerate"));
    std::string row;
    std::getline(f, row);
    QCOMPARE(QString::fromStdString(row).split(',').size(), 8);
  }

  void hull_reports_genus_and_manifoldness() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", box.c_str()}).code, 0);
    const QJsonObject j = json_of(amesh_cli({"hull", box.c_str(), "-o", dir.file("h.off").c_str(), "--json"}));
    QVERIFY(j["closed"].toBool() && j["manifold"].toBool());
    QCOMPARE(j["components"].toInt(), 1);
    QCOMPARE(j["genus"].toInt(), 0);
    QVERIFY(std::abs(j["area"].toDouble() - 6.0) < 1e-9);
  }

  void progress_line_on_a_terminal_only() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "4", "-o", box.c_str()}).code, 0);
    // Through a pseudo-terminal (script(1)): the line shows and is cleared before the output.
    auto through_tty = [&](const QString& extra) {
      QProcess p;
      p.start("script",
              {"-qec", QStringLiteral("%1 quality %2 %3").arg(AMESH_BINARY, QString::fromStdString(box), extra),
               "/dev/null"});
      p.waitForFinished(60000);
      return QString::fromUtf8(p.readAllStandardOutput());
    };
    const QString shown = through_tty("");
    QVERIFY2(shown.contains("amesh: reading box.vtu") && shown.contains("\033[K") && shown.contains("cells"),
             qPrintable(shown));
    const QString quiet = through_tty("--quiet");
    QVERIFY2(!quiet.contains("amesh: reading") && quiet.contains("cells"), qPrintable(quiet));
    // Not a terminal: nothing on stderr.
    const Run piped = amesh_cli({"quality", box.c_str()});
    QCOMPARE(piped.code, 0);
    QVERIFY2(piped.err.isEmpty(), qPrintable(piped.err));
  }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
