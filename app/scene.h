// The viewport derived from (document, view state) by one update path, sync(): one layer per item,
// drawn where the item's transform puts it and shown when the item and all its ancestors are
// visible; the colouring, edges, wireframe and clipping; the image-meshing overlay and preview,
// which belong to their image (hidden with it); the worst-cell marker; one legend at a time (the
// active item's); the side-by-side comparison of two items with one shared camera, labelled, which
// ends when either item leaves the document. Newly opened items are framed. Every item has its own
// display properties (colouring, edges, wireframe, opacity, point size).
#pragma once

#include <QObject>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include <vtkSmartPointer.h>

#include "app/document.h"
#include "views/layers.h"
#include "views/vtk_viewport.h"

class vtkRenderer;
class vtkTextActor;

namespace amesh::app {

struct Pick {
  ItemId item = 0;
  Index cell = -1;
  std::array<double, 3> position{};
};

// The collision preview drawn over the document (app/collision_panel.h): B placed by the
// animation (not by a document edit), the colliding cells of A in red, the cells of B that hold
// them outlined, removed cells as ghosts (faded A) or hidden (A drawn without them).
struct CollisionView {
  ItemId a = 0, b = 0;
  Transform b_placement;               // world placement of B at the shown step
  std::vector<Index> tagged;           // cells of A
  std::vector<Index> involved;         // cells of B
  std::shared_ptr<const Mesh> a_free;  // set: removed cells hidden (A drawn as this mesh)
};

// How one item is drawn: its display properties, edited for the selected items by the View menu
// and the Display toolbar. View state like the camera: no document edit, no undo step.
struct Display {
  views::Colouring colouring = views::Colouring::Solid;
  bool edges = true;
  bool wireframe = false;
  double opacity = 1.0;     // 0..1
  double point_size = 3.0;  // pixels: vertices of point meshes and of the Points look
  bool operator==(const Display&) const = default;
};

class Scene : public QObject {
  Q_OBJECT
 public:
  Scene(Document* document, views::VtkViewport* viewport, QObject* parent = nullptr);
  ~Scene() override;

  views::MeshLayer* mesh_layer(ItemId id);
  // The drawn slice of a volume item (null for other items), and its choice of slice.
  views::VolumeSliceLayer* volume_layer(ItemId id);
  // The slice drawn and, when given, the marks over it (views::VolumeSliceLayer::set_marks).
  void set_volume_slice(ItemId id, int axis, std::int64_t index, std::vector<std::uint8_t> marks = {});
  void set_volume_dimmed(ItemId id, const std::vector<std::int64_t>& labels);
  // Whether the item's layer is drawn now (in either viewport while comparing).
  bool drawn(ItemId id) const;
  // The item's display properties. An item gets them when its layer is made: a derived item
  // (a hull, a refined mesh) its parent's, others the default; a mesh with image colours starts
  // in image colours.
  Display display(ItemId id) const;
  void set_display(ItemId id, const Display& display);
  const Display& default_display() const { return default_; }
  // Applies `change` to every item's display properties and to the default, in one update.
  void edit_all_displays(const std::function<void(Display&)>& change);
  // Every item's colouring (edges, wireframe) and the default's.
  void set_colouring(views::Colouring colouring);
  void set_edges(bool on);
  void set_wireframe(bool on);
  void set_clip(bool on, int axis, double fraction);
  bool clip_on() const { return clip_on_; }
  void set_parallel(bool on);
  bool parallel() const { return parallel_; }
  // The item whose legend shows (the selection).
  void set_active(ItemId id);
  ItemId legend_item() const { return legend_item_; }

  // Frames everything shown: from above for 2D content, obliquely for 3D.
  void reset_camera();
  // Frames these items (their transforms applied) without changing the direction of view unless
  // `reorient`.
  void frame(const std::vector<ItemId>& items, bool reorient = true);
  // Looks along -axis (sign > 0: from the positive side).
  void view_along(int axis, int sign);
  // Centres the cell, close enough to see it (never zooming out from a closer view), and marks it.
  // (While the item's stand-in is drawn in its place, e.g. a refinement iteration, the cell is
  // the stand-in's.)
  void fly_to(ItemId item, Index cell);
  // Marks the cell (the ring and cross) without moving the camera.
  void mark_cell(ItemId item, Index cell);
  void clear_marker();
  bool marker_shown() const;

