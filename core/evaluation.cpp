#include "core/evaluation.h"

#include <algorithm>
#include <cmath>

#include "core/classify_kernel.h"
#include "core/dispatch.h"
#include "core/parallel.h"

namespace amesh {

CellEvaluation evaluate_cells(const Mesh& mesh) {
  CellEvaluation out;
  const std::size_t n = mesh.cell_count();
  out.shape.resize(n);
  out.min_angle.resize(n);
  out.max_angle.resize(n);
  out.classification.cell_dimension = mesh.cell_dimension;
  out.classification.classes.resize(n);
  out.classification.degrees.resize(n);
  out.classification.degenerate.resize(n);
  constexpr double kDegrees = 57.295779513082320877;
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    parallel_for_chunks(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        const auto v = simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + c * (P + 1));
        const auto a = simplex::analyse<P, D>(v);
        double sum = 0.0;
        for (double x : a.edge_sq) sum += x;
        const double rms2 = sum / simplex::edge_count(P);
        const double denom = P == 3 ? rms2 * std::sqrt(rms2) : rms2;
        out.shape[c] = rms2 > 0.0 ? simplex::shape_normalisation<P>() * a.measure / denom : 0.0;
        const auto [lo, hi] = std::minmax_element(a.angle_cos.begin(), a.angle_cos.end());
        out.min_angle[c] = std::acos(*hi) * kDegrees;
        out.max_angle[c] = std::acos(*lo) * kDegrees;
        const auto r = detail::classify_simplex<P, D>(v, a);
        out.classification.classes[c] = r.cell_class;
        out.classification.degrees[c] = r.degree;
        out.classification.degenerate[c] = r.degenerate ? 1 : 0;
      }
    });
  });
  return out;
}

}  // namespace amesh
