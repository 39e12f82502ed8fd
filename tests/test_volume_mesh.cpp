// 3D images to tetrahedra (core/volume/volume_mesher.h): the label selection, the cgal method on
// synthetic volumes with known volumes (a ball inside a block, two blocks meeting at a plane, a
// grey ball), the fidelity measures themselves on a mesh of known geometry, and `amesh volume`
// against the library.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>

#include <cmath>
#include <mutex>
#include <numbers>
#include <set>

#include "core/errors.h"
#include "core/evaluation.h"
#include "core/io/mesh_io.h"
#include "core/io/volume_io.h"
#include "core/progress.h"
#include "core/sample_meshes.h"
#include "core/topology.h"
#include "core/volume/volume_mesher.h"
#include "test_support.h"
#include "volume_test_support.h"

using namespace amesh;
using volume::Volume;
using volume::VoxelType;

namespace {

// 32^3 voxels of size 0.5: label 1 a ball of radius 5 about the centre, label 2 the block x >= 12
// (outside the ball), label 7 one voxel; the rest 0.
Volume ball_and_block() {
  Volume v = volume::make_volume({32, 32, 32}, VoxelType::U8);
  v.spacing = {0.5, 0.5, 0.5};
  v.origin = {-8, -8, -8};
  v.source = "ball_and_block";
  for (std::int64_t k = 0; k < 32; ++k)
    for (std::int64_t j = 0; j < 32; ++j)
      for (std::int64_t i = 0; i < 32; ++i) {
        const double x = -8 + 0.5 * static_cast<double>(i), y = -8 + 0.5 * static_cast<double>(j),
                     z = -8 + 0.5 * static_cast<double>(k);
        std::uint8_t label = 0;
        if (x * x + y * y + z * z <= 25) label = 1;
        if (i >= 24 && i <= 29 && j >= 4 && j <= 27 && k >= 4 && k <= 27) label = 2;
        v.bytes[v.index(i, j, k)] = label;
      }
  v.bytes[v.index(2, 2, 2)] = 7;
  return v;
}

}  // namespace

class TestVolumeMesh : public QObject {
  Q_OBJECT

