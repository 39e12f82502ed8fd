#include "core/sample_meshes.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/simplex.h"
#include "core/topology.h"

namespace amesh {
namespace {

// SplitMix64: small, fast and the same on every platform (std distributions are not).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  }
  double symmetric() { return 2.0 * uniform() - 1.0; }

 private:
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

template <int P>
double cell_volume(const Mesh& m, std::size_t c) {
  return simplex::signed_measure<P, P>(simplex::load<P, P>(m.points.data(), m.cells.data() + c * (P + 1)));
}

// Displaces vertex v by `delta` (scaled down until all incident cells stay clearly positive).
template <int P>
void displace(Mesh& m, const VertexCells& incidence, std::size_t v, const std::array<double, 3>& delta,
              double min_volume) {
  double* x = m.points.data() + v * P;
  std::array<double, 3> original{};
  for (int i = 0; i < P; ++i) original[i] = x[i];
  double scale = 1.0;
  for (int attempt = 0; attempt < 8; ++attempt, scale *= 0.5) {
    for (int i = 0; i < P; ++i) x[i] = original[i] + scale * delta[i];
    bool ok = true;
    for (auto k = incidence.offsets[v]; k < incidence.offsets[v + 1] && ok; ++k) {
      ok = cell_volume<P>(m, static_cast<std::size_t>(incidence.cells[static_cast<std::size_t>(k)])) > min_volume;
    }
    if (ok) return;
  }
  for (int i = 0; i < P; ++i) x[i] = original[i];
}

template <int P>
void orient_positive(Mesh& m) {
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (cell_volume<P>(m, c) < 0.0) std::swap(m.cells[c * (P + 1)], m.cells[c * (P + 1) + 1]);
  }
}

template <int P>
void perturb(Mesh& m, const std::array<int, 3>& n, double h, double jitter, double bad_fraction, std::uint64_t seed) {
  Random random(seed);
  const VertexCells incidence = vertex_cells(m);
  const double cell_volume_ideal = std::pow(h, P) / (P == 3 ? 6.0 : 2.0);
  std::array<int, 3> idx{};
  const std::size_t nv = m.vertex_count();
  for (std::size_t v = 0; v < nv; ++v) {
    std::size_t rest = v;
    bool interior = true;
    for (int a = 0; a < P; ++a) {
      idx[a] = static_cast<int>(rest % static_cast<std::size_t>(n[a] + 1));
      rest /= static_cast<std::size_t>(n[a] + 1);
      interior = interior && idx[a] > 0 && idx[a] < n[a];
    }
    std::array<double, 3> delta{};
    const bool bad = random.uniform() < bad_fraction;
    for (int a = 0; a < P; ++a) delta[a] = random.symmetric() * h * (bad ? 0.9 : jitter);
    if (!interior) continue;  // keep the box exact: boundary vertices stay on the grid
    // Bad vertices may squash their cells to 1e-4 of the ideal volume; others keep 5 %.
    displace<P>(m, incidence, v, delta, cell_volume_ideal * (bad ? 1e-4 : 0.05));
  }
}

void check_count(int n, int max, const char* what) {
  if (n < 1 || n > max) {
    throw InvalidArgumentError(std::string(what) + " must be between 1 and " + std::to_string(max) + ", not " +
                               std::to_string(n));
  }
}

void check_fraction(double x, double max, const char* what) {
  if (!(x >= 0.0 && x <= max)) {
    throw InvalidArgumentError(std::string(what) + " must be between 0 and " + std::to_string(max));
  }
}

}  // namespace

