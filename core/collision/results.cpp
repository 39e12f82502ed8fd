// What a run's answers make: the placements along a path, the collision-free mesh of A, A
// merged with B, and boxes (collision.h).
#include "core/collision/collision.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/numbers.h"
#include "core/parallel.h"
#include "core/topology.h"

namespace amesh::collision {

using detail::mesh_kind;

void check_path(const Path& path) {
  auto finite = [](const std::array<double, 3>& v, const char* what) {
    for (double x : v)
      if (!std::isfinite(x)) throw InvalidArgumentError(std::string("the path's ") + what + " must be finite numbers");
  };
  finite(path.move, "move");
  finite(path.axis, "axis");
  finite(path.pivot, "pivot");
  if (!std::isfinite(path.degrees)) throw InvalidArgumentError("the path's rotation angle must be a finite number");
  if (path.degrees != 0 && path.axis == std::array<double, 3>{0, 0, 0})
    throw InvalidArgumentError("the path's rotation axis 0,0,0 has no direction");
  for (const Keyframe& k : path.keyframes) {
    finite(k.move, "keyframe positions");
    if (!std::isfinite(k.degrees)) throw InvalidArgumentError("the path's keyframe angles must be finite numbers");
  }
  check_range(path.steps, 0, kMaxSteps, "the path's steps");
}

Transform Path::at(double t, const Transform& start) const {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  std::array<double, 3> mv{};
  double deg = 0;
  if (!keyframes.empty()) {
    if (keyframes.size() == 1) {
      mv = keyframes[0].move;
      deg = keyframes[0].degrees;
    } else {
      const double s = t * static_cast<double>(keyframes.size() - 1);
      const std::size_t i = std::min(static_cast<std::size_t>(s), keyframes.size() - 2);
      const double f = s - static_cast<double>(i);
      for (std::size_t k = 0; k < 3; ++k) mv[k] = keyframes[i].move[k] * (1 - f) + keyframes[i + 1].move[k] * f;
      deg = keyframes[i].degrees * (1 - f) + keyframes[i + 1].degrees * f;
    }
  } else {
    for (std::size_t k = 0; k < 3; ++k) mv[k] = move[k] * t;
    deg = degrees * t;
  }
  Transform motion = Transform::translation(mv[0], mv[1], mv[2]);
  if (deg != 0) motion = motion * Transform::rotation(deg, axis, pivot);
  return motion * start;
}

Mesh collision_free(const Mesh& a, const StepResult& result) {
  if (result.tagged.size() != a.cell_count())
    throw InvalidArgumentError("collision_free: the result belongs to another mesh");
  Mesh kept;
  kept.dimension = a.dimension;
  kept.cell_dimension = a.cell_dimension;
  kept.points = a.points;
  kept.vertex_attributes = a.vertex_attributes;
  const auto k = static_cast<std::size_t>(a.vertices_per_cell());
  for (const Attribute& at : a.cell_attributes) kept.cell_attributes.push_back({at.name, at.components, {}});
  for (std::size_t c = 0; c < a.cell_count(); ++c) {
    if (result.tagged[c]) continue;
    kept.cells.insert(kept.cells.end(), a.cells.begin() + static_cast<std::ptrdiff_t>(c * k),
                      a.cells.begin() + static_cast<std::ptrdiff_t>((c + 1) * k));
    if (a.has_regions()) kept.regions.push_back(a.regions[c]);
    for (std::size_t i = 0; i < a.cell_attributes.size(); ++i) {
      const Attribute& at = a.cell_attributes[i];
      const auto n = static_cast<std::size_t>(at.components);
      kept.cell_attributes[i].values.insert(kept.cell_attributes[i].values.end(),
                                            at.values.begin() + static_cast<std::ptrdiff_t>(c * n),
                                            at.values.begin() + static_cast<std::ptrdiff_t>((c + 1) * n));
    }
  }
  return compact_vertices(kept);
}

Mesh merge_with(const Mesh& a_free, const Mesh& b, const Transform& b_in_a) {
  if (a_free.cell_dimension != b.cell_dimension)
    throw InvalidMeshError("collision: only meshes of the same cell kind can be merged (A has " + mesh_kind(a_free) +
                           ", B " + mesh_kind(b) + ")");
  Mesh out;
  out.dimension = std::max(a_free.dimension, b.dimension);
  out.cell_dimension = a_free.cell_dimension;
  const auto d = static_cast<std::size_t>(out.dimension);
  auto append_points = [&](const Mesh& m, const Transform* t) {
    const auto dm = static_cast<std::size_t>(m.dimension);
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      std::array<double, 3> p{m.points[dm * v], m.points[dm * v + 1], dm == 3 ? m.points[dm * v + 2] : 0.0};
      if (t) p = t->apply(p);
      for (std::size_t k = 0; k < d; ++k) out.points.push_back(p[k]);
    }
  };
  append_points(a_free, nullptr);
  append_points(b, &b_in_a);
  out.cells = a_free.cells;
  const auto offset = static_cast<Index>(a_free.vertex_count());
  for (Index v : b.cells) out.cells.push_back(v + offset);
  Index max_a = 0;
  for (Index r : a_free.regions) max_a = std::max(max_a, r);
  out.regions.reserve(a_free.cell_count() + b.cell_count());
  for (std::size_t c = 0; c < a_free.cell_count(); ++c)
    out.regions.push_back(a_free.has_regions() ? a_free.regions[c] : 0);
  for (std::size_t c = 0; c < b.cell_count(); ++c)
    out.regions.push_back(max_a + 1 + (b.has_regions() ? b.regions[c] : 0));
  for (const Attribute& at : a_free.cell_attributes) {
    const Attribute* other = b.find_cell_attribute(at.name);
    if (!other || other->components != at.components) continue;
    Attribute merged = at;
    merged.values.insert(merged.values.end(), other->values.begin(), other->values.end());
    out.set_cell_attribute(std::move(merged));
  }
  for (const Attribute& at : a_free.vertex_attributes) {
    const Attribute* other = b.find_vertex_attribute(at.name);
    if (!other || other->components != at.components) continue;
    Attribute merged = at;
    merged.values.insert(merged.values.end(), other->values.begin(), other->values.end());
    out.set_vertex_attribute(std::move(merged));
  }
  Attribute part{"part", 1, {}};
  part.values.assign(a_free.cell_count(), 0.0);
  part.values.resize(a_free.cell_count() + b.cell_count(), 1.0);
  out.set_cell_attribute(std::move(part));
  return out;
}

std::array<double, 6> mesh_box(const Mesh& mesh) {
  std::array<double, 6> box{0, 0, 0, 0, 0, 0};
  const auto d = static_cast<std::size_t>(mesh.dimension);
  const std::size_t n = mesh.vertex_count();
  if (n == 0 || d == 0) return box;
  for (std::size_t k = 0; k < d && k < 3; ++k) {
    box[k] = std::numeric_limits<double>::infinity();
    box[3 + k] = -box[k];
  }
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t k = 0; k < d && k < 3; ++k) {
      box[k] = std::min(box[k], mesh.points[d * v + k]);
      box[3 + k] = std::max(box[3 + k], mesh.points[d * v + k]);
    }
  return box;
}

}  // namespace amesh::collision
