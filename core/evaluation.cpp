#include "core/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/classify_kernel.h"
#include "core/dispatch.h"
#include "core/fast_math.h"
#include "core/parallel.h"
#include "core/quality.h"
#include "core/tet_batch_kernel.h"

namespace amesh {

CellEvaluation evaluate_cells(const Mesh& mesh, Progress* progress) {
  CellEvaluation out;
  const std::size_t n = mesh.cell_count();
  out.shape.resize(n);
  out.min_angle.resize(n);
  out.max_angle.resize(n);
  out.classification.cell_dimension = mesh.cell_dimension;
  out.classification.classes.resize(n);
  out.classification.degrees.resize(n);
  out.classification.degenerate.resize(n);
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    auto body = [&](std::size_t b, std::size_t e) {
      std::size_t c = b;
      if constexpr (P == 3 && D == 3) {
        // Batches of tetrahedra through the SIMD-friendly kernel; cells that are not round
        // (a few percent in practice) are classified by the scalar kernel.
        // The kernel writes shape and the two extreme cosines straight into the output, where
        // they become angles while still in cache.
        double radius_ratio[detail::kTetBatch];
        for (; c + detail::kTetBatch <= e; c += detail::kTetBatch) {
          detail::evaluate_tet_batch(
              mesh.points.data(), mesh.cells.data(), c,
              {out.shape.data() + c, out.min_angle.data() + c, out.max_angle.data() + c, radius_ratio});
          double* lo = out.min_angle.data() + c;
          double* hi = out.max_angle.data() + c;
          detail::acos_many(lo, lo, detail::kTetBatch);
          detail::acos_many(hi, hi, detail::kTetBatch);
          for (int l = 0; l < detail::kTetBatch; ++l) {
            lo[l] *= kDegreesPerRadian;
            hi[l] *= kDegreesPerRadian;
          }
          for (int l = 0; l < detail::kTetBatch; ++l) {
            const std::size_t cell = c + static_cast<std::size_t>(l);
            if (radius_ratio[l] >= 0.5) {
              out.classification.classes[cell] = CellClass::Round;
              out.classification.degrees[cell] = static_cast<float>(100.0 * radius_ratio[l]);
              out.classification.degenerate[cell] = 0;
            } else {
              const auto v = simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + cell * (P + 1));
              const auto k = detail::classify_simplex<P, D>(v, simplex::analyse<P, D>(v));
              out.classification.classes[cell] = k.cell_class;
              out.classification.degrees[cell] = k.degree;
              out.classification.degenerate[cell] = k.degenerate ? 1 : 0;
            }
          }
        }
      }
      for (; c < e; ++c) {
        const auto v = simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + c * (P + 1));
        const auto a = simplex::analyse<P, D>(v);
        out.shape[c] = simplex::shape_quality<P>(a);
        const auto [lo, hi] = std::minmax_element(a.angle_cos.begin(), a.angle_cos.end());
        double angles[2] = {*hi, *lo};  // the smallest angle has the largest cosine
        detail::acos_many(angles, angles, 2);
        out.min_angle[c] = angles[0] * kDegreesPerRadian;
        out.max_angle[c] = angles[1] * kDegreesPerRadian;
        const auto r = detail::classify_simplex<P, D>(v, a);
        out.classification.classes[c] = r.cell_class;
        out.classification.degrees[c] = r.degree;
        out.classification.degenerate[c] = r.degenerate ? 1 : 0;
      }
    };
    if (!progress) {
      parallel_for_chunks(n, body);
      return;
    }
    // With a listener: slices of about 2 % (at least 256k cells), each in parallel, reporting and
    // checking for cancellation between them.
    progress->stage("evaluating " + std::to_string(n) + " cells");
    const std::size_t slice = std::max<std::size_t>(n / 50, std::size_t{1} << 18);
    for (std::size_t off = 0; off < n; off += slice) {
      progress->check();
      const std::size_t len = std::min(slice, n - off);
      parallel_for_chunks(len, [&](std::size_t b, std::size_t e) { body(off + b, off + e); });
      progress->set(off + len, n);
    }
  });
  if (mesh.cell_dimension == mesh.dimension) mirror_if_flipped(out.shape);
  return out;
}

}  // namespace amesh
