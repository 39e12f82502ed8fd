// Keeps the viewport in step with the document: one layer per visible item (meshes, images),
// the active colouring, edges, wireframe, clipping, the image-meshing overlay and preview, picking,
// and the side-by-side comparison of two items with one shared camera.
#pragma once

#include <QObject>

#include <array>
#include <map>
#include <memory>
#include <optional>

#include <vtkSmartPointer.h>

#include "app/document.h"
#include "views/layers.h"
#include "views/vtk_viewport.h"

class vtkRenderer;

namespace amesh::app {

struct Pick {
  ItemId item = 0;
  Index cell = -1;
  std::array<double, 3> position{};
};

class Scene : public QObject {
  Q_OBJECT
 public:
  Scene(Document* document, views::VtkViewport* viewport, QObject* parent = nullptr);
  ~Scene() override;

  views::MeshLayer* mesh_layer(ItemId id);
  void set_colouring(views::Colouring colouring);
  views::Colouring colouring() const { return colouring_; }
  void set_edges(bool on);
  void set_wireframe(bool on);
  void set_clip(bool on, int axis, double fraction);
  bool clip_on() const { return clip_on_; }
  void set_parallel(bool on);
  bool parallel() const { return parallel_; }
  void reset_camera();
  // Looks along -axis (sign > 0: from the positive side).
  void view_along(int axis, int sign);
  void fly_to(ItemId item, Index cell);

  void set_overlay(const std::vector<double>& xy);
  void clear_overlay();
  std::size_t overlay_count() const;
  void set_preview(std::shared_ptr<const Mesh> mesh);

  std::optional<Pick> pick(int x, int y);
  // Side by side: `left` in the left half, `right` in the right half, one camera.
  void compare(ItemId left, ItemId right);
  void end_compare();
  bool comparing() const { return compare_right_ != nullptr; }
  // The layer of the right-hand item while comparing (else null).
  views::MeshLayer* compare_layer() { return compare_right_layer_.get(); }
  void render();

 signals:
  void layers_changed();

 private:
  void sync();
  void add_layer(const Item& item);
  void remove_layer(ItemId id);
  void apply_style(views::MeshLayer& layer);
  void update_projection();
  Document* doc_;
  views::VtkViewport* view_;
  std::map<ItemId, std::unique_ptr<views::MeshLayer>> meshes_;
  std::map<ItemId, std::unique_ptr<views::ImageLayer>> images_;
  views::PointsLayer overlay_;
  std::unique_ptr<views::MeshLayer> preview_;
  vtkSmartPointer<vtkRenderer> compare_right_;
  std::unique_ptr<views::MeshLayer> compare_right_layer_;
  views::Colouring colouring_ = views::Colouring::Solid;
  bool edges_ = true, wireframe_ = false, clip_on_ = false, parallel_ = false, parallel_forced_ = false;
  int clip_axis_ = 0;
  double clip_fraction_ = 0.5;
  bool first_layer_ = true;
};

}  // namespace amesh::app
