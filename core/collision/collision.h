// Inclusion and overlap tests between two meshes A and B (DOMAIN.md section 9), for a B that
// moves along a path.
//
// Rules (every decision uses the exact predicates of core/predicates.h on the
// coordinates as placed; see "Coordinates" below):
//   - Mode::Vertex (the thesis): a cell of A is tagged when one of its vertices lies strictly
//     inside a cell of B. B must fill its space (tetrahedra in R^3, triangles in R^2).
//   - Mode::Overlap: a cell of A is tagged when it overlaps a cell of B: the Minkowski difference
//     of the two closed simplices has the origin in its interior (in R^3: an open set of points
//     lies in both; for a triangle of a surface, its relative interior crosses the other cell).
//     This also finds two tetrahedra crossing edge through face with no vertex of either inside
//     the other. Every cell the vertex rule tags is also tagged by the overlap rule.
//   - Contact (touching along a face, an edge or at a vertex, coplanar triangles of two surfaces)
//     is not collision, unless Options::contact is set: then closed cells that share any point
//     count (Vertex: a vertex in a closed cell of B; Overlap: the closed cells intersect).
//   - A point on a face shared by two cells of B is strictly inside neither: in vertex mode a
//     copy of B placed on B tags nothing, while overlap mode tags every cell.
//   - Cells of zero measure have no interior and never overlap (except under contact).
// B is assumed to be a valid mesh (its cells do not overlap one another); A may be anything.
//
// Coordinates: A's vertices are mapped into B's own frame (inverse of B's placement after A's
// placement) once per step, and the predicates are exact on these doubles. With both placements
// the identity, everything is decided exactly on the input coordinates (the shared cube pair,
// which touches along an edge, is contact). 2D meshes use the x-y part of a placement; a 2D mesh
// against a 3D one is taken as lying in the plane z = 0.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/collision/cell_tree.h"
#include "core/mesh.h"
#include "core/progress.h"
#include "core/transform.h"

namespace amesh::collision {

enum class Mode { Vertex, Overlap };
Mode parse_mode(std::string_view name);  // "vertex" | "overlap"
std::string_view mode_name(Mode mode);

struct Options {
  Mode mode = Mode::Vertex;
  bool contact = false;  // touching counts as collision
};

// What one placement of B gives.
struct StepResult {
  std::vector<std::uint8_t> tagged;    // per cell of A: 1 when it collides
  std::vector<std::uint8_t> involved;  // per cell of B: 1 when it holds a vertex of A (vertex
                                       // rule) or was found overlapping a cell of A (overlap)
  std::vector<Index> holder;           // per vertex of A: the cell of B holding it, -1 outside
  std::size_t tagged_count = 0;
  std::size_t involved_count = 0;
  std::size_t vertices_inside = 0;    // vertices of A that a cell of B holds
  std::size_t vertex_rule_count = 0;  // cells of A the vertex rule tags (overlap mode: the
                                      // overlap cells that the thesis' test would find too)
  double seconds = 0;
};

// The two meshes and the tree over B, built once; run() for each placement of B. Keeps, for
// every vertex of A, the cell of B that held it at the previous run and starts the next search
// there (a walk over B's cell neighbours), so a small move of B costs little. The meshes must
// outlive the collider.
class Collider {
 public:
  Collider(const Mesh& a, const Mesh& b, Options options, Progress* progress = nullptr);
  ~Collider();
  Collider(const Collider&) = delete;
  Collider& operator=(const Collider&) = delete;

  const Options& options() const { return options_; }
  const CellTree& tree() const { return tree_; }
  double build_seconds() const { return build_seconds_; }

  // B placed by `b_placement`, A by `a_placement` (both map own coordinates to the world).
  // Uses both cores for large meshes; progress reports and cancellation (throws Cancelled).
  StepResult run(const Transform& b_placement, const Transform& a_placement = Transform::identity(),
                 Progress* progress = nullptr);