Mesh box_tetrahedra(const BoxSampleParams& params) {
  check_count(params.nx, 1000, "nx");
  check_count(params.ny, 1000, "ny");
  check_count(params.nz, 1000, "nz");
  check_fraction(params.jitter, 0.3, "jitter");
  check_fraction(params.bad_fraction, 1.0, "bad fraction");
  if (!(params.size > 0.0) || !std::isfinite(params.size)) throw InvalidArgumentError("box size must be positive");
  const std::int64_t cells = 6LL * params.nx * params.ny * params.nz;
  if (cells > 200'000'000) throw InvalidArgumentError("a box of " + std::to_string(cells) + " tetrahedra is too large");

  const std::array<int, 3> n{params.nx, params.ny, params.nz};
  const double h = params.size / std::max({params.nx, params.ny, params.nz});
  Mesh m;
  m.dimension = 3;
  m.cell_dimension = 3;
  auto vid = [&](int i, int j, int k) { return static_cast<Index>(i + (n[0] + 1) * (j + (n[1] + 1) * k)); };
  m.points.reserve(static_cast<std::size_t>((n[0] + 1) * (n[1] + 1) * (n[2] + 1)) * 3);
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        m.points.push_back(i * h);
        m.points.push_back(j * h);
        m.points.push_back(k * h);
      }
  // Kuhn subdivision: one tetrahedron per ordering of the axes, along the cube diagonal
  // 000 -> 111; every cube uses the same diagonal direction, so the mesh is conforming.
  static constexpr int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  m.cells.reserve(static_cast<std::size_t>(cells) * 4);
  if (params.two_regions) m.regions.reserve(static_cast<std::size_t>(cells));
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        for (const auto& order : orders) {
          std::array<int, 3> c{i, j, k};
          m.cells.push_back(vid(c[0], c[1], c[2]));
          for (int step = 0; step < 3; ++step) {
            ++c[order[step]];
            m.cells.push_back(vid(c[0], c[1], c[2]));
          }
          if (params.two_regions) m.regions.push_back((i + 0.5) * h < params.size / 2 ? 1 : 2);
        }
  orient_positive<3>(m);
  perturb<3>(m, n, h, params.jitter, params.bad_fraction, params.seed);
  return m;
}

Mesh square_triangles(const SquareSampleParams& params) {
  check_count(params.nx, 5000, "nx");
  check_count(params.ny, 5000, "ny");
  check_fraction(params.jitter, 0.3, "jitter");
  check_fraction(params.bad_fraction, 1.0, "bad fraction");
  if (!(params.size > 0.0) || !std::isfinite(params.size)) throw InvalidArgumentError("square size must be positive");
  const std::array<int, 3> n{params.nx, params.ny, 0};
  const double h = params.size / std::max(params.nx, params.ny);
  Mesh m;
  m.dimension = 2;
  m.cell_dimension = 2;
  for (int j = 0; j <= n[1]; ++j)
    for (int i = 0; i <= n[0]; ++i) {
      m.points.push_back(i * h);
      m.points.push_back(j * h);
    }
  auto vid = [&](int i, int j) { return static_cast<Index>(i + (n[0] + 1) * j); };
  for (int j = 0; j < n[1]; ++j)
    for (int i = 0; i < n[0]; ++i) {
      m.cells.insert(m.cells.end(), {vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)});
      m.cells.insert(m.cells.end(), {vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)});
    }
  orient_positive<2>(m);
  perturb<2>(m, n, h, params.jitter, params.bad_fraction, params.seed);
  return m;
}

namespace {
Plc plc_of(std::vector<double> points, std::vector<std::vector<Index>> facets) {
  Plc p;
  p.points = std::move(points);
  for (auto& f : facets) p.facets.push_back(PlcFacet{{std::move(f)}, {}, 0});
  return p;
}
}  // namespace

Plc house_plc() {
  return plc_of(
      {0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0, 0, 0, 1, 2, 0, 1, 2, 1, 1, 0, 1, 1, 0, 0.5, 1.5, 2, 0.5, 1.5},
      {{0, 1, 2, 3}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 3, 7, 8, 4}, {1, 2, 6, 9, 5}, {4, 5, 9, 8}, {7, 6, 9, 8}});
}

Plc slanted_prism_plc() {
  return plc_of({0, 0, 0, 2, 0, 0, 0.7, 1.6, 0, 0.4, 0.3, 1.2, 2.4, 0.3, 1.2, 1.1, 1.9, 1.2},
                {{0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}});
}

}  // namespace amesh