  // The important-vertex mask of image `owner` (width * height bytes, rows from the top).
  void set_overlay(ItemId owner, const std::vector<std::uint8_t>& mask, int width, int height);
  // The overlay's dots at a mesh's vertices instead (the image's coordinates, y up).
  void set_overlay_points(ItemId owner, const std::vector<double>& xy);
  void clear_overlay();
  std::size_t overlay_count() const;
  bool overlay_drawn() const;
  void set_preview(ItemId owner, std::shared_ptr<const Mesh> mesh);
  bool preview_drawn() const;

  std::optional<Pick> pick(int x, int y);
  // Side by side: `left` in the left half, `right` in the right half, one camera.
  // Shows / ends the collision preview (no document change; follows the document: it ends when
  // A or B leaves it).
  void set_collision_view(CollisionView view);
  void clear_collision_view();
  const std::optional<CollisionView>& collision_view() const { return collision_; }
  views::MeshLayer* collision_free_layer() { return collision_free_.get(); }

  // A mesh drawn in place of item `owner` (a refinement iteration, app/refine_panel.h): the layers
  // of the item and its children are hidden and `mesh` drawn where the item is, in the scene's colouring, its quality
  // and classes from `evaluation`, `marked` cells highlighted. It follows the item (hidden with it, ends when it leaves
  // the document) and is no document edit.
  void set_stand_in(ItemId owner, std::shared_ptr<const Mesh> mesh, std::shared_ptr<const MeshEvaluation> evaluation,
                    const std::vector<Index>& marked = {});
  void clear_stand_in();
  ItemId stand_in_owner() const { return stand_in_owner_; }
  views::MeshLayer* stand_in_layer() { return stand_in_.get(); }

  void compare(ItemId left, ItemId right);
  void end_compare();
  bool comparing() const { return compare_right_ != nullptr; }
  std::pair<ItemId, ItemId> compared() const { return {compare_left_, compare_right_id_}; }
  // The layer of the right-hand item while comparing (else null).
  views::MeshLayer* compare_layer() { return compare_right_layer_.get(); }
  void render();

 signals:
  void layers_changed();
  void compare_ended();

 private:
  void sync();
  // sync()'s parts: the layers of the document's items (returns the items opened since the last
  // sync), the stand-in, the overlay, preview and marker of their items, the one legend.
  std::vector<ItemId> sync_layers();
  void sync_stand_in();
  void sync_owned();
  void sync_legend();
  void add_layer(const Item& item);
  void remove_layer(ItemId id);
  void apply_style(views::MeshLayer& layer, const Display& display);
  void apply_display(ItemId id, const Display& display);  // set_display without the sync
  void apply_label_colours(views::MeshLayer& layer, ItemId from);
  Display initial_display(const Item& item, const views::MeshLayer* layer) const;
  void update_projection();
  bool all_2d() const;
  std::optional<std::array<double, 6>> item_bounds(ItemId id) const;
  void fit(const std::array<double, 6>& bounds, bool reorient);
  Document* doc_;
  views::VtkViewport* view_;
  std::map<ItemId, std::unique_ptr<views::MeshLayer>> meshes_;
  std::map<ItemId, std::unique_ptr<views::ImageLayer>> images_;
  std::map<ItemId, std::unique_ptr<views::VolumeSliceLayer>> volumes_;
  std::set<ItemId> seen_;  // items that had a layer once (re-added by Redo: not framed again)
  views::MaskLayer overlay_;
  ItemId overlay_owner_ = 0;
  std::unique_ptr<views::MeshLayer> preview_;
  ItemId preview_owner_ = 0;
  // The layer the marker's cell belongs to: the item's stand-in while there is one, else its own;
  // *drawn says whether it is on the screen.
  views::MeshLayer* marked_layer(ItemId item, bool* drawn);
  views::MarkerLayer marker_;
  ItemId marker_item_ = 0;
  Index marker_cell_ = -1;
  vtkSmartPointer<vtkRenderer> compare_right_;
  std::unique_ptr<views::MeshLayer> compare_right_layer_;
  vtkSmartPointer<vtkTextActor> left_label_, right_label_;
  ItemId compare_left_ = 0, compare_right_id_ = 0;
  ItemId active_ = 0, legend_item_ = 0;
  std::optional<CollisionView> collision_;
  std::unique_ptr<views::MeshLayer> stand_in_;
  ItemId stand_in_owner_ = 0;
  std::unique_ptr<views::MeshLayer> collision_free_;
  void apply_collision_view();
  std::map<ItemId, Display> displays_;
  Display default_;
  bool clip_on_ = false, parallel_ = false, parallel_forced_ = false;
  int clip_axis_ = 0;
  double clip_fraction_ = 0.5;
};

}  // namespace amesh::app
