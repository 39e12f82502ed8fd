// The meshing commands of amesh run as a user runs them: image, refine, collide, mesh and remesh,
// their JSON against the core library and their refusals. (Split from test_cli.)
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QRegularExpression>

#include <algorithm>
#include <fstream>

#include "core/classify.h"
#include "core/collision/collision.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"
#include "cli_support.h"

using namespace amesh;
using namespace amesh::test;

class TestCliMeshing : public QObject {
  Q_OBJECT
 private slots:
  void image_command() {
    test::TempDir dir;
    const QString picture = QString::fromStdString(dir.file("shapes.png"));
    QCOMPARE(amesh_cli({"generate", "picture", "-o", picture}).code, 0);
    const QString out = QString::fromStdString(dir.file("shapes.vtu"));
    const QString mask = QString::fromStdString(dir.file("mask.png"));
    const Run r = amesh_cli({"image", picture, "-o", out, "--mode", "holes", "--mask", mask, "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    QCOMPARE(j["width"].toInt(), 320);
    QVERIFY(j["vertices"].toInteger() > 100);
    QVERIFY(j["psnr_db"].toDouble() > 30);
    const Mesh m = io::read_mesh(out.toStdString());
    QCOMPARE(static_cast<qint64>(m.vertex_count()), j["vertices"].toInteger());
    QVERIFY(m.find_vertex_attribute("color") && m.find_cell_attribute("color"));
    QVERIFY(QFileInfo::exists(mask));
    const Run sweep = amesh_cli({"image", picture, "--sweep", "4:10:2", "--csv"});
    QCOMPARE(sweep.code, 0);
    QCOMPARE(sweep.out.trimmed().split('\n').size(), 5);  // header + 4 thresholds
    const Run render = amesh_cli({"render", out, "-o", QString::fromStdString(dir.file("r.png")), "--size", "200"});
    QCOMPARE(render.code, 0);
    // Bad input: exit 1 for bad options, 2 for bad files, with a message saying what is wrong.
    const Run threshold = amesh_cli({"image", picture, "-o", out, "--threshold", "150"});
    QCOMPARE(threshold.code, 1);
    QVERIFY2(threshold.err.contains("--threshold"), qPrintable(threshold.err));
    QCOMPARE(amesh_cli({"image", picture, "-o", out, "--threshold", "-1"}).code, 1);
    const Run colour = amesh_cli({"image", picture, "-o", out, "--ignore", "red"});
    QCOMPARE(colour.code, 1);
    QVERIFY2(colour.err.contains("ignore layer 'red'"), qPrintable(colour.err));
    {
      std::ofstream f(dir.file("corrupt.png"), std::ios::binary);
      f << "\x89PNG\r\n\x1a\n" << std::string(32, 'x');
    }
    const Run corrupt = amesh_cli({"image", QString::fromStdString(dir.file("corrupt.png")), "-o", out});
    QCOMPARE(corrupt.code, 2);
    QVERIFY2(corrupt.err.contains("corrupt.png"), qPrintable(corrupt.err));
    const Run none = amesh_cli({"image", picture, "-o", out, "--ignore", "#000000~100%"});
    QCOMPARE(none.code, 2);
    QVERIFY2(none.err.contains("every pixel is ignored"), qPrintable(none.err));

    // The error-driven strategy: a budget met exactly, the report naming the strategy and the colours,
    // the written colours the ones the PSNR was computed with (same mesh as the library's).
    const Run error = amesh_cli({"image", picture, "-o", out, "--strategy", "error", "--vertices", "900", "--json"});
    QCOMPARE(error.code, 0);
    const QJsonObject e = json_of(error);
    QCOMPARE(e["strategy"].toString(), QString("error"));
    QCOMPARE(e["vertex_colours"].toString(), QString("fitted"));
    QCOMPARE(e["vertex_budget"].toInteger(), 900);
    QCOMPARE(e["vertices"].toInteger(), 900);
    const Mesh em = io::read_mesh(out.toStdString());
    image::ImageMeshParams ep;
    ep.strategy = image::Strategy::Error;
    ep.vertices = 900;
    const image::ImageMeshResult lib = image::mesh_image(io::read_image(picture.toStdString()), ep);
    QVERIFY(em.points == lib.mesh.points);
    QVERIFY(em.cells == lib.mesh.cells);
    QCOMPARE(e["psnr_db"].toDouble(), lib.report.fidelity.psnr_db);
    const Run target = amesh_cli({"image", picture, "-o", out, "--strategy", "error", "--psnr", "30", "--json"});
    QCOMPARE(target.code, 0);
    QVERIFY(json_of(target)["psnr_db"].toDouble() >= 30);
    // The picture's outline needs 588 vertices: smaller budgets become that one row.
    const Run rd = amesh_cli({"image", picture, "--strategy", "error", "--sweep-vertices", "100:3200:x2", "--csv"});
    QCOMPARE(rd.code, 0);
    const QStringList rows = rd.out.trimmed().split('\n');
    QCOMPARE(rows.size(), 5);  // header + 588, 800, 1600, 3200
    QVERIFY(rows[0].startsWith("vertices_budget,vertices,"));
    QVERIFY(rows[1].startsWith("588,588,"));
    QVERIFY(rows[4].startsWith("3200,3200,"));
    for (const QStringList& wrong : {QStringList{"--vertices", "100"}, QStringList{"--strategy", "error"},
                                     QStringList{"--strategy", "error", "--vertices", "100", "--psnr", "30"},
                                     QStringList{"--strategy", "error", "--threshold", "4", "--vertices", "100"},
                                     QStringList{"--strategy", "greedy", "--vertices", "100"}}) {
      const Run bad = amesh_cli(QStringList{"image", picture, "-o", out} + wrong);
      QVERIFY2(bad.code == 1 && !bad.err.isEmpty(), qPrintable(wrong.join(' ') + ": " + bad.err));
    }
    const Run small =
        amesh_cli({"image", picture, "-o", out, "--strategy", "error", "--vertices", "5", "--mode", "holes"});
    QCOMPARE(small.code, 2);
    QVERIFY2(small.err.contains("the boundary needs"), qPrintable(small.err));
  }

  // Issue 27 item 4: the boundary's angle bound is spoken of under an angle target only (a shape
  // target ended with "the boundary allows a minimum dihedral angle of 61.1 at most").
  void refine_speaks_of_the_targets_measure() {
    const std::string box = std::string(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh";
    test::TempDir dir;
    const std::string out = dir.file("r.vtu");
    const Run shape = amesh_cli({"refine", box.c_str(), "-o", out.c_str(), "--below", "0.99", "--max-iterations", "2"});
    QCOMPARE(shape.code, 0);
    QVERIFY2(shape.out.contains("allows at best shape"), qPrintable(shape.out));
    QVERIFY2(!shape.out.contains("angle of at most"), qPrintable(shape.out));
    const Run angle = amesh_cli({"refine", box.c_str(), "-o", out.c_str(), "--measure", "min-dihedral", "--below", "60",
                                 "--max-iterations", "2"});
    QCOMPARE(angle.code, 0);
    QVERIFY2(angle.out.contains("minimum dihedral angle of at most"), qPrintable(angle.out));
  }

  void refine_command() {
    test::TempDir dir;
    const std::string in = dir.file("box.vtu"), out = dir.file("refined.vtu"), history = dir.file("h.csv");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "6", "--bad-fraction", "0.2", "-o", in.c_str()}).code, 0);
    const Run r = amesh_cli(
        {"refine", in.c_str(), "-o", out.c_str(), "--json", "--history", history.c_str(), "--strategy", "improve"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    QVERIFY(j["changed"].toBool());
    const Mesh input = io::read_mesh(in), refined = io::read_mesh(out);
    const double before = quality_summary(cell_quality(input), QualityMeasure::Shape).worst;
    const double after = quality_summary(cell_quality(refined), QualityMeasure::Shape).worst;
    QCOMPARE(j["before"].toObject()["worst"].toDouble(), before);
    QCOMPARE(j["after"].toObject()["worst"].toDouble(), after);
    QVERIFY(after > before);
    QCOMPARE(j["after"].toObject()["cells"].toInt(), static_cast<int>(refined.cell_count()));
    // The same mesh as the core with the same parameters.
    refine::RefineParams params;
    params.strategy = refine::Strategy::Improve;
    const refine::RefineResult core = refine::refine(input, params);
    QCOMPARE(refined.cell_count(), core.mesh.cell_count());
    QCOMPARE(j["history"].toArray().size(), static_cast<int>(core.history.size()));
    // The history file: a header and one row per iteration.
    std::ifstream h(history);
    std::string header;
    std::getline(h, header);
    QVERIFY2(header.rfind("iteration,worst,below,cells,vertices,seconds,operations,round,wedge", 0) == 0,
             header.c_str());
    int rows = 0;
    for (std::string line; std::getline(h, line);) ++rows;
    QCOMPARE(rows, static_cast<int>(core.history.size()));
    // The table and its reason.
    const Run table = amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--class", "sliver,cap", "--min-degree", "60",
                                 "--boundary", "shape"});
    QCOMPARE(table.code, 0);
    QVERIFY(table.out.contains("missing the target"));
    QVERIFY(table.out.contains("sliver"));
    // Usage errors exit 1, input errors 2 with the file named.
    QCOMPARE(amesh_cli({"refine", in.c_str()}).code, 1);
    QCOMPARE(amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--boundary", "loose"}).code, 1);
    QCOMPARE(amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--below", "0.3", "--class", "sliver"}).code, 1);
    QCOMPARE(amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--class", "blob"}).code, 1);
    QCOMPARE(amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--min-degree", "50"}).code, 1);
    // Further bounds: the table names them and the relative worst, the history has its column,
    // the JSON lists them; malformed ones are usage errors.
    const Run also =
        amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--measure", "min-dihedral", "--below", "20", "--also",
                   "max-dihedral=150,shape=0.2", "--history", history.c_str(), "--strategy", "improve"});
    QCOMPARE(also.code, 0);
    QVERIFY2(also.out.contains("min-angle below 20, or max-angle above 150, or shape below 0.2"), qPrintable(also.out));
    QVERIFY(also.out.contains("worst relative"));
    std::ifstream ha(history);
    std::getline(ha, header);
    QVERIFY2(header.rfind("iteration,worst,relative,below,", 0) == 0, header.c_str());
    const Mesh bounded = io::read_mesh(out);
    QVERIFY(quality_summary(cell_quality(bounded, QualityMeasure::Shape), QualityMeasure::Shape).worst >=
            quality_summary(cell_quality(input, QualityMeasure::Shape), QualityMeasure::Shape).worst);
    const QJsonObject ja = json_of(amesh_cli(
        {"refine", in.c_str(), "-o", out.c_str(), "--also", "min-dihedral=10", "--json", "--strategy", "improve"}));
    QCOMPARE(ja["also"].toArray().size(), 1);
    QCOMPARE(ja["also"].toArray()[0].toObject()["measure"].toString(), QString("min-angle"));
    QVERIFY(ja["history"].toArray()[0].toObject().contains("relative"));
    // (shape=0.3 beside the default shape target repeats the target's measure.)
    for (const char* bad : {"shape", "shape=x", "blob=3", "max-dihedral=190", "min-angle=0", "shape=0.3"}) {
      const Run e = amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--also", bad});
      QVERIFY2(e.code == 1, bad);
      QVERIFY2(!e.err.isEmpty(), bad);
    }
    QCOMPARE(amesh_cli({"refine", in.c_str(), "-o", out.c_str(), "--also", "shape=0.3", "--class", "sliver"}).code, 1);
    const std::string surface = dir.file("hull.stl");
    QCOMPARE(amesh_cli({"hull", in.c_str(), "-o", surface.c_str()}).code, 0);
    const Run s = amesh_cli({"refine", surface.c_str(), "-o", out.c_str()});
    QCOMPARE(s.code, 2);
    QVERIFY2(s.err.contains("hull.stl: refinement needs triangles in the plane or tetrahedra"), qPrintable(s.err));
    // A flipped mesh: noted by quality, refined as its mirror.
    Mesh flipped = input;
    flip_cells(flipped);
    const std::string f = dir.file("flipped.vtu");
    io::write_mesh(flipped, f);
    const Run q = amesh_cli({"quality", f.c_str()});
    QVERIFY(q.out.contains("consistently flipped"));
    QVERIFY(!q.out.contains("min    -"));
    QCOMPARE(amesh_cli({"refine", f.c_str(), "-o", out.c_str()}).code, 0);
    QVERIFY(count_orientations(io::read_mesh(out)).consistently_flipped());
  }

  void collide_command() {
    test::TempDir dir;
    const std::string a = dir.file("a.vtu"), b = dir.file("b.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "8", "-o", a.c_str()}).code, 0);
    QCOMPARE(amesh_cli({"generate", "box", "--n", "4", "--seed", "3", "-o", b.c_str()}).code, 0);
    const std::string out = dir.file("free.vtu");
    const Run r = amesh_cli({"collide", a.c_str(), b.c_str(), "-o", out.c_str(), "--move", "0.6,0.5,0.4", "--rotate",
                             "30", "--steps", "4", "--step", "2", "--json", "--frames",
                             dir.file("f/frame_%02d.png").c_str(), "--size", "120"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    QCOMPARE(j["steps"].toArray().size(), 5);
    // The CLI's count at step 2 is the core's on the same placement.
    const Mesh ma = io::read_mesh(a), mb = io::read_mesh(b);
    collision::Path path;
    path.move = {0.6, 0.5, 0.4};
    path.degrees = 30;
    path.pivot = {0.5, 0.5, 0.5};
    path.steps = 4;
    const auto expected = collision::brute_force(ma, mb, {collision::Mode::Vertex, false}, path.at_step(2));
    QCOMPARE(j["steps"].toArray()[2].toObject()["tagged"].toInt(), static_cast<int>(expected.tagged_count));
    QCOMPARE(io::read_mesh(out).cell_count(), ma.cell_count() - expected.tagged_count);
    QCOMPARE(j["output_cells"].toInt(), static_cast<int>(ma.cell_count() - expected.tagged_count));
    QVERIFY(QFileInfo::exists(QString::fromStdString(dir.file("f/frame_04.png"))));
    // Overlap mode reports what the vertex test misses; CSV has one row per step.
    const Run o =
        amesh_cli({"collide", a.c_str(), b.c_str(), "--mode", "overlap", "--move", "0.6,0.5,0.4", "--steps", "2"});
    QCOMPARE(o.code, 0);
    QVERIFY(o.out.contains("found only by the overlap test"));
    const Run csv = amesh_cli({"collide", a.c_str(), b.c_str(), "--move", "0.6,0,0", "--steps", "3", "--csv"});
    QCOMPARE(csv.out.count('\n'), 5);
    QVERIFY(csv.out.startsWith("step,t,tagged,involved,vertices_inside,vertex_rule,seconds\n"));
    // Usage errors (exit 1) and a surface B in vertex mode (exit 2, with the reason).
    QCOMPARE(amesh_cli({"collide", a.c_str(), b.c_str(), "--move", "1,x"}).code, 1);
    QCOMPARE(amesh_cli({"collide", a.c_str(), b.c_str(), "--frames", "frame.png", "--move", "1,0"}).code, 1);
    QCOMPARE(amesh_cli({"collide", a.c_str(), b.c_str(), "--steps", "3"}).code, 1);
    const std::string hull = dir.file("b.stl");
    QCOMPARE(amesh_cli({"hull", b.c_str(), "-o", hull.c_str()}).code, 0);
    const Run surface = amesh_cli({"collide", a.c_str(), hull.c_str()});
    QCOMPARE(surface.code, 2);
    QVERIFY(surface.err.contains("vertex mode needs a mesh B that fills its space"));
    QCOMPARE(amesh_cli({"collide", a.c_str(), hull.c_str(), "--mode", "overlap"}).code, 0);
    // amesh render draws a 3D mesh.
    QCOMPARE(amesh_cli({"render", a.c_str(), "-o", dir.file("a.png").c_str(), "--size", "100"}).code, 0);
  }

  void mesh_and_remesh() {
    AMESH_REQUIRE_SHARED_DATA();
    test::TempDir dir;
    const std::string a = dir.file("A.vtu");
    const Run r = amesh_cli(
        {"mesh", test::shared_file("meshes/pslg2d/A.poly").c_str(), "-o", a.c_str(), "--min-angle", "20.7", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = json_of(r);
    QCOMPARE(j["engine"].toString(), QString("cgal2d"));
    QVERIFY(j["min_angle"].toDouble() >= 20.7);
    QCOMPARE(static_cast<std::size_t>(j["cells"].toInt()), io::read_mesh(a).cell_count());
    // A plane mesh remeshed by a 2D engine (cgal2d by default), its area kept; 3D bounds refused.
    const std::string a2 = dir.file("A2.vtu");
    for (const char* engine : {"cgal2d", "gmsh2d", "netgen2d"}) {
      const Run re = amesh_cli({"remesh", a.c_str(), "-o", a2.c_str(), "--engine", engine, "--max-area", "0.001"});
      QVERIFY2(re.code == 0, qPrintable(re.err));
      QVERIFY(std::abs(total_measure(io::read_mesh(a2)) - total_measure(io::read_mesh(a))) <
              1e-9 * total_measure(io::read_mesh(a)));
      QVERIFY(io::read_mesh(a2).cell_count() > io::read_mesh(a).cell_count());
    }
    QVERIFY(amesh_cli({"remesh", a.c_str(), "-o", a2.c_str()}).out.contains("cgal2d"));
    QCOMPARE(amesh_cli({"remesh", a.c_str(), "-o", a2.c_str(), "--max-volume", "1"}).code, 1);
    // A mesh given to mesh: the command that meshes it named, not a parse error on its first line.
    const Run off = amesh_cli({"mesh", test::shared_file("meshes/surface/elephant.off").c_str(), "-o", a.c_str()});
    QCOMPARE(off.code, 1);
    QVERIFY2(off.err.contains("is a mesh: amesh remesh"), qPrintable(off.err));
    const std::string ex = dir.file("example.mesh");
    const Run t = amesh_cli({"mesh", test::shared_file("meshes/tet/example.poly").c_str(), "-o", ex.c_str()});
    QCOMPARE(t.code, 0);
    QVERIFY(t.out.contains("tetgen: tetrahedralize(\"pzQAa\")"));
    // Remeshing a mesh with regions keeps them.
    const std::string again = dir.file("again.vtu");
    const Run rr = amesh_cli({"remesh", ex.c_str(), "-o", again.c_str(), "--radius-edge", "2", "--json"});
    QCOMPARE(rr.code, 0);
    QCOMPARE(json_of(rr)["regions"].toObject().keys(), QStringList({"10", "20"}));
    // Usage errors (1) and engine failures (2).
    QCOMPARE(
        amesh_cli({"mesh", test::shared_file("meshes/pslg2d/A.poly").c_str(), "-o", a.c_str(), "--engine", "mmg"}).code,
        1);
    // An engine that cannot take the input: an input error (2) with the reason.
    const Run flat =
        amesh_cli({"mesh", test::shared_file("meshes/pslg2d/A.poly").c_str(), "-o", a.c_str(), "--engine", "gmsh"});
    QCOMPARE(flat.code, 2);
    QVERIFY2(flat.err.contains("cannot mesh a 2D input"), qPrintable(flat.err));
    QCOMPARE(
        amesh_cli({"mesh", test::shared_file("meshes/pslg2d/A.poly").c_str(), "-o", a.c_str(), "--max-volume", "1"})
            .code,
        1);
    QCOMPARE(amesh_cli({"remesh", ex.c_str(), "-o", again.c_str(), "--engine", "cgal3d", "--option", "teapot=1"}).code,
             1);
    const Run cow =
        amesh_cli({"remesh", test::shared_file("meshes/surface/cow.off").c_str(), "-o", dir.file("cow.vtu").c_str()});
    QCOMPARE(cow.code, 2);
    QVERIFY2(cow.err.contains("tetgen"), qPrintable(cow.err));
  }

  // amesh compare-engines: the table, JSON and CSV agree with the library's rows; --save writes
  // each engine's mesh; refusals are rows, usage errors exit 1.
  void compare_engines_command() {
    AMESH_REQUIRE_SHARED_DATA();
    test::TempDir dir;
    const std::string surface = test::shared_file("meshes/surface/part1_netgen.stl");
#if defined(__SANITIZE_ADDRESS__)
    // (HXT needs the plugin opened with its own symbols first, which AddressSanitizer refuses:
    // without it Gmsh's bundled TetGen is replaced by the worker's and HXT can crash.)
    const char* gmsh_option = "gmsh:threads=1";
#else
    const char* gmsh_option = "gmsh:algorithm=10";
#endif
    const Run json = amesh_cli({"compare-engines", surface.c_str(), "--engines", "tetgen,netgen,gmsh", "--option",
                                gmsh_option, "--save", dir.file("").c_str(), "--json"});
    QVERIFY2(json.code == 0, qPrintable(json.err));
    const QJsonArray rows = json_of(json)["engines"].toArray();
    QCOMPARE(rows.size(), 3);
    for (const auto& v : rows) {
      const QJsonObject row = v.toObject();
      QCOMPARE(row["outcome"].toString(), QString("meshed"));
      const Mesh saved = io::read_mesh(dir.file("part1_netgen-" + row["engine"].toString().toStdString() + ".vtu"));
      QCOMPARE(static_cast<qint64>(saved.cell_count()), row["cells"].toInteger());
      QVERIFY(row["min_dihedral"].toDouble() > 0);
      QVERIFY(row["peak_bytes"].toInteger() > 0);
    }
#if !defined(__SANITIZE_ADDRESS__)
    QVERIFY(rows[2].toObject()["options"].toString().contains("HXT"));
#endif
    const Run csv =
        amesh_cli({"compare-engines", surface.c_str(), "--engines", "tetgen,netgen", "--radius-edge", "2", "--csv"});
    QCOMPARE(csv.code, 0);
    const QStringList lines = csv.out.trimmed().split('\n');
    QCOMPARE(lines.size(), 3);
    QVERIFY(lines[1].startsWith("tetgen,meshed,"));
    QVERIFY2(lines[2].startsWith("netgen,refused,") && lines[2].contains("radius-edge"), qPrintable(lines[2]));
    const Run text = amesh_cli({"compare-engines", surface.c_str(), "--engines", "netgen", "--radius-edge", "2"});
    QCOMPARE(text.code, 2);  // no engine meshed it
    QVERIFY(text.out.contains("refused: engine netgen cannot bound the radius-edge ratio"));
    QCOMPARE(amesh_cli({"compare-engines", surface.c_str(), "--engines", "mmg"}).code, 1);
    QCOMPARE(amesh_cli({"compare-engines", surface.c_str(), "--option", "gmsh-algorithm=10"}).code, 1);
    QCOMPARE(amesh_cli({"compare-engines", surface.c_str(), "--json", "--csv"}).code, 1);
    QCOMPARE(amesh_cli({"compare-engines", surface.c_str(), "--option", "gmsh:algoritm=10"}).code, 1);  // a typo
    QCOMPARE(
        amesh_cli({"compare-engines", surface.c_str(), "--engines", "tetgen", "--option", "gmsh:algorithm=10"}).code,
        1);  // an engine that does not run
    QCOMPARE(amesh_cli({"compare-engines", surface.c_str(), "--engines", "tetgen,tetgen"}).code, 1);
  }

  void remesh_takes_one_region_and_refuses_inputs_with_a_reason() {
    test::TempDir dir;
    const std::string box = dir.file("box.vtu");
    QCOMPARE(amesh_cli({"generate", "box", "--n", "3", "-o", box.c_str()}).code, 0);
    // No regions (one region): cgal3d takes it.
    Mesh m = io::read_mesh(box);
    m.regions.clear();
    const std::string none = dir.file("none.vtu");
    io::write_mesh(m, none);
    const QStringList fast{"--engine", "cgal3d",   "--option", "perturb=0", "--option",
                           "exude=0",  "--option", "lloyd=0",  "--option",  "odt=0"};
    const Run one = amesh_cli(QStringList{"remesh", QString::fromStdString(none), "-o",
                                          QString::fromStdString(dir.file("one.vtu")), "--json"} +
                              fast);
    QVERIFY2(one.code == 0, qPrintable(one.err));
    const Mesh result = io::read_mesh(dir.file("one.vtu"));
    QCOMPARE(result.cell_dimension, 3);
    QVERIFY(!result.has_regions());
    // Two regions: an input error with the reason, exit 2, no usage text.
    const std::string two = dir.file("two.vtu");
    m.regions.assign(m.cell_count(), 0);
    for (std::size_t c = 0; c < m.cell_count(); ++c) m.regions[c] = cell_barycentre(m, c)[0] < 0.5 ? 1 : 2;
    io::write_mesh(m, two);
    const Run refused = amesh_cli({"remesh", two.c_str(), "-o", dir.file("x.vtu").c_str(), "--engine", "cgal3d"});
    QCOMPARE(refused.code, 2);
    QVERIFY2(refused.err.contains("cannot keep regions") && !refused.err.contains("usage:"), qPrintable(refused.err));
    // One region id other than 0 comes back on every cell.
    m.regions.assign(m.cell_count(), 7);
    io::write_mesh(m, two);
    QCOMPARE(amesh_cli(QStringList{"remesh", QString::fromStdString(two), "-o",
                                   QString::fromStdString(dir.file("seven.vtu"))} +
                       fast)
                 .code,
             0);
    const Mesh seven = io::read_mesh(dir.file("seven.vtu"));
    QVERIFY(seven.has_regions());
    QVERIFY(std::all_of(seven.regions.begin(), seven.regions.end(), [](Index r) { return r == 7; }));
  }
};

QTEST_GUILESS_MAIN(TestCliMeshing)
#include "test_cli_meshing.moc"
