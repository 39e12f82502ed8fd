// Local mesh improvement: smoothing, flips, edge removal and vertex insertion, each accepted only
// when the worst cell it replaces gets strictly better (so the mesh's worst cell never gets worse).
// Written once for triangles in R^2 and tetrahedra in R^3: a "face" is the (D-1)-simplex opposite
// a vertex of a cell, a face flip replaces the two cells of a face by D cells around the segment
// joining their apexes (the 2D edge flip, the 3D 2-3 flip).
#include "core/refine/improve.h"

#include <queue>
#include <sstream>

#include "core/refine/improver.h"
#include "core/refine/improve_store.h"
#include "core/refine/improve_boundary.h"
#include "core/refine/improve_smoothing.h"
#include "core/refine/improve_flips.h"
#include "core/refine/improve_insertion.h"

namespace amesh::refine::detail {

// The pass schedule: the cells missing the target, worst first, each improved by the first
// operation that helps (improve_cell); the mesh out.

template <int D>
PassStats ImproverD<D>::pass(const std::vector<std::uint8_t>& missing, double requeue_below,
                             const std::function<bool()>& stop) {
  PassStats stats;
  using Entry = std::pair<double, Index>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  std::size_t k = 0;
  for (std::size_t id = 0; id < c_.size(); ++id) {
    if (!alive_[id]) continue;
    if (k < missing.size() && missing[k]) queue.emplace(q_[id], static_cast<Index>(id));
    ++k;
  }
  std::size_t budget = 4 * queue.size() + 1000;
  std::vector<std::uint8_t> tries(c_.size(), 0);
  while (!queue.empty() && budget-- > 0) {
    const auto [value, id] = queue.top();
    queue.pop();
    if (!alive_[id] || q_[id] != value) continue;
    if (stop && stop()) break;  // (every cell: a composite insertion can take milliseconds)
    ++stats.attempts;
    if (tries.size() < c_.size()) tries.resize(c_.size(), 0);
    if (tries[id] >= 3) continue;
    ++tries[id];
    added_.clear();
    const bool done = improve_cell(id, stats);
    if (!done) continue;
    for (Index n : added_)
      if (alive_[n] && q_[n] < requeue_below) queue.emplace(q_[n], n);
    if (alive_[id] && q_[id] < requeue_below && q_[id] > value) queue.emplace(q_[id], id);
  }
  return stats;
}

template <int D>
Mesh ImproverD<D>::mesh() const {
  Mesh m;
  m.dimension = meta_.dimension;
  m.cell_dimension = meta_.cell_dimension;
  // Vertices the operations left in no cell are left out (the others keep their order).
  std::vector<Index> number(p_.size());
  std::size_t kept = 0;
  for (std::size_t v = 0; v < p_.size(); ++v) {
    const bool orphan_of_input = v < input_orphans_.size() && input_orphans_[v];
    number[v] = star_[v].empty() && !orphan_of_input ? -1 : static_cast<Index>(kept++);
  }
  m.points.resize(kept * D);
  for (std::size_t v = 0; v < p_.size(); ++v)
    if (number[v] >= 0)
      for (int k = 0; k < D; ++k) m.points[static_cast<std::size_t>(number[v]) * D + k] = p_[v][k];
  std::vector<Index> parents;
  for (std::size_t id = 0; id < c_.size(); ++id) {
    if (!alive_[id]) continue;
    for (Index v : c_[id]) m.cells.push_back(number[static_cast<std::size_t>(v)]);
    if (has_regions_) m.regions.push_back(reg_[id]);
    parents.push_back(parent_[id]);
  }
  for (const Attribute& a : meta_.cell_attributes) {
    Attribute out{a.name, a.components, {}};
    out.values.reserve(parents.size() * static_cast<std::size_t>(a.components));
    for (Index parent : parents)
      for (int k = 0; k < a.components; ++k)
        out.values.push_back(a.values[static_cast<std::size_t>(parent) * a.components + k]);
    m.cell_attributes.push_back(std::move(out));
  }
  for (const Attribute& a : meta_.vertex_attributes) {
    Attribute out = a;
    const auto comps = static_cast<std::size_t>(a.components);
    out.values.resize(p_.size() * comps, 0.0);
    for (std::size_t v = input_vertices_; v < p_.size(); ++v) {
      const auto& src = sources_[v - input_vertices_];
      for (std::size_t k = 0; k < comps; ++k) {
        double sum = 0.0;
        for (Index s : src) sum += out.values[static_cast<std::size_t>(s) * comps + k];
        out.values[v * comps + k] = sum / static_cast<double>(src.size());
      }
    }
    if (kept < p_.size()) {
      std::vector<double> compact;
      compact.reserve(kept * comps);
      for (std::size_t v = 0; v < p_.size(); ++v)
        if (number[v] >= 0)
          compact.insert(compact.end(), out.values.begin() + static_cast<std::ptrdiff_t>(v * comps),
                         out.values.begin() + static_cast<std::ptrdiff_t>((v + 1) * comps));
      out.values = std::move(compact);
    }
    m.vertex_attributes.push_back(std::move(out));
  }
  return m;
}

// Boundary shape policy (3D): one of the cell's boundary edges split (split_edge), the longest
// first.
template <int D>
bool ImproverD<D>::split_boundary_edge(const Cell& cell, bool crease_only) {
  std::vector<std::pair<double, std::pair<Index, Index>>> edges;
  for (int j = 0; j <= D; ++j)
    for (int k = j + 1; k <= D; ++k) {
      const Index a = cell[j], b = cell[k];
      if (kind_[a] == kInterior || kind_[b] == kInterior) continue;
      const Pt<D> d = simplex::sub<D>(p_[a], p_[b]);
      edges.push_back({-simplex::dot<D>(d, d), {a, b}});
    }
  std::sort(edges.begin(), edges.end());
  for (const auto& [length, e] : edges)
    if (split_edge(e.first, e.second, crease_only)) return true;
  return false;
}

template <int D>
bool ImproverD<D>::improve_cell(Index id, PassStats& stats) {
  // Topological changes first: they are cheap and keep the vertex count.
  if (change_topology(id, stats)) return true;
  const Cell cell = c_[id];
  const double before = q_[id];
  const bool smoothed = smooth_vertices(cell, stats);
  // Smoothing that lifted this cell is enough for now; otherwise a new vertex may help.
  if (smoothed && q_[id] > before + improvement_margin(before)) return true;
  if (insertion_ && insert(id)) {
    ++stats.insertions;
    return true;
  }
  if (insertion_ && policy_ == BoundaryPolicy::Shape) {
    for (int i = 0; i <= D; ++i)
      if (constrained(id, i) && split_face(id, i)) {
        ++stats.insertions;
        return true;
      }
    if (D == 3 && split_boundary_edge(cell, true)) {
      ++stats.insertions;
      return true;
    }
  }
  if (smoothed) return true;
  // (In 2D the composite made the Tux logo's mesh worse under shape, 15.5 -> 9.4 degrees, and
  // slower: it is used for tetrahedra.) A cell it failed on is tried again only once something
  // at its vertices has changed.
  if constexpr (D == 3) {
    if (failed_at_.size() < c_.size()) failed_at_.resize(c_.size(), 0);
    bool changed = failed_at_[id] == 0;
    for (Index v : cell) changed = changed || touched_[v] > failed_at_[id];
    // An edge contraction that is better at once, then the composite insertion, then a
    // contraction as a composite with repair. (Measured on bench_refine: the composite
    // contraction tried before the composite insertion met 38 degrees on the slanted prism but
    // lost 35 on sphere_cgal; tried after it only, the prism fell to 34.74. This order lost
    // nothing and lifted the prism from 36.00 to 37.98 and the house under keep past 30.00.)
    if (contract_cell_edge(cell, stats, false)) return true;
    if (insertion_ && changed) {
      if (insert_and_repair(id, stats)) return true;
      failed_at_[id] = ++clock_;
    }
    if (contract_cell_edge(cell, stats, true)) return true;
    if (insertion_ && policy_ == BoundaryPolicy::Shape && split_boundary_edge(cell, false)) {
      ++stats.insertions;
      return true;
    }
  }
  // Stuck: the cell's vertices may be held by their other cells. Smooth the vertices around
  // it, then its own again.
  std::vector<Index> ring;
  for (Index v : cell)
    for (Index s : star_[v])
      for (Index w : c_[s])
        if (!has(cell, w) && std::find(ring.begin(), ring.end(), w) == ring.end()) ring.push_back(w);
  bool any = false;
  for (Index w : ring)
    if (smooth(w)) {
      ++stats.smoothed;
      any = true;
    }
  if (!any) return false;
  for (Index v : cell)
    if (smooth(v)) ++stats.smoothed;
  return true;
}

std::string PassStats::note() const {
  std::ostringstream s;
  s << "smoothed " << smoothed << ", flips " << flips;
  if (removals) s << ", edge removals " << removals;
  s << ", inserted " << insertions;
  if (contractions) s << ", contracted " << contractions;
  return s.str();
}

double Improver::to_objective(QualityMeasure measure, double value) { return lower_is_worse(measure) ? value : -value; }

std::unique_ptr<Improver> Improver::make(const Mesh& mesh, QualityMeasure objective, BoundaryPolicy policy,
                                         bool insertion, std::size_t max_cells, std::vector<Bound> bounds) {
  if (mesh.dimension == 3 && mesh.cell_dimension == 3)
    return std::make_unique<ImproverD<3>>(mesh, objective, policy, insertion, max_cells, std::move(bounds));
  return std::make_unique<ImproverD<2>>(mesh, objective, policy, insertion, max_cells, std::move(bounds));
}

}  // namespace amesh::refine::detail
