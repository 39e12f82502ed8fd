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

#include "core/image/render.h"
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

VolumeSliceLayer::VolumeSliceLayer(std::shared_ptr<const volume::Volume> v) : volume_(std::move(v)) {
  const volume::VolumeSummary s = volume::summarize(*volume_);
  for (const volume::LabelCount& l : s.labels) labels_.push_back(l.label);
  lo_ = s.min;
  hi_ = s.max > s.min ? s.max : s.min + 1;
  actor_ = vtkSmartPointer<vtkImageActor>::New();
  actor_->InterpolateOff();
  index_ = volume_->dims[2] / 2;
  // The file's rotation about the origin (the identity for an axis-aligned volume), under the
  // item's own transform: the slice lies where the volume's meshes are placed.
  const volume::Volume& g = *volume_;
  for (std::size_t r = 0; r < 3; ++r) {
    double t = g.origin[r];
    for (std::size_t c = 0; c < 3; ++c) {
      world_.m[4 * r + c] = g.direction[3 * r + c];
      t -= g.direction[3 * r + c] * g.origin[c];
    }
    world_.m[4 * r + 3] = t;
  }
  if (!g.axis_aligned()) place(actor_, transform_, world_);
  rebuild();
}

VolumeSliceLayer::~VolumeSliceLayer() = default;
void VolumeSliceLayer::add_to(vtkRenderer* renderer) { renderer->AddActor(actor_); }
void VolumeSliceLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveActor(actor_); }
void VolumeSliceLayer::set_visible(bool visible) { actor_->SetVisibility(visible); }
bool VolumeSliceLayer::visible() const { return actor_->GetVisibility() != 0; }
void VolumeSliceLayer::set_transform(const Transform& t) { place(actor_, transform_, t * world_); }

void VolumeSliceLayer::set_slice(int axis, std::int64_t index) {
  axis = std::clamp(axis, 0, 2);
  index = std::clamp<std::int64_t>(index, 0, volume_->dims[static_cast<std::size_t>(axis)] - 1);
  if (axis == axis_ && index == index_ && built_) return;
  axis_ = axis;
  index_ = index;
  rebuild();
}

void VolumeSliceLayer::set_dimmed(const std::vector<std::int64_t>& labels) {
  dimmed_ = labels;
  rebuild();
}

std::array<unsigned char, 3> VolumeSliceLayer::label_colour(std::int64_t label) const {
  if (label == 0) return {30, 32, 38};
  if (std::find(dimmed_.begin(), dimmed_.end(), label) != dimmed_.end()) return {120, 120, 120};
  const auto rank = static_cast<std::size_t>(std::lower_bound(labels_.begin(), labels_.end(), label) - labels_.begin());
  const image::Rgba c = image::region_palette(rank);
  return {static_cast<unsigned char>(c[0]), static_cast<unsigned char>(c[1]), static_cast<unsigned char>(c[2])};
}

void VolumeSliceLayer::set_marks(int axis, std::int64_t index, std::vector<std::uint8_t> marks) {
  marks_axis_ = axis;
  marks_index_ = index;
  marks_ = std::move(marks);
  if (axis == axis_ && index == index_) rebuild();  // else the next set_slice draws them
}

std::size_t VolumeSliceLayer::marks_shown() const {
  if (marks_axis_ != axis_ || marks_index_ != index_) return 0;
  return static_cast<std::size_t>(std::count_if(marks_.begin(), marks_.end(), [](std::uint8_t m) { return m != 0; }));
}

void VolumeSliceLayer::rebuild() {
  const volume::Volume& v = *volume_;
  const auto a = static_cast<std::size_t>(axis_);
  int extent[6] = {0, static_cast<int>(v.dims[0] - 1), 0, static_cast<int>(v.dims[1] - 1),
                   0, static_cast<int>(v.dims[2] - 1)};
  extent[2 * a] = extent[2 * a + 1] = static_cast<int>(index_);
  vtkNew<vtkImageData> data;
  data->SetExtent(extent);
  data->SetOrigin(v.origin[0], v.origin[1], v.origin[2]);
  data->SetSpacing(v.spacing[0], v.spacing[1], v.spacing[2]);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  const bool integer = volume::is_integer(v.type);
  // Label colours looked up once per label, not per voxel.
  std::vector<std::array<unsigned char, 3>> colours;
  for (const std::int64_t l : labels_) colours.push_back(label_colour(l));
  for (int k = extent[4]; k <= extent[5]; ++k)
    for (int j = extent[2]; j <= extent[3]; ++j)
      for (int i = extent[0]; i <= extent[1]; ++i) {
        auto* q = static_cast<unsigned char*>(data->GetScalarPointer(i, j, k));
        const double x = v.at(i, j, k);
        if (integer) {
          const auto l = static_cast<std::int64_t>(x);
          const auto at = std::lower_bound(labels_.begin(), labels_.end(), l);
          const auto c = at != labels_.end() && *at == l ? colours[static_cast<std::size_t>(at - labels_.begin())]
                                                         : label_colour(l);
          q[0] = c[0];
          q[1] = c[1];
          q[2] = c[2];
        } else {
          const double t = std::isfinite(x) ? std::clamp((x - lo_) / (hi_ - lo_), 0.0, 1.0) : 0.0;
          q[0] = q[1] = q[2] = static_cast<unsigned char>(std::lround(255 * t));
        }
      }
  // The marks: the slice's two free axes in order, the first fastest.
  const std::size_t first = a == 0 ? 1 : 0, second = a == 2 ? 1 : 2;
  const auto n1 = static_cast<std::size_t>(v.dims[first]), n2 = static_cast<std::size_t>(v.dims[second]);
  if (marks_axis_ == axis_ && marks_index_ == index_ && marks_.size() == n1 * n2) {
    int at[3] = {0, 0, 0};
    at[a] = static_cast<int>(index_);
    for (std::size_t b = 0; b < n2; ++b)
      for (std::size_t f = 0; f < n1; ++f) {
        const std::uint8_t m = marks_[b * n1 + f];
        if (!m) continue;
        at[first] = static_cast<int>(f);
        at[second] = static_cast<int>(b);
        auto* q = static_cast<unsigned char*>(data->GetScalarPointer(at[0], at[1], at[2]));
        const auto& c = m == 1 ? kImportantColour : kBoundaryColour;
        q[0] = c[0];
        q[1] = c[1];
        q[2] = c[2];
      }
  }
  actor_->GetMapper()->SetInputData(data);
  actor_->SetDisplayExtent(extent);
  actor_->Modified();
  built_ = true;
}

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
