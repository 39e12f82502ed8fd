// The scene's camera: projection, framing items, views along the axes and flying to a cell with
// its marker (the rest of the scene is in scene.cpp).
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

#include "app/scene.h"

namespace amesh::app {
namespace {

void merge_box(std::optional<std::array<double, 6>>& into, const std::array<double, 6>& b) {
  if (!into) {
    into = b;
    return;
  }
  for (std::size_t a = 0; a < 3; ++a) {
    (*into)[2 * a] = std::min((*into)[2 * a], b[2 * a]);
    (*into)[2 * a + 1] = std::max((*into)[2 * a + 1], b[2 * a + 1]);
  }
}

}  // namespace

bool Scene::all_2d() const {
  bool any = false;
  for (const Item& item : doc_->items()) {
    if (!doc_->shown(item.id)) continue;
    any = true;
    if (item.kind == ItemKind::Mesh && item.mesh && item.mesh->dimension == 3) return false;
    if (item.kind == ItemKind::Volume) return false;
    // A 2D item moved out of its plane is 3D content.
    const auto& m = item.transform.m;
    if (m[8] != 0 || m[9] != 0 || m[11] != 0 || m[2] != 0 || m[6] != 0) return false;
  }
  return any;
}

void Scene::update_projection() {
  // 2D content (images and meshes in the plane) is looked at from above, in parallel projection.
  if (parallel_forced_) return;
  const bool flat = all_2d();
  if (flat != parallel_) {
    parallel_ = flat;
    view_->renderer()->GetActiveCamera()->SetParallelProjection(flat);
    if (compare_right_) compare_right_->GetActiveCamera()->SetParallelProjection(flat);
  }
}

void Scene::set_parallel(bool on) {
  parallel_ = on;
  parallel_forced_ = true;
  view_->renderer()->GetActiveCamera()->SetParallelProjection(on);
  if (compare_right_) compare_right_->GetActiveCamera()->SetParallelProjection(on);
  render();
}

std::optional<std::array<double, 6>> Scene::item_bounds(ItemId id) const {
  const Item* item = doc_->find(id);
  if (!item) return std::nullopt;
  if (auto it = meshes_.find(id); it != meshes_.end()) return it->second->world_bounds();
  if (item->image)
    return item->transform.apply_to_box({0, double(item->image->width), 0, double(item->image->height), 0, 0});
  if (item->volume) {
    const volume::Volume& v = *item->volume;
    std::array<double, 6> box{};
    for (std::size_t d = 0; d < 3; ++d) {
      box[2 * d] = v.origin[d] - 0.5 * v.spacing[d];
      box[2 * d + 1] = v.origin[d] + (static_cast<double>(v.dims[d]) - 0.5) * v.spacing[d];
    }
    return item->transform.apply_to_box(box);
  }
  return std::nullopt;
}

void Scene::reset_camera() {
  std::vector<ItemId> shown;
  for (const Item& item : doc_->items())
    if (doc_->shown(item.id) && (!comparing() || item.id == compare_left_ || item.id == compare_right_id_))
      shown.push_back(item.id);
  frame(shown, true);
}

void Scene::frame(const std::vector<ItemId>& items, bool reorient) {
  std::optional<std::array<double, 6>> box;
  for (ItemId id : items)
    if (auto b = item_bounds(id)) merge_box(box, *b);
  if (!box) {
    view_->renderer()->ResetCamera();
    render();
    return;
  }
  fit(*box, reorient);
}

void Scene::fit(const std::array<double, 6>& b, bool reorient) {
  vtkRenderer* r = view_->renderer();
  vtkCamera* cam = r->GetActiveCamera();
  const double centre[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  double dir[3];  // from the focal point towards the camera
  if (reorient) {
    if (all_2d()) {
      dir[0] = 0, dir[1] = 0, dir[2] = 1;
      cam->SetViewUp(0, 1, 0);
    } else {
      dir[0] = 1.0, dir[1] = -1.6, dir[2] = 1.1;
      cam->SetViewUp(0, 0, 1);
    }
  } else {
    double pos[3], fp[3];
    cam->GetPosition(pos);
    cam->GetFocalPoint(fp);
    for (int k = 0; k < 3; ++k) dir[k] = pos[k] - fp[k];
  }
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (double& d : dir) d /= len > 0 ? len : 1;
  cam->SetFocalPoint(centre);
  cam->SetPosition(centre[0] + dir[0], centre[1] + dir[1], centre[2] + dir[2]);
  cam->OrthogonalizeViewUp();
  // The corners of the box in the camera's frame: right, up, towards the camera.
  double up[3];
  cam->GetViewUp(up);
  const double right[3] = {up[1] * dir[2] - up[2] * dir[1], up[2] * dir[0] - up[0] * dir[2],
                           up[0] * dir[1] - up[1] * dir[0]};
  const int* size = r->GetSize();
  const double aspect = size && size[0] > 0 && size[1] > 0 ? double(size[0]) / double(size[1]) : 4.0 / 3.0;
  const double margin = 1.06;
  const double half = 0.5 * cam->GetViewAngle() * 3.14159265358979323846 / 180.0;
  const double t = std::tan(half);
  double scale = 0, distance = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {b[(corner & 1) ? 1 : 0] - centre[0], b[(corner & 2) ? 3 : 2] - centre[1],
                         b[(corner & 4) ? 5 : 4] - centre[2]};
    const double x = p[0] * right[0] + p[1] * right[1] + p[2] * right[2];
    const double y = p[0] * up[0] + p[1] * up[1] + p[2] * up[2];
    const double z = p[0] * dir[0] + p[1] * dir[1] + p[2] * dir[2];
    const double need = std::max(std::abs(y), std::abs(x) / aspect) * margin;
    scale = std::max(scale, need);
    distance = std::max(distance, need / t + z);
  }
  if (!(scale > 0)) scale = 1;
  distance = std::max(distance, scale / t);
  cam->SetParallelScale(scale);
  cam->SetPosition(centre[0] + dir[0] * distance, centre[1] + dir[1] * distance, centre[2] + dir[2] * distance);
  r->ResetCameraClippingRange();
  if (compare_right_) compare_right_->ResetCameraClippingRange();
  render();
}

void Scene::view_along(int axis, int sign) {
  vtkCamera* cam = view_->renderer()->GetActiveCamera();
  double pos[3] = {0, 0, 0}, fp[3];
  cam->GetFocalPoint(fp);
  pos[axis] = sign > 0 ? 1.0 : -1.0;
  cam->SetPosition(fp[0] + pos[0], fp[1] + pos[1], fp[2] + pos[2]);
  cam->SetViewUp(0, axis == 2 ? 1 : 0, axis == 2 ? 0 : 1);
  std::vector<ItemId> shown;
  for (const Item& item : doc_->items())
    if (doc_->shown(item.id)) shown.push_back(item.id);
  frame(shown, false);
}

void Scene::fly_to(ItemId item, Index cell) {
  bool on_screen = false;
  views::MeshLayer* layer = marked_layer(item, &on_screen);
  if (!layer || cell < 0 || static_cast<std::size_t>(cell) >= layer->mesh().cell_count()) return;
  const auto c = layer->cell_centre(cell);
  const double size = std::max(layer->cell_size(cell), 1e-12);
  vtkCamera* cam = view_->renderer()->GetActiveCamera();
  double fp[3], pos[3];
  cam->GetFocalPoint(fp);
  cam->GetPosition(pos);
  double dir[3] = {pos[0] - fp[0], pos[1] - fp[1], pos[2] - fp[2]};
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (double& d : dir) d = len > 0 ? d / len : 0;
  if (len <= 0) dir[2] = 1;
  // The cell takes about a quarter of the view's height; a closer view stays as close (never
  // zooming out), as long as the whole cell fits.
  const double t = std::tan(0.5 * cam->GetViewAngle() * 3.14159265358979323846 / 180.0);
  const double target = 2.0 * size / t, closest = 0.6 * size / t;
  const double distance = std::max(closest, std::min(len > 0 ? len : target, target));
  cam->SetFocalPoint(c[0], c[1], c[2]);
  cam->SetPosition(c[0] + dir[0] * distance, c[1] + dir[1] * distance, c[2] + dir[2] * distance);
  if (cam->GetParallelProjection())
    cam->SetParallelScale(std::max(0.6 * size, std::min(cam->GetParallelScale(), 2.0 * size)));
  view_->renderer()->ResetCameraClippingRange();
  mark_cell(item, cell);
}

void Scene::mark_cell(ItemId item, Index cell) {
  bool on_screen = false;
  views::MeshLayer* layer = marked_layer(item, &on_screen);
  if (!layer || cell < 0 || static_cast<std::size_t>(cell) >= layer->mesh().cell_count()) return;
  marker_item_ = item;
  marker_cell_ = cell;
  marker_.set_position(layer->cell_centre(cell));
  marker_.set_visible(on_screen && layer->kept_by_clip(cell));
  render();
}

void Scene::clear_marker() {
  marker_item_ = 0;
  marker_cell_ = -1;
  marker_.set_visible(false);
  render();
}

bool Scene::marker_shown() const { return marker_.visible(); }

}  // namespace amesh::app
