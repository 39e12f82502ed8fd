// Rendering baselines: fixed-size offscreen renders of the shipped samples in the main colourings
// (the layers the studio's viewport shows), compared with PNGs in tests/baselines/ through
// vtkImageDifference. A missing baseline is written and the test fails, so that a new one is
// looked at before it is committed.
#include <filesystem>

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTrivialProducer.h>
#include <vtkWindowToImageFilter.h>

#include "core/classify.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/quality.h"
#include "test_support.h"
#include "views/layers.h"

using namespace amesh;

namespace {

const std::string kBaselines = std::string(AMESH_SOURCE_DIR) + "/tests/baselines/";
constexpr int kWidth = 480, kHeight = 360;

// Renders what `fill` adds offscreen (white background; `flat`: a 2D view from +z) as RGB.
vtkSmartPointer<vtkImageData> render_offscreen(const std::function<void(vtkRenderer*)>& fill, bool flat) {
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(kWidth, kHeight);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  window->AddRenderer(renderer);
  fill(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  if (flat) {
    camera->ParallelProjectionOn();
    camera->SetPosition(0, 0, 1);
    camera->SetFocalPoint(0, 0, 0);
    camera->SetViewUp(0, 1, 0);
  } else {
    camera->SetPosition(1.0, -1.6, 1.1);
    camera->SetFocalPoint(0, 0, 0);
    camera->SetViewUp(0, 0, 1);
  }
  renderer->ResetCamera();
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

// Renders the layer offscreen and compares it with baselines/<name>.png.
void compare_with_baseline(const std::string& name, const std::function<void(vtkRenderer*)>& fill, bool flat) {
  vtkNew<vtkTrivialProducer> grab;
  grab->SetOutput(render_offscreen(fill, flat));
  const std::string baseline = kBaselines + name + ".png";
  const std::string actual = std::filesystem::temp_directory_path().string() + "/amesh-render-" + name + ".png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(actual.c_str());
  writer->Write();
  if (!std::filesystem::exists(baseline)) {
    std::filesystem::copy_file(actual, baseline);
    QFAIL(qPrintable(QString("no baseline for %1: wrote %2; look at it and commit it")
                         .arg(QString::fromStdString(name), QString::fromStdString(baseline))));
  }
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkNew<vtkImageDifference> diff;
  diff->SetInputConnection(grab->GetOutputPort());
  diff->SetImageConnection(reader->GetOutputPort());
  diff->Update();
  const double error = diff->GetThresholdedError();
  QVERIFY2(error <= 15.0, qPrintable(QString("%1 differs from its baseline by %2 (the render is %3)")
                                         .arg(QString::fromStdString(name))
                                         .arg(error)
                                         .arg(QString::fromStdString(actual))));
}

std::shared_ptr<const Mesh> box() {
  static auto mesh = std::make_shared<const Mesh>(
      io::read_mesh(std::string(AMESH_SOURCE_DIR) + "/resources/samples/box-bad-cells.mesh"));
  return mesh;
}

std::shared_ptr<const Mesh> shapes_mesh() {
  static auto mesh = [] {
    const image::Image picture = io::read_image(std::string(AMESH_SOURCE_DIR) + "/resources/samples/shapes.png");
    image::ImageMeshParams p;
    p.remesh.mode = image::FillMode::Holes;
    return std::make_shared<const Mesh>(image::mesh_image(picture, p).mesh);
  }();
  return mesh;
}

// The default (fill mode) mesh of the same picture: its triangles over transparent pixels drawn
// as background (issue 27), not as fans of colours smeared from the shapes to the corners.
std::shared_ptr<const Mesh> shapes_fill_mesh() {
  static auto mesh = [] {
    const image::Image picture = io::read_image(std::string(AMESH_SOURCE_DIR) + "/resources/samples/shapes.png");
    return std::make_shared<const Mesh>(image::mesh_image(picture, image::ImageMeshParams{}).mesh);
  }();
  return mesh;
}

}  // namespace

class TestRendering : public QObject {
  Q_OBJECT
 private slots:
  void box_solid() {
    views::MeshLayer layer(box());
    compare_with_baseline(
        "box-solid", [&](vtkRenderer* r) { layer.add_to(r); }, false);
  }

  void box_quality() {
    views::MeshLayer layer(box());
    const auto q = cell_quality(*box(), QualityMeasure::Shape);
    layer.set_quality(q, 0.0, 1.0, "shape", true);
    layer.set_colouring(views::Colouring::Quality);
    compare_with_baseline(
        "box-quality", [&](vtkRenderer* r) { layer.add_to(r); }, false);
  }

  void box_class_with_sliver_highlight_and_clip() {
    views::MeshLayer layer(box());
    const Classification c = classify_cells(*box());
    layer.set_classes(c);
    layer.set_colouring(views::Colouring::Class);
    layer.set_clip(true, 0, 0.5);
    layer.set_highlight(filter_cells(c, {CellClass::Sliver}, 60.0));
    compare_with_baseline(
        "box-class-clip-slivers", [&](vtkRenderer* r) { layer.add_to(r); }, false);
  }

  void box_regions() {
    views::MeshLayer layer(box());
    layer.set_colouring(views::Colouring::Region);
    compare_with_baseline(
        "box-region", [&](vtkRenderer* r) { layer.add_to(r); }, false);
  }

  void image_mesh_colours() {
    views::MeshLayer layer(shapes_mesh());
    layer.set_colouring(views::Colouring::ImageColour);
    compare_with_baseline(
        "shapes-image-colour", [&](vtkRenderer* r) { layer.add_to(r); }, true);
  }

  // Issue 27: the legend's bar is visible (a background panel drawn over it left a white box)
  // and its labels are numbers as written.
  void legend_shows_its_bar() {
    views::MeshLayer layer(box());
    const auto q = cell_quality(*box(), QualityMeasure::Shape);
    layer.set_quality(q, 0.0, 1.0, "shape", true);
    layer.set_colouring(views::Colouring::Quality);
    const auto image = render_offscreen([&](vtkRenderer* r) { layer.add_to(r); }, false);
    int red = 0, green = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = static_cast<int>(0.85 * kWidth); x < kWidth; ++x) {
        const auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
        red += p[0] > 200 && p[1] < 80 && p[2] < 80;
        green += p[1] > 200 && p[0] < 80 && p[2] < 80;
      }
    QVERIFY2(red > 20 && green > 20, qPrintable(QString("legend bar: %1 red, %2 green pixels").arg(red).arg(green)));
  }

  void fill_mode_leaves_ignored_areas_background() {
    QVERIFY(shapes_fill_mesh()->find_cell_attribute(kIgnoredAttribute));
    views::MeshLayer layer(shapes_fill_mesh());
    layer.set_colouring(views::Colouring::ImageColour);
    layer.set_edges(false);
    compare_with_baseline(
        "shapes-fill-image-colour", [&](vtkRenderer* r) { layer.add_to(r); }, true);
  }
};

QTEST_MAIN(TestRendering)
#include "test_rendering.moc"
