#include "app/scene.h"

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

namespace amesh::app {
namespace {

vtkSmartPointer<vtkTextActor> make_label() {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->GetTextProperty()->SetFontSize(15);
  t->GetTextProperty()->SetColor(0.1, 0.1, 0.15);
  t->GetTextProperty()->BoldOn();
  t->GetTextProperty()->ShadowOff();
  t->SetPosition(12, 12);
  return t;
}

}  // namespace

Scene::Scene(Document* document, views::VtkViewport* viewport, QObject* parent)
    : QObject(parent), doc_(document), view_(viewport) {
  overlay_.add_to(view_->renderer());
  marker_.add_to(view_->renderer());
  connect(doc_, &Document::item_added, this, [this] { sync(); });
  connect(doc_, &Document::item_removed, this, [this] { sync(); });
  connect(doc_, &Document::item_changed, this, [this] { sync(); });
}

Scene::~Scene() = default;

views::MeshLayer* Scene::mesh_layer(ItemId id) {
  auto it = meshes_.find(id);
  return it == meshes_.end() ? nullptr : it->second.get();
}

// A mesh of a 3D image (or one derived from it: refined, remeshed; `from` is its parent, or for a
// stand-in its owner): its regions (the labels) in the colours the image's slices draw.
void Scene::apply_label_colours(views::MeshLayer& layer, ItemId from) {
  const views::VolumeSliceLayer* image = nullptr;
  for (ItemId a = from; a && !image;) {
    image = volume_layer(a);
    const Item* ancestor = doc_->find(a);
    a = ancestor ? ancestor->parent : 0;
  }
  if (!image || !layer.mesh().has_regions()) return;
  std::map<Index, std::array<double, 3>> colours;
  for (const Index r : std::set<Index>(layer.mesh().regions.begin(), layer.mesh().regions.end())) {
    const auto c = image->label_colour(r);
    colours[r] = {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
  }
  layer.set_region_colours(colours);
}

views::VolumeSliceLayer* Scene::volume_layer(ItemId id) {
  auto it = volumes_.find(id);
  return it == volumes_.end() ? nullptr : it->second.get();
}

void Scene::set_volume_slice(ItemId id, int axis, std::int64_t index, std::vector<std::uint8_t> marks) {
  if (auto* v = volume_layer(id)) {
    v->set_marks(axis, index, std::move(marks));
    v->set_slice(axis, index);
    render();
  }
}

void Scene::set_volume_dimmed(ItemId id, const std::vector<std::int64_t>& labels) {
  if (auto* v = volume_layer(id)) {
    v->set_dimmed(labels);
    render();
  }
}

bool Scene::drawn(ItemId id) const {
  if (!doc_->shown(id)) return false;
  if (comparing()) return id == compare_left_ || id == compare_right_id_;
  return meshes_.count(id) || images_.count(id) || volumes_.count(id);
}

void Scene::apply_style(views::MeshLayer& layer, const Display& d) {
  layer.set_colouring(d.colouring);
  layer.set_edges(d.edges);
  layer.set_wireframe(d.wireframe);
  layer.set_opacity(d.opacity);
  layer.set_point_size(d.point_size);
  layer.set_clip(clip_on_, clip_axis_, clip_fraction_);
}

Display Scene::display(ItemId id) const {
  auto it = displays_.find(id);
  return it == displays_.end() ? default_ : it->second;
}

Display Scene::initial_display(const Item& item, const views::MeshLayer* layer) const {
  Display d = default_;
  if (auto it = displays_.find(item.parent); it != displays_.end()) d = it->second;
  if (layer && layer->has_image_colours() && d.colouring == views::Colouring::Solid)
    d.colouring = views::Colouring::ImageColour;
  if (layer && !layer->has_image_colours() && d.colouring == views::Colouring::ImageColour)
    d.colouring = views::Colouring::Solid;
  return d;
}

void Scene::set_display(ItemId id, const Display& d) {
  apply_display(id, d);
  sync();
}

void Scene::apply_display(ItemId id, const Display& d) {
  if (!doc_->find(id)) return;
  displays_[id] = d;
  if (auto* m = mesh_layer(id)) apply_style(*m, d);
  if (auto it = images_.find(id); it != images_.end()) it->second->set_opacity(d.opacity);
  if (stand_in_ && stand_in_owner_ == id) apply_style(*stand_in_, d);
  if (collision_free_ && collision_ && collision_->a == id) apply_style(*collision_free_, d);
  if (compare_right_layer_ && id == compare_left_) apply_style(*compare_right_layer_, d);
}

void Scene::add_layer(const Item& item) {
  if (item.kind == ItemKind::Mesh && item.mesh) {
    auto layer = std::make_unique<views::MeshLayer>(item.mesh, item.evaluation ? item.evaluation->neighbours : nullptr);
    if (!item.region_names.empty()) layer->set_region_names(item.region_names);
    apply_label_colours(*layer, item.parent);
    if (!displays_.count(item.id)) displays_[item.id] = initial_display(item, layer.get());
    apply_style(*layer, displays_[item.id]);
    layer->add_to(view_->renderer());
    meshes_[item.id] = std::move(layer);
  } else if (item.kind == ItemKind::Image && item.image) {
    auto layer = std::make_unique<views::ImageLayer>(*item.image);
    if (!displays_.count(item.id)) displays_[item.id] = initial_display(item, nullptr);
    layer->set_opacity(displays_[item.id].opacity);
    layer->add_to(view_->renderer());
    images_[item.id] = std::move(layer);
  } else if (item.kind == ItemKind::Volume && item.volume) {
    auto layer = std::make_unique<views::VolumeSliceLayer>(item.volume);
    if (!displays_.count(item.id)) displays_[item.id] = initial_display(item, nullptr);
    layer->add_to(view_->renderer());
    volumes_[item.id] = std::move(layer);
  }
}

void Scene::remove_layer(ItemId id) {
  if (auto it = meshes_.find(id); it != meshes_.end()) {
    it->second->remove_from(view_->renderer());
    meshes_.erase(it);
  }
  if (auto it = images_.find(id); it != images_.end()) {
    it->second->remove_from(view_->renderer());
    images_.erase(it);
  }
  if (auto it = volumes_.find(id); it != volumes_.end()) {
    it->second->remove_from(view_->renderer());
    volumes_.erase(it);
  }
}

// The one update path: everything drawn follows from the document and the view state here.
void Scene::sync() {
  // A comparison ends when either of its items leaves the document.
  if (comparing() && (!doc_->find(compare_left_) || !doc_->find(compare_right_id_))) {
    end_compare();
    emit compare_ended();
  }
  const std::vector<ItemId> opened = sync_layers();
  sync_stand_in();
  sync_owned();
  sync_legend();
  apply_collision_view();
  update_projection();
  if (!opened.empty()) frame(opened);
  emit layers_changed();
  render();
}

std::vector<ItemId> Scene::sync_layers() {
  std::vector<ItemId> stale;
  for (const auto& [id, layer] : meshes_)
    if (!doc_->find(id)) stale.push_back(id);
  for (const auto& [id, layer] : images_)
    if (!doc_->find(id)) stale.push_back(id);
  for (const auto& [id, layer] : volumes_)
    if (!doc_->find(id)) stale.push_back(id);
  for (ItemId id : stale) remove_layer(id);
  std::vector<ItemId> opened;
  for (const Item& item : doc_->items()) {
    if (!meshes_.count(item.id) && !images_.count(item.id) && !volumes_.count(item.id)) {
      add_layer(item);
      if (seen_.insert(item.id).second && item.parent == 0 && !item.derived) opened.push_back(item.id);
    }
    const bool shown = doc_->shown(item.id) && (!comparing() || item.id == compare_left_);
    if (auto* m = mesh_layer(item.id)) {
      m->set_transform(item.transform);
      m->set_visible(shown);
    } else if (auto it = images_.find(item.id); it != images_.end()) {
      it->second->set_transform(item.transform);
      it->second->set_visible(shown);
    } else if (auto v = volumes_.find(item.id); v != volumes_.end()) {
      v->second->set_transform(item.transform);
      v->second->set_visible(shown);
    }
  }
  if (comparing()) {
    if (const Item* right = doc_->find(compare_right_id_)) {
      compare_right_layer_->set_transform(right->transform);
      compare_right_layer_->set_visible(doc_->shown(compare_right_id_));
    }
  }
  return opened;
}

// A stand-in replaces its item's layer while it lasts.
void Scene::sync_stand_in() {
  if (stand_in_ && !doc_->find(stand_in_owner_)) {
    stand_in_->remove_from(view_->renderer());
    stand_in_.reset();
    stand_in_owner_ = 0;
  }
  if (!stand_in_) return;
  const Item* owner = doc_->find(stand_in_owner_);
  if (auto* m = mesh_layer(stand_in_owner_)) m->set_visible(false);
  // Drawn while the item or one of its children (e.g. the refinement's result, which hides the
  // item when it is added) is shown; those are drawn in its place.
  bool shown = doc_->shown(stand_in_owner_);
  for (ItemId child : doc_->children(stand_in_owner_)) {
    shown |= doc_->shown(child);
    if (auto* m = mesh_layer(child)) m->set_visible(false);
  }
  stand_in_->set_transform(owner->transform);
  stand_in_->set_visible(shown && !comparing());
}

// The overlay, the preview and the marker belong to an item: drawn with it, placed with it.
void Scene::sync_owned() {
  if (overlay_owner_ && !doc_->find(overlay_owner_)) clear_overlay();
  // The image panel's overlay and preview are drawn while their image is the selected item (or
  // none is): over another item, e.g. the image's mesh in the Quality panel, they showed the
  // panel's parameters through that mesh (issue 27).
  const Item* owner = doc_->find(overlay_owner_);
  overlay_.set_visible(owner && doc_->shown(owner->id) && !comparing() && (active_ == 0 || active_ == owner->id));
  if (owner) overlay_.set_transform(owner->transform);
  if (preview_ && !doc_->find(preview_owner_)) {
    preview_->remove_from(view_->renderer());
    preview_.reset();
    preview_owner_ = 0;
  }
  if (preview_) {
    const Item* p = doc_->find(preview_owner_);
    preview_->set_transform(p->transform);
    preview_->set_visible(doc_->shown(preview_owner_) && !comparing() && (active_ == 0 || active_ == preview_owner_));
  }
  if (marker_item_ && !doc_->find(marker_item_)) clear_marker();
  if (marker_item_) {
    bool on_screen = false;
    views::MeshLayer* layer = marked_layer(marker_item_, &on_screen);
    const bool ok = layer && marker_cell_ >= 0 && static_cast<std::size_t>(marker_cell_) < layer->mesh().cell_count();
    if (ok) marker_.set_position(layer->cell_centre(marker_cell_));
    marker_.set_visible(ok && on_screen && layer->kept_by_clip(marker_cell_));
  }
}

views::MeshLayer* Scene::marked_layer(ItemId item, bool* on_screen) {
  if (stand_in_ && stand_in_owner_ == item) {
    *on_screen = stand_in_->visible();
    return stand_in_.get();
  }
  *on_screen = drawn(item);
  return mesh_layer(item);
}

// One legend: the active item's when it is drawn, else the last drawn mesh's.
void Scene::sync_legend() {
  legend_item_ = 0;
  if (mesh_layer(active_) && drawn(active_) && (!comparing() || active_ == compare_left_)) legend_item_ = active_;
  for (auto it = doc_->items().rbegin(); !legend_item_ && it != doc_->items().rend(); ++it)
    if (mesh_layer(it->id) && drawn(it->id) && (!comparing() || it->id == compare_left_)) legend_item_ = it->id;
  for (auto& [id, layer] : meshes_) layer->set_legend_allowed(id == legend_item_);
}

void Scene::set_collision_view(CollisionView view) {
  const bool same_pair = collision_ && collision_->a == view.a && collision_->b == view.b;
  if (!same_pair) clear_collision_view();
  collision_ = std::move(view);
  sync();
}

void Scene::clear_collision_view() {
  if (!collision_) return;
  const CollisionView old = *collision_;
  collision_.reset();
  if (auto* a = mesh_layer(old.a)) {
    a->set_edges(display(old.a).edges);
    a->set_highlight({});
    a->set_highlight_colour(views::MeshLayer::kHighlightColour, views::MeshLayer::kHighlightEdges);
  }
  if (auto* b = mesh_layer(old.b)) {
    const Display db = display(old.b);
    b->set_edges(db.edges);
    b->set_highlight_edges(true);
    b->set_highlight({});
    b->set_highlight_colour(views::MeshLayer::kHighlightColour, views::MeshLayer::kHighlightEdges);
    b->set_solid_colour(views::MeshLayer::kSolidColour[0], views::MeshLayer::kSolidColour[1],
                        views::MeshLayer::kSolidColour[2]);
    b->set_opacity(db.opacity);
  }
  if (collision_free_) {
    collision_free_->remove_from(view_->renderer());
    collision_free_.reset();
  }
  sync();
}

// Part of sync(): the preview's placement of B and its highlights, after the document's.
void Scene::apply_collision_view() {
  if (!collision_) return;
  views::MeshLayer* a = mesh_layer(collision_->a);
  views::MeshLayer* b = mesh_layer(collision_->b);
  if (!a || !b || comparing()) {
    collision_.reset();  // A or B left the document: the preview ends (layers are gone or reset by the compare)
    if (collision_free_) {
      collision_free_->remove_from(view_->renderer());
      collision_free_.reset();
    }
    return;
  }
  const Item* item_a = doc_->find(collision_->a);
  // Lighter drawing while the preview runs (a software renderer draws edges and translucent
  // faces slowly): no edges on the faded meshes nor on B's holding cells.
  a->set_edges(false);
  b->set_edges(false);
  b->set_highlight_edges(false);
  b->set_transform(collision_->b_placement);
  b->set_solid_colour(0.25, 0.45, 0.85);
  b->set_highlight_colour({1.0, 0.8, 0.1}, {0.45, 0.3, 0.0});
  b->set_highlight(collision_->involved);
  if (collision_->involved.empty()) b->set_opacity(0.35);
  a->set_highlight_colour({0.9, 0.08, 0.08}, {0.4, 0.0, 0.0});
  if (collision_->a_free) {
    // Removed cells hidden: A's layer gives way to the collision-free mesh.
    if (!collision_free_ || &collision_free_->mesh() != collision_->a_free.get()) {
      if (collision_free_) collision_free_->remove_from(view_->renderer());
      collision_free_ = std::make_unique<views::MeshLayer>(collision_->a_free);
      apply_style(*collision_free_, display(collision_->a));
      collision_free_->add_to(view_->renderer());
    }
    collision_free_->set_transform(item_a->transform);
    collision_free_->set_visible(doc_->shown(collision_->a));
    a->set_highlight({});
    a->set_visible(false);
  } else {
    if (collision_free_) {
      collision_free_->remove_from(view_->renderer());
      collision_free_.reset();
    }
    a->set_highlight(collision_->tagged);
  }
}

void Scene::set_active(ItemId id) {
  if (active_ == id) return;
  active_ = id;
  sync();
}

void Scene::edit_all_displays(const std::function<void(Display&)>& change) {
  change(default_);
  for (const Item& item : doc_->items()) {
    Display d = display(item.id);
    change(d);
    apply_display(item.id, d);
  }
  sync();
}

void Scene::set_colouring(views::Colouring colouring) {
  edit_all_displays([colouring](Display& d) { d.colouring = colouring; });
}

void Scene::set_edges(bool on) {
  edit_all_displays([on](Display& d) { d.edges = on; });
}

void Scene::set_wireframe(bool on) {
  edit_all_displays([on](Display& d) { d.wireframe = on; });
}

void Scene::set_clip(bool on, int axis, double fraction) {
  clip_on_ = on;
  clip_axis_ = axis;
  clip_fraction_ = fraction;
  for (auto& [id, layer] : meshes_) layer->set_clip(on, axis, fraction);
  if (compare_right_layer_) compare_right_layer_->set_clip(on, axis, fraction);
  if (stand_in_) stand_in_->set_clip(on, axis, fraction);
  bool on_screen = false;
  if (views::MeshLayer* m = marker_item_ ? marked_layer(marker_item_, &on_screen) : nullptr)
    marker_.set_visible(on_screen && m->kept_by_clip(marker_cell_));
  render();
}

void Scene::set_overlay(ItemId owner, const std::vector<std::uint8_t>& mask, int width, int height) {
  overlay_owner_ = owner;
  overlay_.set_mask(mask, width, height);
  const Item* item = doc_->find(owner);
  if (item) overlay_.set_transform(item->transform);
  overlay_.set_visible(item && doc_->shown(owner) && !comparing());
  render();
}

void Scene::set_overlay_points(ItemId owner, const std::vector<double>& xy) {
  overlay_owner_ = owner;
  overlay_.set_points(xy);
  const Item* item = doc_->find(owner);
  if (item) overlay_.set_transform(item->transform);
  overlay_.set_visible(item && doc_->shown(owner) && !comparing());
  render();
}

void Scene::clear_overlay() {
  overlay_owner_ = 0;
  overlay_.clear();
  render();
}

std::size_t Scene::overlay_count() const { return overlay_owner_ ? overlay_.count() : 0; }
bool Scene::overlay_drawn() const {
  return overlay_owner_ && overlay_.count() > 0 && doc_->shown(overlay_owner_) && !comparing() &&
         (active_ == 0 || active_ == overlay_owner_);
}

void Scene::set_preview(ItemId owner, std::shared_ptr<const Mesh> mesh) {
  if (preview_) preview_->remove_from(view_->renderer());
  preview_.reset();
  preview_owner_ = 0;
  const Item* item = doc_->find(owner);
  if (mesh && item) {
    preview_owner_ = owner;
    preview_ = std::make_unique<views::MeshLayer>(std::move(mesh));
    preview_->set_wireframe(true);
    preview_->set_solid_colour(0.1, 0.3, 0.85);
    preview_->set_opacity(1.0);  // opaque thin lines: no translucent pass
    preview_->set_colouring(views::Colouring::Solid);
    preview_->set_legend_allowed(false);
    preview_->set_transform(item->transform);
    preview_->add_to(view_->renderer());
    preview_->set_visible(doc_->shown(owner) && !comparing());
  }
  render();
}

void Scene::set_stand_in(ItemId owner, std::shared_ptr<const Mesh> mesh,
                         std::shared_ptr<const MeshEvaluation> evaluation, const std::vector<Index>& marked) {
  if (stand_in_) stand_in_->remove_from(view_->renderer());
  stand_in_.reset();
  stand_in_owner_ = 0;
  if (mesh && doc_->find(owner)) {
    stand_in_owner_ = owner;
    stand_in_ = std::make_unique<views::MeshLayer>(mesh, evaluation ? evaluation->neighbours : nullptr);
    if (evaluation) {
      stand_in_->set_quality(evaluation->cells.shape, 0.0, 1.0, "shape", true);
      stand_in_->set_classes(evaluation->cells.classification);
    }
    apply_label_colours(*stand_in_, owner);
    apply_style(*stand_in_, display(owner));
    stand_in_->set_highlight(marked);
    stand_in_->add_to(view_->renderer());
  }
  sync();
}

void Scene::clear_stand_in() {
  if (!stand_in_) return;
  set_stand_in(0, nullptr, nullptr);
}

bool Scene::preview_drawn() const {
  return preview_ && doc_->shown(preview_owner_) && !comparing() && (active_ == 0 || active_ == preview_owner_);
}

std::optional<Pick> Scene::pick(int x, int y) {
  // The topmost item under the cursor: later items are drawn over earlier ones.
  std::optional<Pick> best;
  for (auto it = doc_->items().rbegin(); it != doc_->items().rend(); ++it) {
    views::MeshLayer* layer = mesh_layer(it->id);
    if (!layer || !drawn(it->id)) continue;
    std::array<double, 3> position{};
    if (auto cell = layer->pick(view_->renderer(), x, y, &position)) {
      best = Pick{it->id, *cell, position};
      break;
    }
  }
  return best;
}

void Scene::compare(ItemId left, ItemId right) {
  end_compare();
  const Item* a = doc_->find(left);
  const Item* b = doc_->find(right);
  if (!a || !b || !a->mesh || !b->mesh) return;
  compare_left_ = left;
  compare_right_id_ = right;
  view_->renderer()->SetViewport(0.0, 0.0, 0.5, 1.0);
  compare_right_ = vtkSmartPointer<vtkRenderer>::New();
  compare_right_->SetViewport(0.5, 0.0, 1.0, 1.0);
  compare_right_->SetBackground(0.96, 0.96, 0.97);
  compare_right_->SetBackground2(0.78, 0.81, 0.86);
  compare_right_->GradientBackgroundOn();
  compare_right_->SetActiveCamera(view_->renderer()->GetActiveCamera());
  compare_right_layer_ = std::make_unique<views::MeshLayer>(b->mesh);
  // Both sides in the left item's display and on one scale (app/quality_panel.cpp set_compare),
  // each with its legend.
  apply_style(*compare_right_layer_, display(left));
  compare_right_layer_->add_to(compare_right_);
  left_label_ = make_label();
  left_label_->SetInput(a->name.toUtf8().constData());
  view_->renderer()->AddViewProp(left_label_);
  right_label_ = make_label();
  right_label_->SetInput(b->name.toUtf8().constData());
  compare_right_->AddViewProp(right_label_);
  view_->render_window()->AddRenderer(compare_right_);
  sync();
  reset_camera();
}

void Scene::end_compare() {
  if (!compare_right_) return;
  view_->render_window()->RemoveRenderer(compare_right_);
  view_->renderer()->RemoveViewProp(left_label_);
  left_label_ = nullptr;
  right_label_ = nullptr;
  compare_right_layer_.reset();
  compare_right_ = nullptr;
  compare_left_ = compare_right_id_ = 0;
  view_->renderer()->SetViewport(0.0, 0.0, 1.0, 1.0);
  sync();
}

void Scene::render() {
  // Depth peeling sorts translucent fragments; it costs several passes over the whole viewport
  // (65 ms a frame in software on a megapixel image), so it is on only while something drawn
  // needs it: a mesh faded behind a highlight and coloured per cell (faces of one colour and one
  // opacity blend to the same result in any order). Images, the overlay and the preview are opaque.
  bool peel = false;
  auto needs_peeling = [](const views::MeshLayer& layer) {
    return layer.visible() && layer.translucent() && layer.colouring() != views::Colouring::Solid;
  };
  for (const auto& [id, layer] : meshes_) peel = peel || (needs_peeling(*layer) && drawn(id));
  if (compare_right_layer_ && needs_peeling(*compare_right_layer_)) peel = true;
  if (stand_in_ && needs_peeling(*stand_in_)) peel = true;
  view_->renderer()->SetUseDepthPeeling(peel);
  if (compare_right_) compare_right_->SetUseDepthPeeling(peel);
  view_->request_render();
}

}  // namespace amesh::app
