// The improver's state and its operations' declarations (core/refine/improve.cpp's one translation
// unit): the objectives, the class ImproverD<D> with its cell store, and the members that the
// files beside it define: improve_store.h (cells, stars, journal), improve_boundary.h (boundary
// vertices and the bounds the boundary sets), improve_smoothing.h, improve_flips.h (flips and edge
// removal), improve_insertion.h (vertex insertion and the composite), improve.cpp (the pass).
// Included by those files only.
#pragma once

#include "core/refine/improve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "core/predicates.h"
#include "core/simplex.h"

namespace amesh::refine::detail {

inline constexpr double kInvalid = -1e300;
inline constexpr std::size_t kMaxCavity = 48;
inline constexpr std::size_t kMaxRing = 9;

inline double improvement_margin(double old_value) { return 1e-10 * (1.0 + std::abs(old_value)); }

template <int D>
using Pt = std::array<double, D>;

// Validity by the exact orientation predicate: a cell is usable only when strictly positive.
template <int D>
bool positive(const simplex::Vertices<D, D>& v) {
  if constexpr (D == 3) {
    return predicates::orient3d(v[0].data(), v[1].data(), v[2].data(), v[3].data()) > 0;
  } else {
    return predicates::orient2d(v[0].data(), v[1].data(), v[2].data()) > 0;
  }
}

// A positive cell's value of `measure` as an objective (higher is better; see to_objective), from
// the measure table's per-cell value; kInvalid where the value is undefined.
inline double objective_from_value(QualityMeasure measure, double value) {
  switch (measure) {
    case QualityMeasure::Shape:
      return value > 0.0 ? value : std::numeric_limits<double>::min();
    case QualityMeasure::RadiusRatio:
      return std::abs(value);  // (signed by a rounded measure; the cell is positive)
    case QualityMeasure::RadiusEdgeRatio:
      return value < HUGE_VAL ? -value : kInvalid;
    default:
      return lower_is_worse(measure) ? value : -value;
  }
}

template <int D>
double objective_of(QualityMeasure measure, const simplex::Vertices<D, D>& v) {
  if (!positive<D>(v)) return kInvalid;
  return objective_from_value(measure, measure_value<D, D>(measure, v));
}

// The lowest of the cell's values relative to the bounds (see refine::Target::also).
template <int D>
double objective_of(const std::vector<Bound>& bounds, const simplex::Vertices<D, D>& v) {
  if (!positive<D>(v)) return kInvalid;
  const auto a = simplex::analyse<D, D>(v);
  double lowest = HUGE_VAL;
  for (const Bound& b : bounds) {
    double value = measure_value<D, D>(b.measure, v, a);
    if (b.measure == QualityMeasure::RadiusRatio) value = std::abs(value);
    if (!(value < HUGE_VAL)) return kInvalid;  // (a degenerate radius-edge, as the measure alone judges it)
    lowest = std::min(lowest, relative_to_bound(b.measure, value, b.threshold));
  }
  return lowest;
}

template <int D>

class ImproverD final : public Improver {
 public:
  using Cell = std::array<Index, D + 1>;
  enum Kind : std::uint8_t { kInterior, kFixed, kPlane, kLine, kFree };

  ImproverD(const Mesh& mesh, QualityMeasure measure, BoundaryPolicy policy, bool insertion, std::size_t max_cells,
            std::vector<Bound> bounds)
      : measure_(measure), bounds_(std::move(bounds)), policy_(policy), insertion_(insertion), max_cells_(max_cells) {
    meta_.dimension = mesh.dimension;
    meta_.cell_dimension = mesh.cell_dimension;
    meta_.vertex_attributes = mesh.vertex_attributes;
    meta_.cell_attributes = mesh.cell_attributes;
    has_regions_ = mesh.has_regions();
    const std::size_t nv = mesh.vertex_count();
    const std::size_t nc = mesh.cell_count();
    p_.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < D; ++k) p_[v][k] = mesh.points[v * D + k];
    input_vertices_ = nv;
    star_.resize(nv);
    c_.reserve(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      Cell cell;
      for (int k = 0; k <= D; ++k) cell[k] = mesh.cells[c * (D + 1) + k];
      add(cell, has_regions_ ? mesh.regions[c] : 0, static_cast<Index>(c));
    }
    added_.clear();
    for (std::size_t v = 0; v < nv; ++v)
      if (star_[v].empty()) {
        input_orphans_.resize(nv, 0);
        input_orphans_[v] = 1;
      }
    classify_vertices();
    contracts_ = measure_ == QualityMeasure::MinAngle;
    for (const Bound& b : bounds_) contracts_ = contracts_ || b.measure == QualityMeasure::MinAngle;
  }

