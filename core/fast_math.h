// Two arc cosines at once. The full evaluation needs the smallest and the largest angle of every
// cell; glibc's vector math library computes a pair in one SSE2 call (under 4 ulp), about half
// the cost of two scalar calls. Elsewhere, two std::acos calls.
#pragma once

#include <cmath>
#include <utility>

// AMESH_HAVE_LIBMVEC is defined by the build when libmvec was found.
#if defined(AMESH_HAVE_LIBMVEC) && defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
extern "C" __m128d _ZGVbN2v_acos(__m128d);  // libmvec, glibc >= 2.35
#endif

namespace amesh::detail {

inline std::pair<double, double> acos_pair(double a, double b) {
#if defined(AMESH_HAVE_LIBMVEC) && defined(__SSE2__) && defined(__x86_64__)
  const __m128d r = _ZGVbN2v_acos(_mm_set_pd(b, a));
  return {_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r))};
#else
  return {std::acos(a), std::acos(b)};
#endif
}

}  // namespace amesh::detail
