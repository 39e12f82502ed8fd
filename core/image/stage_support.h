// Helpers shared by the stages of image meshing (internal to core/image).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "core/image/raster.h"
#include "core/mesh.h"

namespace amesh::image::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Tolerance in channel units: percent of 256.
inline double channel_tolerance(double percent) { return percent * 256.0 / 100.0; }

// The first x in [x, end) with row[x] != 0 (or with a[x] & b[x] != 0), or end; zero bytes are
// skipped eight at a time, since the masks scanned here are mostly zero.
inline std::uint64_t load8(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline int next_set(const std::uint8_t* a, int x, int end) {
  while (x + 8 <= end && load8(a + x) == 0) x += 8;
  while (x < end && a[x] == 0) ++x;
  return x;
}
inline int next_set_both(const std::uint8_t* a, const std::uint8_t* b, int x, int end) {
  while (x + 8 <= end && (load8(a + x) & load8(b + x)) == 0) x += 8;
  while (x < end && (a[x] & b[x]) == 0) ++x;
  return x;
}

// A value in dB (or any) with two decimals, for messages.
inline std::string fixed_text(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  return buffer;
}

// The PSNR target's bisection over prefix sizes: hi's mesh (`best`) reaches `psnr_db`, lo's does
// not; narrows the bracket to `tolerance` of hi (or 8 vertices) with make(n) -> a result with
// report.fidelity, and returns hi, `best` its mesh.
template <class Result, class Make>
std::size_t fewest_reaching(std::size_t lo, std::size_t hi, double psnr_db, double tolerance, Make&& make,
                            Result& best) {
  while (hi > lo + std::max<std::size_t>(8, static_cast<std::size_t>(tolerance * static_cast<double>(hi)))) {
    const std::size_t mid = lo + (hi - lo) / 2;
    Result m = make(mid);
    if (m.report.fidelity.psnr_db >= psnr_db) {
      hi = mid;
      best = std::move(m);
    } else {
      lo = mid;
    }
  }
  return hi;
}

inline RasterPoint to_raster(const Mesh& mesh, Index v, int height) {
  const double* p = mesh.points.data() + 2 * static_cast<std::size_t>(v);
  return {p[0], height - p[1]};
}

}  // namespace amesh::image::detail