  PassStats pass(const std::vector<std::uint8_t>& missing, double requeue_below,
                 const std::function<bool()>& stop) override;

  double face_bound(std::vector<Index>* face) const override;

  double angle_bound(std::vector<Index>* where, std::string* why) const override;

  // 2D under keep: at a boundary vertex whose region's sector of angle theta lies between
  // constrained edges of lengths a <= b, the triangles at the vertex form a fan from one edge
  // to the other; with every angle at least alpha it has at most theta / alpha triangles, and in
  // each the two edges at the vertex differ by at most r(alpha) = sin(largest other angle) /
  // sin(alpha) (1 / sin alpha up to 45 degrees). So b / a <= r(alpha)^floor(theta / alpha):
  // the largest alpha that allows this bounds the minimum angle (a long boundary edge beside a
  // short one, as image meshing leaves, allows little).
  void grading_bound(const std::map<std::vector<Index>, std::pair<double, int>>& angle, double& lowest,
                     std::vector<Index>* where, std::string* why) const;

  double fan_limit(std::vector<Index>* where, int* cells, double* total) const override;

  std::map<std::vector<Index>, std::pair<double, int>> domain_angles() const;

  bool force_operation(std::size_t skip, std::string* what) override;

  Mesh mesh() const override;

 private:
  // ------------------------------------------------------------------ the mesh