  // Locates one point given in B's own coordinates: the cell of B holding it (strictly, or
  // closed under contact), -1 outside. `hint`: a cell to start walking from, or -1.
  Index locate(const double* point, Index hint = -1) const;
  // locate() for many points (xyz triples in B's coordinates) at once: the points are visited in
  // Morton order, each search walking from the previous point's cell, on both cores.
  std::vector<Index> locate_all(const double* points, std::size_t count) const;

 private:
  struct Impl;
  // run()'s two stages: where each vertex of A lies in B (out.holder), and each cell of A tagged
  // by the vertex rule or (overlap mode) the exact test. `cancelled` is polled per chunk.
  void locate_vertices(StepResult& out, Progress* progress, const std::function<bool()>& cancelled);
  void tag_cell(std::size_t c, StepResult& out) const;
  const Mesh& a_;
  const Mesh& b_;
  Options options_;
  CellTree tree_;
  std::unique_ptr<Impl> impl_;
  double build_seconds_ = 0;
};

// The thesis' brute force (every vertex of A against every cell of B; overlap: every cell of A
// against every cell of B), with the same rules and predicates: the reference the accelerated
// version is tested and measured against. Slow by design. Only `tagged`, `involved`, counts.
StepResult brute_force(const Mesh& a, const Mesh& b, const Options& options,
                       const Transform& b_placement = Transform::identity(),
                       const Transform& a_placement = Transform::identity(), const CancelFlag* cancel = nullptr);

// The exact overlap test of two simplices (vertex coordinates in R^3, z = 0 for 2D when `d` is
// 2): `pa` + 1 and `pb` + 1 vertices, 2 <= pa, pb <= d. Exposed for tests.
bool simplices_overlap(const double* a, int pa, const double* b, int pb, int d, bool contact);

// A path for B: a rotation about `pivot` by up to `degrees`, and a translation by up to `move`,
// applied together (rotation first) at fraction t of the way; or keyframes (translation and angle
// at equally spaced times, linearly interpolated; the first keyframe is t = 0). Step k of N is
// t = k / N, k = 0..N.
struct Keyframe {
  std::array<double, 3> move{0, 0, 0};
  double degrees = 0;
};
struct Path {
  std::array<double, 3> move{0, 0, 0};
  double degrees = 0;
  std::array<double, 3> axis{0, 0, 1};
  std::array<double, 3> pivot{0, 0, 0};
  std::vector<Keyframe> keyframes;  // when not empty, replaces move/degrees
  int steps = 1;

  // B's placement at fraction t in [0, 1], composed after `start` (B's placement before moving).
  Transform at(double t, const Transform& start = Transform::identity()) const;
  Transform at_step(int k, const Transform& start = Transform::identity()) const {
    return at(steps > 0 ? static_cast<double>(k) / steps : 0.0, start);
  }
};
inline constexpr int kMaxSteps = 100'000;
// Refuses (InvalidArgumentError) a path the front ends must not run: a number that is not finite
// (a NaN move or pivot would count nonsense), a rotation without an axis, steps outside
// 0..kMaxSteps. The CLI and Python both call it.
void check_path(const Path& path);

// A without its tagged cells (vertices compacted; regions, cell and vertex attributes kept).
Mesh collision_free(const Mesh& a, const StepResult& result);
// collision_free(a) and B placed by `b_placement` relative to A (B's coordinates mapped into A's
// frame) in one mesh: A's regions (0 when it has none) and B's regions after them (B's region r
// becomes max_A + 1 + r); the cell attribute "part" is 0 for A and 1 for B. Attributes of A
// that B lacks are dropped. Both meshes need the same cell kind.
Mesh merge_with(const Mesh& a_free, const Mesh& b, const Transform& b_in_a);

// The axis-aligned box of a mesh's vertices: {xmin, ymin, zmin, xmax, ymax, zmax} (z = 0 in 2D).
std::array<double, 6> mesh_box(const Mesh& mesh);

namespace detail {
// "tetrahedra in R^3": a mesh's kind in messages (collider.cpp, results.cpp).
std::string mesh_kind(const Mesh& m);
}  // namespace detail

}  // namespace amesh::collision
