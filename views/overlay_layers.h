// What the viewports show with a mesh: an image under it, a per-pixel mask over the image (the
// important-pixel overlay of image meshing) and the worst-cell marker over everything.
// No Qt here: the same layers render in the studio's viewport and in offscreen rendering tests.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/image/image.h"
#include "core/transform.h"
#include "core/volume/volume.h"

class vtkActor;
class vtkActor2D;
class vtkFloatArray;
class vtkImageActor;
class vtkPolyData;
class vtkRenderer;

namespace amesh::views {

// An image shown in the plane z = 0 below the mesh, pixel (x, row) centred at
// (x + 0.5, height - row - 0.5) like the image mesher's coordinates.
class ImageLayer {
 public:
  explicit ImageLayer(const image::Image& image);
  ~ImageLayer();
  void add_to(vtkRenderer* renderer);
  void remove_from(vtkRenderer* renderer);
  void set_visible(bool visible);
  void set_transform(const Transform& t);
  void set_opacity(double opacity);
  double opacity() const;

 private:
  vtkSmartPointer<vtkImageActor> actor_;
  Transform transform_;
};

// One axis-aligned slice of a 3D image drawn in place (voxel (i, j, k) centred at origin + (i, j,
// k) * spacing, as the volume meshers place it): an integer image's labels in the region palette
// (by rank among its labels; label 0 dark, labels set aside grey), a float image's values as grey
// over their range. Opaque.
class VolumeSliceLayer {
 public:
  explicit VolumeSliceLayer(std::shared_ptr<const volume::Volume> volume);
  ~VolumeSliceLayer();
  void add_to(vtkRenderer* renderer);
  void remove_from(vtkRenderer* renderer);
  void set_visible(bool visible);
  bool visible() const;
  void set_transform(const Transform& t);
  // axis 0 x, 1 y, 2 z; the index is clamped to the volume.
  void set_slice(int axis, std::int64_t index);
  int axis() const { return axis_; }
  std::int64_t index() const { return index_; }
  // Labels drawn grey (set aside: ignored, or not kept).
  void set_dimmed(const std::vector<std::int64_t>& labels);
  // The colour of a label (0..255 RGB) as the slice draws it.
  std::array<unsigned char, 3> label_colour(std::int64_t label) const;
  const volume::Volume& volume() const { return *volume_; }
  // Marks drawn over the slice (axis, index) (drawn now when it is the current slice, else by the
  // set_slice to it) in their own colours (mark 1 kImportantColour,
  // 2 kBoundaryColour; 0: the voxel as it is): the thesis method's important voxels, in the order
  // volume::important_voxels_slice gives. Empty, or for another slice: none drawn.
  void set_marks(int axis, std::int64_t index, std::vector<std::uint8_t> marks);
  std::size_t marks_shown() const;  // marks on the drawn slice
  static constexpr std::array<unsigned char, 3> kImportantColour{255, 0, 255}, kBoundaryColour{255, 255, 0};

 private:
  void rebuild();
  std::shared_ptr<const volume::Volume> volume_;
  std::vector<std::int64_t> labels_;  // the image's labels, ascending (integer images)
  std::vector<std::int64_t> dimmed_;
  bool built_ = false;  // rebuild has run (set_slice to the same slice then does nothing)
  int marks_axis_ = -1;
  std::int64_t marks_index_ = -1;
  std::vector<std::uint8_t> marks_;
  double lo_ = 0, hi_ = 1;  // the value range (float images)
  int axis_ = 2;
  std::int64_t index_ = 0;
  vtkSmartPointer<vtkImageActor> actor_;
  Transform transform_;  // the actor's placement: the item's transform after world_
  Transform world_;      // the volume's axes to the world (its direction about its origin)
};

// A per-pixel mask drawn over an image (e.g. the important vertices): an opaque screen-sized dot
// at the centre of every set pixel, built straight from the mask bytes (no intermediate
// coordinate list). Opaque, so it needs no depth peeling: a translucent texture would make every
// frame of the image view several passes.
class MaskLayer {
 public:
  MaskLayer();
  ~MaskLayer();
  void add_to(vtkRenderer* renderer);
  void remove_from(vtkRenderer* renderer);
  // `mask` holds width * height bytes, rows from the top (the image mesher's layout).
  void set_mask(const std::vector<std::uint8_t>& mask, int width, int height);
  // The same dots at arbitrary 2D positions (x0, y0, x1, y1, ...; a mesh's vertices, which need
  // not lie at pixel centres).
  void set_points(const std::vector<double>& xy);
  void clear();
  void set_visible(bool visible);
  void set_transform(const Transform& t);
  std::size_t count() const { return count_; }

 private:
  void show_points(vtkFloatArray* xyz, std::size_t n);
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkPolyData> data_;
  std::size_t count_ = 0;
  bool shown_ = true;
  Transform transform_;
};

// A screen-sized ring with a cross at a point in space, drawn over everything (the worst cell's
// marker: visible even when the cell is a near-zero-area dagger or lies inside the mesh).
class MarkerLayer {
 public:
  MarkerLayer();
  ~MarkerLayer();
  void add_to(vtkRenderer* renderer);
  void remove_from(vtkRenderer* renderer);
  void set_position(const std::array<double, 3>& p);
  void set_visible(bool visible);
  bool visible() const;

 private:
  vtkSmartPointer<vtkActor2D> actor_;
};

}  // namespace amesh::views
