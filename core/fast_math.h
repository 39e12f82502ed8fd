// Arc cosines of many values at once. The full evaluation needs the smallest and the largest
// angle of every cell; glibc's vector math library (libmvec, under 4 ulp) computes 2 (SSE2) or
// 4 (AVX2, chosen at run time) per call, several times faster than one std::acos per value.
// Without libmvec this is a loop over std::acos.
#pragma once

#include <cstddef>

namespace amesh::detail {

// out[i] = acos(in[i]) for i < n; in and out may be the same array.
void acos_many(const double* in, double* out, std::size_t n);

}  // namespace amesh::detail
