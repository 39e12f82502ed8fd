// Least-squares vertex colours (VertexColours::Fitted).
//
// The objective is the fidelity pass's: the sum over the compared pixels (kept pixels whose centre
// a triangle covers, each once) of the squared difference between the linearly interpolated colour
// and the pixel. Per triangle the pixels give a 3x3 Gram matrix of barycentric coordinates and a
// 3x4 right-hand side; the normal equations (a sparse, mass-matrix-like SPD system) are solved by
// Jacobi-preconditioned conjugate gradients, element by element, for the four channels at once.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/image/image_mesher.h"
#include "core/image/raster.h"

namespace amesh::image {
namespace {

// Ties a vertex to its sampled colour with this weight (a pixel at the vertex weighs 1): negligible
// wherever pixels support the vertex, decisive where none does.
constexpr double kAnchor = 1e-6;
constexpr int kMaxIterations = 500;
constexpr double kTolerance = 1e-10;  // relative residual

struct Element {
  std::array<double, 6> gram{};  // (0,0) (0,1) (0,2) (1,1) (1,2) (2,2)
  std::array<double, 12> rhs{};  // corner k, channel c at 4k + c
};

using Channels = std::array<double, 4>;

// The normal equations (the elements' Gram matrices plus kAnchor times the identity; right-hand
// side the elements' sums plus kAnchor times the sampled colours), by Jacobi-preconditioned
// conjugate gradients per channel (the channels share the matrix, not the step lengths), started
// from the sampled colours.
std::vector<Channels> solve(const Mesh& mesh, const std::vector<Element>& elements,
                            const std::vector<double>& sampled) {
  const std::size_t nv = mesh.vertex_count(), nt = mesh.cell_count();
  // A x for the four channels: the anchors plus each element's Gram matrix on its corners.
  auto apply = [&](const std::vector<Channels>& x, std::vector<Channels>& y) {
    for (std::size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 4; ++c) y[i][static_cast<std::size_t>(c)] = kAnchor * x[i][static_cast<std::size_t>(c)];
    for (std::size_t t = 0; t < nt; ++t) {
      const Index* v = mesh.cells.data() + 3 * t;
      const auto& g = elements[t].gram;
      const double m[3][3] = {{g[0], g[1], g[2]}, {g[1], g[3], g[4]}, {g[2], g[4], g[5]}};
      for (int a = 0; a < 3; ++a) {
        Channels& out = y[static_cast<std::size_t>(v[a])];
        for (int b = 0; b < 3; ++b) {
          const Channels& in = x[static_cast<std::size_t>(v[b])];
          for (std::size_t c = 0; c < 4; ++c) out[c] += m[a][b] * in[c];
        }
      }
    }
  };
  std::vector<Channels> b(nv), x(nv), r(nv), z(nv), p(nv), q(nv);
  std::vector<double> diagonal(nv, kAnchor);
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t c = 0; c < 4; ++c) {
      b[i][c] = kAnchor * sampled[4 * i + c];
      x[i][c] = sampled[4 * i + c];
    }
  for (std::size_t t = 0; t < nt; ++t) {
    const Index* v = mesh.cells.data() + 3 * t;
    const auto& e = elements[t];
    const double diag[3] = {e.gram[0], e.gram[3], e.gram[5]};
    for (int k = 0; k < 3; ++k) {
      diagonal[static_cast<std::size_t>(v[k])] += diag[k];
      for (std::size_t c = 0; c < 4; ++c)
        b[static_cast<std::size_t>(v[k])][c] += e.rhs[4 * static_cast<std::size_t>(k) + c];
    }
  }
  apply(x, q);
  Channels rz{}, bb{};
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t c = 0; c < 4; ++c) {
      r[i][c] = b[i][c] - q[i][c];
      z[i][c] = r[i][c] / diagonal[i];
      p[i][c] = z[i][c];
      rz[c] += r[i][c] * z[i][c];
      bb[c] += b[i][c] * b[i][c];
    }
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    Channels rr{};
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < 4; ++c) rr[c] += r[i][c] * r[i][c];
    bool done = true;
    for (std::size_t c = 0; c < 4; ++c) done = done && rr[c] <= kTolerance * kTolerance * std::max(bb[c], 1e-300);
    if (done) break;
    apply(p, q);
    Channels pq{}, alpha{}, rz_next{}, beta{};
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < 4; ++c) pq[c] += p[i][c] * q[i][c];
    for (std::size_t c = 0; c < 4; ++c) alpha[c] = pq[c] > 0 ? rz[c] / pq[c] : 0.0;
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < 4; ++c) {
        x[i][c] += alpha[c] * p[i][c];
        r[i][c] -= alpha[c] * q[i][c];
        z[i][c] = r[i][c] / diagonal[i];
        rz_next[c] += r[i][c] * z[i][c];
      }
    for (std::size_t c = 0; c < 4; ++c) beta[c] = rz[c] > 0 ? rz_next[c] / rz[c] : 0.0;
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < 4; ++c) p[i][c] = z[i][c] + beta[c] * p[i][c];
    rz = rz_next;
  }
  return x;
}

}  // namespace

std::vector<double> fit_vertex_colours(const Image& image, const PixelDomain& d, const Mesh& mesh,
                                       const std::vector<double>& sampled) {
  const std::size_t nv = mesh.vertex_count(), nt = mesh.cell_count();
  if (sampled.size() != 4 * nv) throw InvalidArgumentError("fit_vertex_colours: 4 sampled values per vertex expected");
  if (mesh.dimension != 2 || (nt && mesh.vertices_per_cell() != 3))
    throw InvalidArgumentError("fit_vertex_colours: a 2D triangle mesh expected");
  const int w = image.width, h = image.height;
  std::vector<Element> elements(nt);
  std::vector<std::uint8_t> claimed(d.kept.size(), 0);
  auto corner = [&](Index v) {
    return RasterPoint{mesh.points[2 * static_cast<std::size_t>(v)],
                       h - mesh.points[2 * static_cast<std::size_t>(v) + 1]};
  };
  image.for_pixels([&](const auto* px) {
    for (std::size_t t = 0; t < nt; ++t) {
      const Index* v = mesh.cells.data() + 3 * t;
      Element& e = elements[t];
      rasterize_spans(corner(v[0]), corner(v[1]), corner(v[2]), w, h,
                      [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
                        const std::size_t base = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
                        for (int x = x0; x <= x1; ++x, l0 += d0, l1 += d1) {
                          const std::size_t i = base + static_cast<std::size_t>(x);
                          if (!d.kept[i] || claimed[i]) continue;
                          claimed[i] = 1;
                          const double l[3] = {l0, l1, 1.0 - l0 - l1};
                          e.gram[0] += l[0] * l[0], e.gram[1] += l[0] * l[1], e.gram[2] += l[0] * l[2];
                          e.gram[3] += l[1] * l[1], e.gram[4] += l[1] * l[2], e.gram[5] += l[2] * l[2];
                          const auto* p = px + 4 * i;
                          for (int k = 0; k < 3; ++k)
                            for (int c = 0; c < 4; ++c) e.rhs[static_cast<std::size_t>(4 * k + c)] += l[k] * p[c];
                        }
                      });
    }
  });
  std::vector<Channels> x = solve(mesh, elements, sampled);
  std::vector<double> out(4 * nv);
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t c = 0; c < 4; ++c)
      out[4 * i + c] = std::isfinite(x[i][c]) ? std::clamp(x[i][c], 0.0, 255.0) : sampled[4 * i + c];
  return out;
}

}  // namespace amesh::image
