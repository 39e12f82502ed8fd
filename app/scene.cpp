#include "app/scene.h"

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace amesh::app {

Scene::Scene(Document* document, views::VtkViewport* viewport, QObject* parent) : QObject(parent), doc_(document), view_(viewport) {
  overlay_.add_to(view_->renderer());
  overlay_.set_visible(false);
  connect(doc_, &Document::item_added, this, [this] { sync(); });
  connect(doc_, &Document::item_removed, this, [this] { sync(); });
  connect(doc_, &Document::item_changed, this, [this] { sync(); });
}

Scene::~Scene() = default;

views::MeshLayer* Scene::mesh_layer(ItemId id) {
  auto it = meshes_.find(id);
  return it == meshes_.end() ? nullptr : it->second.get();
}

void Scene::apply_style(views::MeshLayer& layer) {
  layer.set_colouring(colouring_);
  layer.set_edges(edges_);
  layer.set_wireframe(wireframe_);
  layer.set_clip(clip_on_, clip_axis_, clip_fraction_);
}

void Scene::add_layer(const Item& item) {
  if (item.kind == ItemKind::Mesh && item.mesh) {
    auto layer = std::make_unique<views::MeshLayer>(item.mesh);
    apply_style(*layer);
    layer->add_to(view_->renderer());
    layer->set_visible(item.visible);
    meshes_[item.id] = std::move(layer);
  } else if (item.kind == ItemKind::Image && item.image) {
    auto layer = std::make_unique<views::ImageLayer>(*item.image);
    layer->add_to(view_->renderer());
    layer->set_visible(item.visible);
    images_[item.id] = std::move(layer);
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
}

void Scene::sync() {
  // Layers of items that are gone.
  std::vector<ItemId> stale;
  for (const auto& [id, layer] : meshes_)
    if (!doc_->find(id)) stale.push_back(id);
  for (const auto& [id, layer] : images_)
    if (!doc_->find(id)) stale.push_back(id);
  for (ItemId id : stale) remove_layer(id);
  bool added = false;
  for (const Item& item : doc_->items()) {
    const bool known = meshes_.count(item.id) || images_.count(item.id);
    if (!known) {
      add_layer(item);
      added = true;
    } else if (auto* m = mesh_layer(item.id)) {
      m->set_visible(item.visible);
    } else if (auto it = images_.find(item.id); it != images_.end()) {
      it->second->set_visible(item.visible);
    }
  }
  update_projection();
  if (added && first_layer_) {
    first_layer_ = false;
    reset_camera();
  }
  if (doc_->items().empty()) first_layer_ = true;
  emit layers_changed();
  render();
}

void Scene::update_projection() {
  // 2D content (images and meshes in the plane) is looked at from above, in parallel projection.
  bool all_2d = !doc_->items().empty();
  for (const Item& item : doc_->items())
    if (item.kind == ItemKind::Mesh && item.mesh && item.mesh->dimension == 3) all_2d = false;
  if (all_2d && !parallel_forced_) {
    if (!parallel_) {
      parallel_ = true;
      view_->renderer()->GetActiveCamera()->ParallelProjectionOn();
    }
  } else if (!all_2d && !parallel_forced_ && parallel_) {
    parallel_ = false;
    view_->renderer()->GetActiveCamera()->ParallelProjectionOff();
  }
}

void Scene::set_colouring(views::Colouring colouring) {
  colouring_ = colouring;
  for (auto& [id, layer] : meshes_) layer->set_colouring(colouring);
  render();
}

void Scene::set_edges(bool on) {
  edges_ = on;
  for (auto& [id, layer] : meshes_) layer->set_edges(on);
  render();
}

void Scene::set_wireframe(bool on) {
  wireframe_ = on;
  for (auto& [id, layer] : meshes_) layer->set_wireframe(on);
  render();
}

void Scene::set_clip(bool on, int axis, double fraction) {
  clip_on_ = on;
  clip_axis_ = axis;
  clip_fraction_ = fraction;
  for (auto& [id, layer] : meshes_) layer->set_clip(on, axis, fraction);
  render();
}

void Scene::set_parallel(bool on) {
  parallel_ = on;
  parallel_forced_ = true;
  view_->renderer()->GetActiveCamera()->SetParallelProjection(on);
  if (compare_right_) compare_right_->GetActiveCamera()->SetParallelProjection(on);
  render();
}

void Scene::reset_camera() {
  vtkRenderer* r = view_->renderer();
  if (parallel_) {
    vtkCamera* cam = r->GetActiveCamera();
    cam->SetPosition(0, 0, 1);
    cam->SetFocalPoint(0, 0, 0);
    cam->SetViewUp(0, 1, 0);
  } else {
    // 3D: an oblique view, z up.
    vtkCamera* cam = r->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(1.0, -1.6, 1.1);
    cam->SetViewUp(0, 0, 1);
  }
  r->ResetCamera();
  r->GetActiveCamera()->Zoom(1.2);
  r->ResetCameraClippingRange();
  if (compare_right_) compare_right_->ResetCameraClippingRange();
  render();
}

void Scene::view_along(int axis, int sign) {
  vtkCamera* cam = view_->renderer()->GetActiveCamera();
  double pos[3] = {0, 0, 0};
  pos[axis] = sign > 0 ? 1.0 : -1.0;
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(pos);
  cam->SetViewUp(0, axis == 2 ? 1 : 0, axis == 2 ? 0 : 1);
  view_->renderer()->ResetCamera();
  cam->Zoom(1.3);
  render();
}

void Scene::fly_to(ItemId item, Index cell) {
  views::MeshLayer* layer = mesh_layer(item);
  if (!layer || cell < 0 || static_cast<std::size_t>(cell) >= layer->mesh().cell_count()) return;
  const auto c = layer->cell_centre(cell);
  const double size = std::max(layer->cell_size(cell), 1e-9);
  vtkCamera* cam = view_->renderer()->GetActiveCamera();
  double fp[3], pos[3];
  cam->GetFocalPoint(fp);
  cam->GetPosition(pos);
  double dir[3] = {pos[0] - fp[0], pos[1] - fp[1], pos[2] - fp[2]};
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  const double distance = 12.0 * size;
  for (double& d : dir) d = len > 0 ? d / len : 0;
  if (len <= 0) dir[2] = 1;
  cam->SetFocalPoint(c[0], c[1], c[2]);
  cam->SetPosition(c[0] + dir[0] * distance, c[1] + dir[1] * distance, c[2] + dir[2] * distance);
  if (cam->GetParallelProjection()) cam->SetParallelScale(4.0 * size);
  view_->renderer()->ResetCameraClippingRange();
  render();
}

void Scene::set_overlay(const std::vector<double>& xy) {
  overlay_.set_points(xy);
  overlay_.set_visible(true);
  render();
}

void Scene::clear_overlay() {
  overlay_.set_points({});
  overlay_.set_visible(false);
  render();
}

std::size_t Scene::overlay_count() const { return overlay_.count(); }

void Scene::set_preview(std::shared_ptr<const Mesh> mesh) {
  if (preview_) preview_->remove_from(view_->renderer());
  preview_.reset();
  if (mesh) {
    preview_ = std::make_unique<views::MeshLayer>(std::move(mesh));
    preview_->set_wireframe(true);
    preview_->set_solid_colour(0.1, 0.3, 0.85);
    preview_->set_opacity(0.55);
    preview_->set_colouring(views::Colouring::Solid);
    preview_->add_to(view_->renderer());
  }
  render();
}

std::optional<Pick> Scene::pick(int x, int y) {
  // The topmost item under the cursor: later items are drawn over earlier ones.
  std::optional<Pick> best;
  for (auto it = doc_->items().rbegin(); it != doc_->items().rend(); ++it) {
    views::MeshLayer* layer = mesh_layer(it->id);
    if (!layer || !it->visible) continue;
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
  // The main renderer shows the left item only; a second renderer with the same camera the right.
  for (auto& [id, layer] : meshes_) layer->set_visible(id == left);
  for (auto& [id, layer] : images_) layer->set_visible(false);
  view_->renderer()->SetViewport(0.0, 0.0, 0.5, 1.0);
  compare_right_ = vtkSmartPointer<vtkRenderer>::New();
  compare_right_->SetViewport(0.5, 0.0, 1.0, 1.0);
  compare_right_->SetBackground(0.96, 0.96, 0.97);
  compare_right_->SetBackground2(0.78, 0.81, 0.86);
  compare_right_->GradientBackgroundOn();
  compare_right_->SetActiveCamera(view_->renderer()->GetActiveCamera());
  compare_right_layer_ = std::make_unique<views::MeshLayer>(b->mesh);
  apply_style(*compare_right_layer_);
  compare_right_layer_->add_to(compare_right_);
  view_->render_window()->AddRenderer(compare_right_);
  reset_camera();
}

void Scene::end_compare() {
  if (!compare_right_) return;
  view_->render_window()->RemoveRenderer(compare_right_);
  compare_right_layer_.reset();
  compare_right_ = nullptr;
  view_->renderer()->SetViewport(0.0, 0.0, 1.0, 1.0);
  for (const Item& item : doc_->items()) {
    if (auto* m = mesh_layer(item.id)) m->set_visible(item.visible);
    if (auto it = images_.find(item.id); it != images_.end()) it->second->set_visible(item.visible);
  }
  render();
}

void Scene::render() { view_->request_render(); }

}  // namespace amesh::app