  double evaluate(const Cell& cell) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = p_[cell[k]];
    return bounds_.empty() ? objective_of<D>(measure_, v) : objective_of<D>(bounds_, v);
  }
  double evaluate_moved(const Cell& cell, Index moved, const Pt<D>& position) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = cell[k] == moved ? position : p_[cell[k]];
    return bounds_.empty() ? objective_of<D>(measure_, v) : objective_of<D>(bounds_, v);
  }
  double volume(const Cell& cell) const {
    simplex::Vertices<D, D> v;
    for (int k = 0; k <= D; ++k) v[k] = p_[cell[k]];
    return simplex::signed_measure<D, D>(v);
  }

  Index add(const Cell& cell, Index region, Index parent);

  void kill(Index id);

  // Takes the cell out of its vertices' stars.
  void unlink(Index id);

  // Something changed at vertex v now (its old stamp kept by the journal, for a rollback).
  void stamp(Index v) {
    if (journal_.on) journal_.stamps.emplace(v, touched_[v]);
    touched_[v] = ++clock_;
  }

  // An old cell changes (is killed, or a vertex of it moves) while the journal is on: its value
  // before the journal began is the one that counts, so only its first change is recorded.
  void note_original(Index id, double value) {
    if (static_cast<std::size_t>(id) >= journal_.cells) return;
    if (journal_.values.emplace(id, value).second) journal_.before = std::min(journal_.before, value);
  }

  static bool has(const Cell& cell, Index v) { return std::find(cell.begin(), cell.end(), v) != cell.end(); }

  bool edge_exists(Index a, Index b) const {
    for (Index s : star_[a])
      if (has(c_[s], b)) return true;
    return false;
  }

  // The cell across the face of `id` opposite its vertex i, or -1 on the hull.
  Index neighbour(Index id, int i) const {
    const Cell& cell = c_[id];
    const Index first = cell[i == 0 ? 1 : 0];
    for (Index s : star_[first]) {
      if (s == id) continue;
      bool all = true;
      for (int k = 0; k <= D && all; ++k)
        if (k != i && !has(c_[s], cell[k])) all = false;
      if (all) return s;
    }
    return -1;
  }

  bool constrained(Index id, int i) const {
    const Index n = neighbour(id, i);
    return n < 0 || reg_[n] != reg_[id];
  }

  // ------------------------------------------------------------------ boundary vertices

  void classify_vertices();

  static Pt<D> normalised(Pt<D> a);
  static Pt<D> cross(const Pt<D>& a, const Pt<D>& b);
  // Unnormalised normal of a face (3D) or direction of an edge (2D).
  Pt<D> face_vector(const std::array<Index, D>& f) const;
  Pt<D> face_direction(const std::array<Index, D>& f) const { return normalised(face_vector(f)); }
  static void add_direction(std::vector<Pt<D>>& list, const Pt<D>& d);

  // The constrained faces at a vertex, each with its vector before a move (for the no-fold check
  // of a sliding vertex).
  std::vector<std::pair<std::array<Index, D>, Pt<D>>> constrained_faces_at(Index v) const;

  // ------------------------------------------------------------------ smoothing

  // Whether moving v to `candidate` folds one of its constrained faces or takes it out of its
  // plane (3D).
  bool folds_at(Index v, const Pt<D>& candidate,
                const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const;

  // Maximises the worst objective of `cells` over the position of `v` (Freitag & Ollivier-Gooch:
  // steepest ascent of the active set's minimum-norm gradient, a step to the next crossing).
  // Returns the best worst value found; `position` holds the best position.
  double optimise(Index v, const std::vector<Cell>& cells, Pt<D>& position, Kind kind, const Pt<D>& dir,
                  const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const;

  // The star of v being optimised: its cells, v's position, the cells' objectives there and the
  // worst of them.
  struct StarState {
    const std::vector<Cell>& cells;
    Pt<D>& position;
    std::vector<double> f;
    double current = HUGE_VAL;
  };
  // The worst objective of the star with v at `candidate` (stops early at or below `floor`),
  // with every cell's in `fc`.
  double star_worst(Index v, const std::vector<Cell>& cells, const Pt<D>& candidate, double floor,
                    std::vector<double>& fc) const;
  // The smart Laplacian step: v to the centroid `centroid` of its star's other vertices (projected
  // for its kind) where that is better.
  void try_centroid(Index v, StarState& s, const Pt<D>& centroid, Kind kind, const Pt<D>& dir,
                    const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const;
  // Every cell's objective gradient at v's position by central differences (step h).
  void star_gradients(Index v, const StarState& s, double h, std::vector<Pt<D>>& g) const;
  // The minimum-norm point of the convex hull of the active cells' projected gradients
  // (Frank-Wolfe): the steepest ascent direction of the worst cell.
  Pt<D> ascent_direction(const StarState& s, const std::vector<Pt<D>>& g, double tolerance, Kind kind,
                         const Pt<D>& dir) const;
  // A step along d from the first crossing of an inactive cell's linear model (at most a quarter
  // of `length`), halved until it improves the worst cell; whether v moved.
  bool line_search(Index v, StarState& s, const std::vector<Pt<D>>& g, const Pt<D>& d, double tolerance, double length,
                   const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& faces) const;

  static Pt<D> project(const Pt<D>& g, Kind kind, const Pt<D>& dir);

  bool smooth(Index v);

  // A sliding vertex keeps the exact plane (line) of its constraint: its offset from the
  // original position is projected once more (guarding against drift over many moves).
  void snap_to_constraint(Index v, Pt<D>& position) const;

  // ------------------------------------------------------------------ flips

  // Replaces the two cells of the face opposite vertex i of `id` by D cells around the segment
  // joining the two apexes (2D: edge flip; 3D: 2-3 flip), if that improves their worst.
  bool flip_face(Index id, int i);
  // That flip's new cells and the worst of them; kInvalid when there is no such flip (a
  // constrained face, an existing edge, the cell budget) or a new cell is no better than
  // `floor`. `other`: the cell across the face.
  double flip_cells(Index id, int i, double floor, std::array<Cell, D>& created, Index* other) const;
  // The cells id and n replaced by `created` (of id's region and parent).
  void replace_pair(Index id, Index n, const std::array<Cell, D>& created);

  // Edge removal (3D): the ring of cells around the interior edge (a, b) is retriangulated by the
  // triangulation of its ring polygon that maximises the worst new cell (3-2, 4-4, ... flips).
  bool remove_edge(Index a, Index b);
  // The ring of edge (a, b): its cells (all of one region, at most kMaxRing) and the ring polygon
  // of their other vertices, a closed cycle oriented about a -> b; none for a boundary edge.
  bool edge_ring(Index a, Index b, std::vector<Index>& ring_cells, std::vector<Index>& u) const;

  // ------------------------------------------------------------------ contraction

  // Edge contraction: the interior vertex a removed, each of its cells made with b in its place
  // (the cells that hold both vanish). The worst new cell, or kInvalid when one is not positive,
  // the star's volume would change (b must see every face of a's link) or, with `better`, the
  // worst new cell is not above the worst of a's star; the new cells with the cells they come
  // from in `created`.
  double contraction(Index a, Index b, bool better, std::vector<std::pair<Cell, Index>>* created) const;
  void contract(Index a, const std::vector<std::pair<Cell, Index>>& created);
  // A contraction of one of the cell's edges (either way): one that is better at once, or as a
  // composite with repair (see insert_and_repair), rolled back unless it beats the cells it
  // replaces. (Fewer cells around an edge, where too many share the domain's angle there, is what
  // insertion and flips cannot give.)
  bool contract_cell_edge(const Cell& cell, PassStats& stats, bool composite);

  // ------------------------------------------------------------------ insertion

  std::optional<Pt<D>> circumcentre(Index id) const;

  bool in_circumsphere(Index id, const Pt<D>& x) const;

  // The cell outside `cavity` across the face of `c` that does not hold v, or -1.
  Index cell_behind(const Cell& c, Index v, const std::vector<Index>& cavity) const;

  // Shrinks `cavity` (which holds `id`) until the vertex v sees every cavity face from inside,
  // keeping it connected to `id`; fills `created` with the new cells (empty: impossible).
  void star_cavity(Index id, Index v, std::vector<Index>& cavity, std::vector<Cell>& created) const;

  // The cell holding x, walking from `start` towards it (-1: x lies outside the domain or beyond
  // a constrained face, or the walk failed).
  Index locate(Index start, const Pt<D>& x) const;

  std::vector<Index> delaunay_cavity(Index seed, const Pt<D>& x) const;

  // Inserts a vertex for `id`: several candidates are tried (at the barycentre: the cell alone,
  // the cell and its neighbours, the cells whose circumsphere holds it; at the circumcentre, as in
  // Delaunay refinement: its Delaunay cavity), each shrunk until the new vertex sees all of its
  // faces and never grown across a constrained face; the new vertex is smoothed within each, and
  // the best is kept if it improves the worst cell it replaces (which must include `id`).
  bool insert(Index id, bool force = false);

  // A place for a vertex inserted for a cell: its start position, the cell to star from and the
  // cavity (before star_cavity shrinks it).
  struct Candidate {
    Pt<D> point;
    Index seed;
    std::vector<Index> cavity;
  };
  // The candidates for `id`, x its barycentre (see insert).
  std::vector<Candidate> insertion_candidates(Index id, const Pt<D>& x) const;

  // A cavity tried for the new vertex v (at p_[v]): its new cells, the worst cell it replaces,
  // the worst new cell with v smoothed from `start`, and v's position then.
  struct Trial {
    std::vector<Cell> created;
    double before = HUGE_VAL;
    double after = 0.0;
    Pt<D> position{};
  };
  // Shrinks `cavity` (star_cavity from `seed`); none when it no longer holds `must`, passes the
  // cell budget or changes the volume.
  std::optional<Trial> try_cavity(Index seed, Index v, std::vector<Index>& cavity, Index must, const Pt<D>& start);

  // Boundary shape policy: a new vertex at the barycentre of the constrained face opposite vertex
  // i of `id` (a boundary edge in 2D, a boundary or interface triangle in 3D), splitting the cells
  // on both sides of it; the vertex then slides within the face's line (plane). The domain's
  // geometry is unchanged: the face is straight (flat) and its pieces stay in it.
  bool split_face(Index id, int i);

  // The end of a boundary split: the new vertex v (at p_[v], its cells not yet made) optimised
  // within its constraint (`kind`, `direction`; `pieces` for the no-fold check) over `created`,
  // created[k] made from split[from[k]]; kept, the split cells replaced, when the worst new cell
  // beats `before` (the split cells' worst), otherwise v taken back. `source`: v's vertices for
  // interpolated vertex attributes.
  bool keep_split(Index v, const std::vector<Index>& split, const std::vector<Cell>& created,
                  const std::vector<std::size_t>& from, double before, Kind kind, const Pt<D>& direction,
                  const std::vector<std::pair<std::array<Index, D>, Pt<D>>>& pieces,
                  std::array<Index, D + 1> source);  // (a copy: c_ grows while it is used)

  // Boundary shape policy (3D): a new vertex at the midpoint of the boundary edge (a, b) when the
  // constrained faces at it lie in one plane (it then slides within it) or in two (the edge lies on
  // their line, and the vertex slides along it), splitting every cell around the edge in two.
  bool split_edge(Index a, Index b, bool crease_only);
  bool split_boundary_edge(const Cell& cell, bool crease_only);

  // ------------------------------------------------------------------ composite operations

  // A record of what the operations change while it is on, so that they can be taken back:
  // the cells and vertices there were, the cells killed, the vertices moved (with their old
  // positions), and the lowest value the changed cells of the old mesh had.
  struct Journal {
    bool on = false;
    std::size_t cells = 0, points = 0, sources = 0, added = 0, live = 0;
    std::vector<Index> killed;
    std::vector<std::pair<Index, Pt<D>>> moved;
    std::unordered_map<Index, double> values;         // old cells' values before their first change
    std::unordered_map<Index, std::uint64_t> stamps;  // vertices' change stamps before the first
    double before = HUGE_VAL;
  };

  void begin_journal();

  // The lowest value of the cells made or changed since begin_journal().
  double journal_after() const;

  void rollback();

  // Insertion that the cell's neighbourhood must first make room for (Klingner & Shewchuk's
  // composite operations): the new vertex goes where its worst cell is best even when that is
  // below the cells it replaces; then the worst of the cells made or changed is worked on by
  // edge removal, flips and smoothing, a few times over. All of it is kept only if the lowest
  // value of those cells ends above the lowest of the cells they replace; otherwise it is taken
  // back, so the mesh's worst cell is never made worse.
  bool insert_and_repair(Index id, PassStats& stats);

  // The repair of a composite operation (journal on): the worst of the cells made or changed since
  // begin_journal() worked on by edge removal, flips and smoothing, up to `rounds` times, until
  // they beat the cells they replace; whether they do.
  bool repair_composite(int rounds, PassStats& local);

  // Edge removal, flips, then smoothing of the cell's vertices: true when one of them did something.
  bool improve_topology_or_smooth(Index id, PassStats& stats);

  // The cell's edges removed, or its faces flipped (the first that improves): true when one was.
  bool change_topology(Index id, PassStats& stats);

  // Smooths each vertex of `cell`: true when one moved.
  bool smooth_vertices(const Cell& cell, PassStats& stats);

  // ------------------------------------------------------------------ one cell

  bool improve_cell(Index id, PassStats& stats);

  QualityMeasure measure_;
  std::vector<Bound> bounds_;  // non-empty: the objective is the lowest value relative to them
  BoundaryPolicy policy_;
  bool insertion_;
  std::size_t max_cells_;
  Mesh meta_;
  bool has_regions_ = false;
  std::size_t input_vertices_ = 0;
  std::size_t live_ = 0;
  std::vector<Pt<D>> p_;
  std::vector<Cell> c_;
  std::vector<Index> reg_, parent_;
  std::vector<std::uint8_t> alive_;
  std::vector<double> q_;
  std::vector<std::vector<Index>> star_;
  std::vector<std::uint8_t> kind_;
  std::vector<Pt<D>> dir_;
  std::vector<std::array<Index, D + 1>> sources_;
  std::vector<Index> added_;
  // The input's vertices in no cell (kept as they were). Any other vertex that ends in no cell
  // was removed by an operation (an edge contraction, or an insertion's cavity that enclosed it)
  // and is left out of the result.
  std::vector<std::uint8_t> input_orphans_;
  // Whether edge contraction is tried: for an angle objective, where too many cells around an
  // edge hold the domain's angle there. (For shape it made the elephant's improvement stall at
  // 0.293 where it reached 0.300 without.)
  bool contracts_ = false;
  Journal journal_;
  // When something last changed at each vertex (a cell made or removed, a vertex of its star
  // moved), and when the composite insertion last failed on each cell, by one clock.
  std::uint64_t clock_ = 0;
  std::vector<std::uint64_t> touched_, failed_at_;
};

}  // namespace amesh::refine::detail
