// Run-time (p, d) -> compile-time simplex kernel, once per call and never per cell.
#pragma once

#include <string>
#include <type_traits>

#include "core/errors.h"

namespace amesh {

template <int N>
using Dim = std::integral_constant<int, N>;

// Calls f(Dim<p>{}, Dim<d>{}) for the supported simplex kinds with 2 <= p <= d <= 3.
template <class F>
decltype(auto) dispatch_simplex(int p, int d, F&& f) {
  if (p == 2 && d == 2) return f(Dim<2>{}, Dim<2>{});
  if (p == 2 && d == 3) return f(Dim<2>{}, Dim<3>{});
  if (p == 3 && d == 3) return f(Dim<3>{}, Dim<3>{});
  throw InvalidMeshError("cells of dimension " + std::to_string(p) + " in R^" + std::to_string(d) +
                         " are not supported here (triangles or tetrahedra needed)");
}

}  // namespace amesh