 private slots:
  void label_selection() {
    const Volume v = ball_and_block();
    volume::LabelSelection s;
    volume::PreparedLabels p = volume::prepare_labels(v, s);
    QCOMPARE(p.label_of.size(), std::size_t{3});  // 1, 2, 7
    QCOMPARE(p.image.at(16, 16, 16), 1.0);
    QCOMPARE(p.image.at(26, 16, 16), 2.0);
    s.ignore = {7};
    s.merge = {{2, 1}};
    p = volume::prepare_labels(v, s);
    QCOMPARE(p.label_of.size(), std::size_t{1});
    QCOMPARE(p.image.at(26, 16, 16), p.image.at(16, 16, 16));
    QCOMPARE(p.image.at(2, 2, 2), 0.0);
    // The background may be another label: label 0 is then meshed, under a free code.
    s = {};
    s.background = 2;
    s.keep = {0};
    p = volume::prepare_labels(v, s);
    QCOMPARE(p.label_of.size(), std::size_t{1});
    QCOMPARE(p.label_of.begin()->second, std::int64_t{0});
    QVERIFY(p.image.at(0, 0, 0) != 0.0);
    QCOMPARE(p.image.at(26, 16, 16), 0.0);
    QCOMPARE(p.image.at(16, 16, 16), 0.0);
    // Errors name the labels there are.
    s = {};
    s.keep = {5};
    try {
      (void)volume::prepare_labels(v, s);
      QFAIL("a missing label was accepted");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("label 5 is not in the image (its labels: 0, 1, 2, 7)") != std::string::npos,
               e.what());
    }
    Volume grey = volume::make_volume({4, 4, 4}, VoxelType::F32);
    grey.source = "grey";
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::prepare_labels(grey, {}));
  }

  // The measures on a mesh whose overlap with the image is known: the generated unit box (its
  // cells in two regions split at x = 0.5) against an image of the same box and split.
  void fidelity_measures_a_known_mesh() {
    BoxSampleParams b;
    b.nx = b.ny = b.nz = 4;
    b.jitter = 0;
    b.bad_fraction = 0;
    b.two_regions = true;  // region 1 for x < 0.5, region 2 beyond
    const Mesh box = box_tetrahedra(b);
    // Voxel centres at 0.05, 0.15, ..., 0.95 inside, and one layer outside at -0.05 and 1.05.
    Volume v = volume::make_volume({12, 12, 12}, VoxelType::U8);
    v.spacing = {0.1, 0.1, 0.1};
    v.origin = {-0.05, -0.05, -0.05};
    for (std::int64_t k = 1; k <= 10; ++k)
      for (std::int64_t j = 1; j <= 10; ++j)
        for (std::int64_t i = 1; i <= 10; ++i) v.bytes[v.index(i, j, k)] = i <= 5 ? 1 : 2;
    std::size_t outside = 99;
    const auto f = volume::label_fidelity(v, box, &outside);
    QCOMPARE(outside, std::size_t{0});
    const auto* one = test::find_label(f, 1);
    const auto* two = test::find_label(f, 2);
    QVERIFY(one && two);
    QCOMPARE(one->voxels, std::size_t{500});
    QVERIFY(std::abs(one->voxel_volume - 0.5) < 1e-12);
    QVERIFY(std::abs(one->mesh_volume + two->mesh_volume - 1.0) < 1e-12);
    // The mesh is the image: no volume error, every voxel centre in a cell of its label.
    QVERIFY(std::abs(one->relative_error) < 1e-12 && std::abs(two->relative_error) < 1e-12);
    QCOMPARE(one->dice, 1.0);
    QCOMPARE(two->dice, 1.0);
    QCOMPARE(one->probed + two->probed, std::size_t{1000});
    // Its interfaces (the hull and the plane x = 0.5) lie on the image's voxel faces.
    const volume::InterfaceDistance d = volume::interface_distance(v, box);
    QVERIFY(d.faces > 0 && d.samples == 7 * d.faces);
    QVERIFY2(d.max < 1e-9, qPrintable(QString::number(d.max)));
    // Moved by 0.15 along x (1.5 voxels): the faces across x are 1.5 voxels off, the others not.
    Mesh moved = box;
    for (std::size_t p = 0; p < moved.vertex_count(); ++p) moved.points[3 * p] += 0.15;
    const volume::InterfaceDistance off = volume::interface_distance(v, moved);
    QVERIFY2(std::abs(off.max - 1.5) < 1e-9, qPrintable(QString::number(off.max)));
    QCOMPARE(off.beyond_radius, std::size_t{0});
  }

  void cgal_meshes_labels_with_their_volumes() {
    const Volume v = ball_and_block();
    volume::VolumeMeshParams p;
    p.labels.ignore = {7};
    p.facet_size = 1.0;
    p.facet_distance = 0.15;
    p.cell_size = 1.0;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    QVERIFY(r.mesh.cell_count() > 1000);
    std::set<Index> regions(r.mesh.regions.begin(), r.mesh.regions.end());
    QCOMPARE(regions, (std::set<Index>{1, 2}));
    const auto* ball = test::find_label(r.report.labels, 1);
    const auto* block = test::find_label(r.report.labels, 2);
    QVERIFY(ball && block);
    QVERIFY(!test::find_label(r.report.labels, 7));
    // The ball's voxels: 4/3 pi 5^3 = 523.6 in the limit; its mesh within 5 % of its voxels.
    QVERIFY2(std::abs(ball->relative_error) < 0.05, qPrintable(QString::number(ball->relative_error)));
    QVERIFY2(std::abs(block->relative_error) < 0.05, qPrintable(QString::number(block->relative_error)));
    QVERIFY2(ball->dice > 0.93 && block->dice > 0.93, qPrintable(QString("%1 %2").arg(ball->dice).arg(block->dice)));
    QVERIFY(std::abs(ball->voxel_volume - 4.0 / 3.0 * std::numbers::pi * 125) < 0.05 * 523.6);
    // Every cell inside one label: its centre's voxel holds the cell's region.
    std::size_t agree = 0;
    for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) {
      double x[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d)
          x[d] += r.mesh.points[3 * static_cast<std::size_t>(r.mesh.cells[4 * c + static_cast<std::size_t>(k)]) +
                                static_cast<std::size_t>(d)] /
                  4;
      const auto i = std::lround((x[0] + 8) / 0.5), j = std::lround((x[1] + 8) / 0.5),
                 k = std::lround((x[2] + 8) / 0.5);
      agree += v.at(i, j, k) == static_cast<double>(r.mesh.regions[c]);
    }
    QVERIFY2(static_cast<double>(agree) > 0.95 * static_cast<double>(r.mesh.cell_count()),
             qPrintable(QString("%1 of %2").arg(agree).arg(r.mesh.cell_count())));
    // Merging: one region.
    p.labels.merge = {{2, 1}};
    const volume::VolumeMeshResult merged = volume::mesh_volume(v, p);
    QCOMPARE(std::set<Index>(merged.mesh.regions.begin(), merged.mesh.regions.end()), std::set<Index>{1});
  }

  // The progress bar: determinate through the stages (labels, the method, the refinement, the
  // fidelity), never going back; busy (negative) only inside an engine that reports nothing;
  // a cancel during the refinement stops it.
  void progress_is_determinate_and_cancel_stops() {
    const Volume v = ball_and_block();
    for (const auto method : {volume::VolumeMethod::Cgal, volume::VolumeMethod::Thesis}) {
      volume::VolumeMeshParams p;
      p.method = method;
      p.labels.ignore = {7};
      const bool refined = method == volume::VolumeMethod::Cgal;  // (the thesis mesh's refinement is slow)
      p.min_dihedral = refined ? 15 : 0;
      std::vector<std::pair<std::string, double>> reports;
      std::mutex mutex;
      Progress progress([&](const std::string& stage, double f) {
        const std::lock_guard lock(mutex);
        reports.emplace_back(stage, f);
      });
      (void)volume::mesh_volume(v, p, nullptr, &progress);
      double last = 0;
      std::set<std::string> stages;
      bool busy = false;
      for (const auto& [stage, f] : reports) {
        stages.insert(stage.substr(0, stage.find(' ')));
        if (f < 0) {
          busy = true;
          continue;
        }
        QVERIFY2(f >= last - 1e-12, qPrintable(QString::fromStdString(stage) + " " + QString::number(f)));
        last = f;
      }
      QVERIFY(busy);  // Mesh_3 or TetGen
      QVERIFY2(last >= 0.9, qPrintable(QString::number(last)));
      for (const char* s : {"choosing", "measuring"}) QVERIFY2(stages.count(s), s);
      QCOMPARE(stages.count("refining"), std::size_t{refined});
      if (!refined) QVERIFY(stages.count("thinning") && stages.count("labelling"));
    }
    // Cancelled before it starts: the first check throws.
    volume::VolumeMeshParams p;
    p.labels.ignore = {7};
    CancelFlag cancel{true};
    QVERIFY_THROWS_EXCEPTION(Cancelled, (void)volume::mesh_volume(v, p, &cancel));
  }

  void cgal_meshes_a_grey_image_above_an_isovalue() {
    Volume v = volume::make_volume({24, 24, 24}, VoxelType::F32);
    v.source = "grey ball";
    for (std::int64_t k = 0; k < 24; ++k)
      for (std::int64_t j = 0; j < 24; ++j)
        for (std::int64_t i = 0; i < 24; ++i) {
          const double x = static_cast<double>(i) - 11.5, y = static_cast<double>(j) - 11.5,
                       z = static_cast<double>(k) - 11.5;
          volume::set_voxel(v, v.index(i, j, k), 10.0 - std::sqrt(x * x + y * y + z * z));  // > 2 inside radius 8
        }
    volume::VolumeMeshParams p;
    p.isovalue = 2.0;
    // (Facets inscribed in the sphere cut volume off: about 3 d / r for a distance bound d.)
    p.facet_size = 3;
    p.facet_distance = 0.1;
    p.perturb = false;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    QVERIFY(r.mesh.cell_count() > 100);
    const auto* ball = test::find_label(r.report.labels, 1);
    QVERIFY(ball);
    const double exact = 4.0 / 3.0 * std::numbers::pi * 512;
    QVERIFY2(std::abs(ball->mesh_volume / exact - 1) < 0.03, qPrintable(QString::number(ball->mesh_volume)));
    QVERIFY(ball->dice > 0.95);
  }

  // Value ranges of a grey image as labels: a ball (values above 6, radius < 4) inside a shell
  // (values 2..6, radius 4..8).
  void value_ranges_become_labels() {
    Volume v = volume::make_volume({24, 24, 24}, VoxelType::F32);
    v.source = "grey ball";
    for (std::int64_t k = 0; k < 24; ++k)
      for (std::int64_t j = 0; j < 24; ++j)
        for (std::int64_t i = 0; i < 24; ++i) {
          const double x = static_cast<double>(i) - 11.5, y = static_cast<double>(j) - 11.5,
                       z = static_cast<double>(k) - 11.5;
          volume::set_voxel(v, v.index(i, j, k), 10.0 - std::sqrt(x * x + y * y + z * z));
        }
    const Volume labels = volume::label_ranges(v, {{6.0, 100.0}, {2.0, 6.0}});
    QCOMPARE(labels.at(12, 12, 12), 1.0);
    QCOMPARE(labels.at(12, 12, 18), 2.0);  // radius 6.5
    QCOMPARE(labels.at(0, 0, 0), 0.0);
    volume::VolumeMeshParams p;
    p.ranges = {{6.0, 100.0}, {2.0, 6.0}};
    p.facet_size = 2;
    p.facet_distance = 0.2;
    p.cell_size = 2;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    QCOMPARE(std::set<Index>(r.mesh.regions.begin(), r.mesh.regions.end()), (std::set<Index>{1, 2}));
    for (const std::int64_t l : {1, 2}) {
      const auto* f = test::find_label(r.report.labels, l);
      QVERIFY(f);
      QVERIFY2(std::abs(f->relative_error) < 0.08 && f->dice > 0.9,
               qPrintable(QString("%1: %2 %3").arg(l).arg(f->relative_error).arg(f->dice)));
    }
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::label_ranges(v, {{3.0, 1.0}}));
    p.isovalue = 2.0;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, (void)volume::mesh_volume(v, p));
  }

  void cli_volume_matches_the_library() {
    test::TempDir dir;
    const Volume v = ball_and_block();
    const std::string in = dir.file("ball.inr.gz"), out = dir.file("ball.vtu");
    io::write_inr(v, in);
    QProcess p;
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(in), "-o", QString::fromStdString(out), "--ignore-label",
                           "7", "--facet-size", "1", "--facet-distance", "0.15", "--cell-size", "1", "--json"});
    QVERIFY(p.waitForFinished(120000));
    QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
    const QJsonObject j = QJsonDocument::fromJson(p.readAllStandardOutput()).object();
    volume::VolumeMeshParams params;
    params.labels.ignore = {7};
    params.facet_size = 1.0;
    params.facet_distance = 0.15;
    params.cell_size = 1.0;
    const volume::VolumeMeshResult r = volume::mesh_volume(io::read_volume(in), params);
    QCOMPARE(static_cast<std::size_t>(j["cells"].toInteger()), r.mesh.cell_count());
    const Mesh written = io::read_mesh(out);
    QVERIFY(written.points == r.mesh.points);
    QVERIFY(written.cells == r.mesh.cells);
    QVERIFY(written.regions == r.mesh.regions);
    QCOMPARE(j["labels"].toArray().size(), 2);
    QCOMPARE(j["labels"].toArray()[0].toObject()["dice"].toDouble(), r.report.labels[0].dice);
    // Usage and input errors.
    p.start(AMESH_BINARY,
            {"volume", QString::fromStdString(in), "-o", QString::fromStdString(out), "--method", "voxels"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
    QVERIFY(QString(p.readAllStandardError()).contains("the methods are cgal"));
    p.start(AMESH_BINARY, {"volume", QString::fromStdString(in), "-o", QString::fromStdString(out), "--labels", "9"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 2);
    QVERIFY(QString(p.readAllStandardError()).contains("label 9 is not in the image"));
  }

  // Issue 29's thin structures: a plate two voxels thick stays one piece and keeps its volume within
  // 5 % at criteria of a few voxels (the defaults, 8 and 2 voxels, lose 89 % of it: see README).
  void thin_plate_stays_connected() {
    Volume v = volume::make_volume({48, 48, 48}, VoxelType::U8);
    v.source = "plate";
    for (std::int64_t k = 23; k < 25; ++k)
      for (std::int64_t j = 4; j < 44; ++j)
        for (std::int64_t i = 4; i < 44; ++i) v.bytes[v.index(i, j, k)] = 1;
    volume::VolumeMeshParams p;
    p.facet_size = 2;
    p.facet_distance = 0.25;
    p.cell_size = 3;
    const volume::VolumeMeshResult r = volume::mesh_volume(v, p);
    const auto* plate = test::find_label(r.report.labels, 1);
    QVERIFY(plate);
    QVERIFY2(std::abs(plate->relative_error) < 0.05, qPrintable(QString::number(plate->relative_error)));
    QVERIFY(test::one_piece(r.mesh));  // joined across shared faces
  }

  // The shared CT segmentation with the criteria of CGAL's example: pygalmesh's figures (3,718
  // vertices, 16,559-16,566 tetrahedra; label 85 -9.6 % and Dice 0.877).
  void liver_with_cgal_criteria() {
    AMESH_REQUIRE_SHARED_DATA();
    volume::VolumeMeshParams p;
    p.facet_size = 6;
    p.facet_distance = 4;
    p.cell_size = 8;
    p.min_dihedral = 0;  // Mesh_3's own optimisers, as pygalmesh runs them
    const Volume liver_image = io::read_volume(test::shared_file("volumes/liver.inr.gz"));
    const volume::VolumeMeshResult r = volume::mesh_volume(liver_image, p);
    QVERIFY2(r.mesh.cell_count() > 15000 && r.mesh.cell_count() < 18000,
             qPrintable(QString::number(r.mesh.cell_count())));
    const auto* vessels = test::find_label(r.report.labels, 85);
    const auto* liver = test::find_label(r.report.labels, 255);
    QVERIFY(vessels && liver);
    QVERIFY2(std::abs(vessels->relative_error + 0.096) < 0.02, qPrintable(QString::number(vessels->relative_error)));
    QVERIFY2(std::abs(vessels->dice - 0.877) < 0.02, qPrintable(QString::number(vessels->dice)));
    QVERIFY(std::abs(liver->relative_error) < 0.01 && liver->dice > 0.98);
    QVERIFY(r.report.refinement.empty());
    // The default: Mesh_3 without its optimisers, then the refinement to 20 degrees with the
    // interfaces kept: every dihedral angle at least 20, the fidelity as good.
    p.min_dihedral = 20;
    const volume::VolumeMeshResult refined = volume::mesh_volume(liver_image, p);
    QVERIFY2(refined.report.refinement.find(": met") != std::string::npos, refined.report.refinement.c_str());
    const CellEvaluation e = evaluate_cells(refined.mesh);
    QVERIFY(*std::min_element(e.min_angle.begin(), e.min_angle.end()) >= 20.0 - 1e-9);
    const auto* v2 = test::find_label(refined.report.labels, 85);
    QVERIFY2(v2 && v2->dice > 0.87 && std::abs(v2->relative_error) < 0.1, qPrintable(QString::number(v2->dice)));
    QCOMPARE(std::set<Index>(refined.mesh.regions.begin(), refined.mesh.regions.end()),
             (std::set<Index>{85, 127, 255}));
  }
};

QTEST_GUILESS_MAIN(TestVolumeMesh)
#include "test_volume_mesh.moc"
