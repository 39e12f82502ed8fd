#include "core/geometry.h"

#include <cmath>

#include "core/dispatch.h"
#include "core/parallel.h"
#include "core/predicates.h"
#include "core/simplex.h"

namespace amesh {
namespace {

int orient(const double* a, const double* b, const double* c, const double* d, int dim) {
  return dim == 2 ? predicates::orient2d(a, b, c) : predicates::orient3d(a, b, c, d);
}

const Index* cell_ids(const Mesh& mesh, std::size_t cell) {
  if (cell >= mesh.cell_count()) {
    throw InvalidArgumentError("cell " + std::to_string(cell) + " does not exist (the mesh has " +
                               std::to_string(mesh.cell_count()) + " cells)");
  }
  return mesh.cells.data() + cell * static_cast<std::size_t>(mesh.vertices_per_cell());
}

// The (d+1) * d coordinates of a full-dimensional cell, vertex after vertex.
void cell_coordinates(const Mesh& mesh, std::size_t cell, double* buffer) {
  const Index* ids = cell_ids(mesh, cell);
  const auto d = static_cast<std::size_t>(mesh.dimension);
  for (std::size_t i = 0; i <= d; ++i)
    for (std::size_t c = 0; c < d; ++c) buffer[i * d + c] = mesh.points[static_cast<std::size_t>(ids[i]) * d + c];
}

void require_full_dimension(const Mesh& mesh, const char* what) {
  if (mesh.cell_dimension != mesh.dimension || mesh.dimension < 2) {
    throw InvalidMeshError(std::string(what) +
                           " needs cells of full dimension (triangles in R^2 or "
                           "tetrahedra in R^3)");
  }
}

}  // namespace

double cell_measure(const Mesh& mesh, std::size_t cell) {
  const Index* ids = cell_ids(mesh, cell);
  return dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    return simplex::signed_measure<p, d>(simplex::load<p, d>(mesh.points.data(), ids));
  });
}

std::vector<double> cell_measures(const Mesh& mesh) {
  std::vector<double> out(mesh.cell_count());
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    parallel_for_chunks(out.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        out[c] =
            simplex::signed_measure<p, d>(simplex::load<p, d>(mesh.points.data(), mesh.cells.data() + c * (p + 1)));
      }
    });
  });
  return out;
}

double total_measure(const Mesh& mesh) {
  double sum = 0.0;
  for (double v : cell_measures(mesh)) sum += v;
  return sum;
}

double enclosed_volume(const Mesh& hull) {
  if (hull.cell_dimension != hull.dimension - 1) {
    throw InvalidMeshError("enclosed volume needs a hull: triangles in R^3 or segments in R^2");
  }
  auto cones = [&](auto d) {
    constexpr int D = d;
    double sum = 0.0;
    for (std::size_t c = 0; c < hull.cell_count(); ++c) {
      simplex::Vertices<D, D> v{};  // v[0] is the origin
      for (int i = 0; i < D; ++i)
        for (int x = 0; x < D; ++x)
          v[i + 1][x] = hull.points[static_cast<std::size_t>(hull.cells[c * D + static_cast<std::size_t>(i)]) * D +
                                    static_cast<std::size_t>(x)];
      sum += simplex::signed_measure<D, D>(v);
    }
    return sum;
  };
  return hull.dimension == 3 ? cones(Dim<3>{}) : cones(Dim<2>{});
}

int orientation(const double* points, int d) {
  if (d != 2 && d != 3) throw InvalidArgumentError("orientation is defined in R^2 and R^3 only");
  return orient(points, points + d, points + 2 * d, d == 3 ? points + 3 * d : nullptr, d);
}

int cell_orientation(const Mesh& mesh, std::size_t cell) {
  require_full_dimension(mesh, "cell orientation");
  double buffer[12];
  cell_coordinates(mesh, cell, buffer);
  return orientation(buffer, mesh.dimension);
}

OrientationCount count_orientations(const Mesh& mesh) {
  OrientationCount count;
  if (mesh.cell_dimension != mesh.dimension || (mesh.dimension != 2 && mesh.dimension != 3)) return count;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const int o = cell_orientation(mesh, c);
    if (o > 0) {
      ++count.positive;
    } else if (o < 0) {
      ++count.negative;
    } else {
      ++count.degenerate;
    }
  }
  return count;
}

void flip_cells(Mesh& mesh) {
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  if (k < 2) return;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) std::swap(mesh.cells[c * k + k - 2], mesh.cells[c * k + k - 1]);
}

Containment point_in_simplex(const double* point, const double* vertices, int p) {
  if (p != 2 && p != 3) throw InvalidArgumentError("point in simplex is defined for triangles and tetrahedra");
  const int cell_sign = orientation(vertices, p);
  if (cell_sign == 0) {
    // A degenerate cell has no interior; the point can at most touch it, which the exact
    // predicates cannot decide without a lower-dimensional test: report Outside.
    return Containment::Outside;
  }
  const double* v = vertices;
  const int where = p == 3 ? predicates::point_in_tet(point, v, v + 3, v + 6, v + 9, cell_sign)
                           : predicates::point_in_triangle(point, v, v + 2, v + 4, cell_sign);
  return where == 2 ? Containment::Inside : where == 1 ? Containment::Boundary : Containment::Outside;
}

Containment point_in_cell(const Mesh& mesh, std::size_t cell, const double* point) {
  require_full_dimension(mesh, "point in cell");
  double buffer[12];
  cell_coordinates(mesh, cell, buffer);
  return point_in_simplex(point, buffer, mesh.dimension);
}

std::array<double, 3> cell_barycentre(const Mesh& mesh, std::size_t cell) {
  const Index* ids = cell_ids(mesh, cell);
  std::array<double, 3> c{0.0, 0.0, 0.0};
  const int k = mesh.vertices_per_cell();
  const auto d = static_cast<std::size_t>(mesh.dimension);
  for (int i = 0; i < k; ++i)
    for (std::size_t x = 0; x < d; ++x) c[x] += mesh.points[static_cast<std::size_t>(ids[i]) * d + x];
  for (double& x : c) x /= k;
  return c;
}

std::array<double, 3> cell_circumcentre(const Mesh& mesh, std::size_t cell) {
  const Index* ids = cell_ids(mesh, cell);
  return dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    const auto v = simplex::load<P, D>(mesh.points.data(), ids);
    std::array<simplex::Vec<D>, P> e{};
    for (int i = 0; i < P; ++i) e[i] = simplex::sub<D>(v[i + 1], v[0]);
    simplex::Matrix<P> g{};
    for (int i = 0; i < P; ++i)
      for (int j = 0; j < P; ++j) g[i][j] = simplex::dot<D>(e[i], e[j]);
    const double det = simplex::determinant<P>(g);
    std::array<double, 3> c{0.0, 0.0, 0.0};
    if (!(std::abs(det) > 0.0)) {
      c.fill(HUGE_VAL);
      return c;
    }
    // Solve G lambda = b / 2 (b_i = |e_i|^2); the centre is v0 + E lambda.
    const auto adj = simplex::adjugate_symmetric<P>(g);
    for (int x = 0; x < D; ++x) c[x] = v[0][x];
    for (int i = 0; i < P; ++i) {
      double lambda = 0.0;
      for (int j = 0; j < P; ++j) lambda += adj[i][j] * g[j][j];
      lambda /= 2.0 * det;
      for (int x = 0; x < D; ++x) c[x] += lambda * e[i][x];
    }
    return c;
  });
}

}  // namespace amesh
