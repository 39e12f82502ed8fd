#include "views/overlay_layers.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>

#include "views/layer_support.h"

namespace amesh::views {

ImageLayer::ImageLayer(const image::Image& image) {
  // Drawn opaque (RGB), transparent pixels composited over a light checkerboard as image editors
  // show them: a translucent image needs depth peeling (several passes per frame), and VTK 9.1
  // blends an RGBA image without peeling with wrong colours.
  const int channels = 3;
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->SetOrigin(0.5, 0.5, 0.0);
  data->SetSpacing(1.0, 1.0, 1.0);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, channels);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int j = 0; j < image.height; ++j) {
    const int row = image.height - 1 - j;  // VTK's rows go up
    for (int x = 0; x < image.width; ++x) {
      const image::Rgba p = image.at(x, row);
      unsigned char* q =
          out + static_cast<std::size_t>(channels) *
                    (static_cast<std::size_t>(j) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x));
      const float alpha = std::clamp(p[3], 0.0f, 255.0f) / 255.0f;
      const float board = ((x / 8 + j / 8) % 2 == 0) ? 238.0f : 212.0f;
      for (int k = 0; k < channels; ++k) {
        const float v = alpha * std::clamp(p[k], 0.0f, 255.0f) + (1.0f - alpha) * board;
        q[k] = static_cast<unsigned char>(std::lround(v));
      }
    }
  }
  actor_ = vtkSmartPointer<vtkImageActor>::New();
  actor_->GetMapper()->SetInputData(data);
  actor_->SetPosition(0, 0, -0.02);
  actor_->InterpolateOff();
}

ImageLayer::~ImageLayer() = default;
void ImageLayer::add_to(vtkRenderer* renderer) { renderer->AddActor(actor_); }
void ImageLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveActor(actor_); }
void ImageLayer::set_visible(bool visible) { actor_->SetVisibility(visible); }
void ImageLayer::set_transform(const Transform& t) { place(actor_, transform_, t); }
void ImageLayer::set_opacity(double opacity) { actor_->SetOpacity(std::clamp(opacity, 0.0, 1.0)); }
double ImageLayer::opacity() const { return actor_->GetOpacity(); }

MaskLayer::MaskLayer() {
  data_ = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data_);
  mapper->ScalarVisibilityOff();
  actor_ = vtkSmartPointer<vtkActor>::New();
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetColor(0.9, 0.05, 0.1);
  actor_->GetProperty()->SetPointSize(2.0f);
  actor_->GetProperty()->LightingOff();
  actor_->SetPosition(0, 0, 0.05);
  actor_->VisibilityOff();
}

MaskLayer::~MaskLayer() = default;
void MaskLayer::add_to(vtkRenderer* renderer) { renderer->AddActor(actor_); }
void MaskLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveActor(actor_); }
void MaskLayer::set_visible(bool visible) {
  shown_ = visible;
  actor_->SetVisibility(shown_ && count_ > 0);
}
void MaskLayer::set_transform(const Transform& t) { place(actor_, transform_, t); }

// The layer's points: xyz (n triples) drawn as one vertex each.
void MaskLayer::show_points(vtkFloatArray* xyz, std::size_t n) {
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  data_->SetPoints(points);
  data_->SetVerts(one_vertex_per_point(static_cast<vtkIdType>(n)));
  data_->Modified();
  count_ = n;
  actor_->SetVisibility(shown_ && n > 0);
}

void MaskLayer::set_mask(const std::vector<std::uint8_t>& mask, int width, int height) {
  if (width <= 0 || height <= 0 || mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    clear();
    return;
  }
  std::size_t n = 0;
  for (const std::uint8_t m : mask) n += m != 0;
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(n));
  float* out = xyz->GetPointer(0);
  const auto w = static_cast<std::size_t>(width);
  for (int row = 0; row < height; ++row) {
    const std::uint8_t* src = mask.data() + static_cast<std::size_t>(row) * w;
    const float y = static_cast<float>(height - row) - 0.5f;
    for (std::size_t x = 0; x < w; ++x) {
      if (!src[x]) continue;
      *out++ = static_cast<float>(x) + 0.5f;
      *out++ = y;
      *out++ = 0.0f;
    }
  }
  show_points(xyz, n);
}

void MaskLayer::set_points(const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(n));
  float* out = xyz->GetPointer(0);
  for (std::size_t i = 0; i < n; ++i) {
    *out++ = static_cast<float>(xy[2 * i]);
    *out++ = static_cast<float>(xy[2 * i + 1]);
    *out++ = 0.0f;
  }
  show_points(xyz, n);
}

void MaskLayer::clear() {
  count_ = 0;
  actor_->VisibilityOff();
}

MarkerLayer::MarkerLayer() {
  // A ring of radius 14 px and a cross through it, in pixels around the marked point.
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    points->InsertNextPoint(14 * std::cos(a), 14 * std::sin(a), 0);
  }
  std::vector<vtkIdType> ring(n + 1);
  for (int i = 0; i <= n; ++i) ring[static_cast<std::size_t>(i)] = i % n;
  lines->InsertNextCell(n + 1, ring.data());
  const double arms[4][2] = {{-22, 0}, {-7, 0}, {7, 0}, {22, 0}};
  for (int axis = 0; axis < 2; ++axis) {
    for (int seg = 0; seg < 2; ++seg) {
      vtkIdType ids[2];
      for (int e = 0; e < 2; ++e) {
        const double* a = arms[2 * seg + e];
        ids[e] = points->InsertNextPoint(axis == 0 ? a[0] : 0, axis == 0 ? 0 : a[0], 0);
      }
      lines->InsertNextCell(2, ids);
    }
  }
  vtkNew<vtkPolyData> shape;
  shape->SetPoints(points);
  shape->SetLines(lines);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(shape);
  actor_ = vtkSmartPointer<vtkActor2D>::New();
  actor_->SetMapper(mapper);
  actor_->GetPositionCoordinate()->SetCoordinateSystemToWorld();
  actor_->GetProperty()->SetColor(1.0, 0.0, 0.85);
  actor_->GetProperty()->SetLineWidth(2.5f);
  actor_->VisibilityOff();
}

MarkerLayer::~MarkerLayer() = default;
void MarkerLayer::add_to(vtkRenderer* renderer) { renderer->AddViewProp(actor_); }
void MarkerLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveViewProp(actor_); }
void MarkerLayer::set_position(const std::array<double, 3>& p) {
  actor_->GetPositionCoordinate()->SetValue(p[0], p[1], p[2]);
}
void MarkerLayer::set_visible(bool visible) { actor_->SetVisibility(visible); }
bool MarkerLayer::visible() const { return actor_->GetVisibility() != 0; }

}  // namespace amesh::views
