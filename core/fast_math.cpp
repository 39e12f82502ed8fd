#include "core/fast_math.h"

#include <cmath>

#if defined(AMESH_HAVE_LIBMVEC) && defined(__x86_64__) && defined(__GNUC__) && \
    !defined(__clang__)  // (clang: the fuzz build)
#include <immintrin.h>
#define AMESH_USE_LIBMVEC 1
extern "C" __m128d _ZGVbN2v_acos(__m128d);  // libmvec, SSE2 variant
extern "C" __m256d _ZGVdN4v_acos(__m256d);  // libmvec, AVX2 variant
#endif

namespace amesh::detail {
namespace {

#ifdef AMESH_USE_LIBMVEC
__attribute__((target("avx2"))) void acos_avx2(const double* in, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(out + i, _ZGVdN4v_acos(_mm256_loadu_pd(in + i)));
  for (; i < n; ++i) out[i] = std::acos(in[i]);
}

void acos_sse2(const double* in, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(out + i, _ZGVbN2v_acos(_mm_loadu_pd(in + i)));
  for (; i < n; ++i) out[i] = std::acos(in[i]);
}

using AcosKernel = void (*)(const double*, double*, std::size_t);
const AcosKernel kAcos = __builtin_cpu_supports("avx2") ? acos_avx2 : acos_sse2;
#endif

}  // namespace

void acos_many(const double* in, double* out, std::size_t n) {
#ifdef AMESH_USE_LIBMVEC
  kAcos(in, out, n);
#else
  for (std::size_t i = 0; i < n; ++i) out[i] = std::acos(in[i]);
#endif
}

}  // namespace amesh::detail
