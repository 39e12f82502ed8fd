// Stages 3 and 4 of the threshold strategy: important vertices and symmetric thinning.
#include "core/image/image_mesher.h"

#include <array>
#include <cstdint>
#include <vector>

#include "core/errors.h"
#include "core/image/stage_support.h"
#include "core/parallel.h"

namespace amesh::image {
namespace {

using namespace detail;

// Zhang-Suen deletability of a pixel by its 8-neighbour code (bit k set: neighbour P(k+2) is
// foreground, P2 = north, clockwise). Bit 0: first sub-iteration, bit 1: second.
struct ThinningTable {
  std::array<std::uint8_t, 256> deletable{};
  ThinningTable() {
    for (int code = 0; code < 256; ++code) {
      int p[8];
      int count = 0;
      for (int k = 0; k < 8; ++k) {
        p[k] = (code >> k) & 1;
        count += p[k];
      }
      int transitions = 0;
      for (int k = 0; k < 8; ++k)
        if (p[k] == 0 && p[(k + 1) % 8] == 1) ++transitions;
      if (count < 2 || count > 6 || transitions != 1) continue;
      const int n = p[0], e = p[2], s = p[4], w = p[6];
      std::uint8_t flags = 0;
      if (n * e * s == 0 && e * s * w == 0) flags |= 1;
      if (n * e * w == 0 && n * s * w == 0) flags |= 2;
      deletable[static_cast<std::size_t>(code)] = flags;
    }
  }
};

const ThinningTable& thinning_table() {
  static const ThinningTable table;
  return table;
}

inline int neighbour_code(const std::uint8_t* m, std::ptrdiff_t i, std::ptrdiff_t w) {
  // P2..P9: N, NE, E, SE, S, SW, W, NW.
  return (m[i - w] != 0) | (m[i - w + 1] != 0) << 1 | (m[i + 1] != 0) << 2 | (m[i + w + 1] != 0) << 3 |
         (m[i + w] != 0) << 4 | (m[i + w - 1] != 0) << 5 | (m[i - 1] != 0) << 6 | (m[i - w - 1] != 0) << 7;
}

}  // namespace

std::vector<std::uint8_t> important_vertices(const PixelDomain& domain, double threshold_percent) {
  if (!(threshold_percent >= 0 && threshold_percent <= 100)) {
    throw InvalidArgumentError("threshold " + std::to_string(threshold_percent) + " % is outside 0..100 %");
  }
  const float t = static_cast<float>(channel_tolerance(threshold_percent));
  const std::size_t n = domain.kept.size();
  std::vector<std::uint8_t> out(n);
  const std::uint8_t* b = domain.boundary.data();
  if (domain.contrast8.size() == n) {
    const std::uint8_t* c = domain.contrast8.data();
    for (std::size_t i = 0; i < n; ++i) out[i] = b[i] ? 2 : (c[i] > t ? 1 : 0);
  } else {
    const float* c = domain.contrast.data();
    for (std::size_t i = 0; i < n; ++i) out[i] = b[i] ? 2 : (c[i] > t ? 1 : 0);
  }
  return out;
}

std::size_t count_important(const std::vector<std::uint8_t>& important) {
  std::size_t count = 0;
  for (const std::uint8_t v : important) count += v != 0;
  return count;
}

int thin(std::vector<std::uint8_t>& m, int width, int height, int iterations) {
  if (iterations < 0) throw InvalidArgumentError("thinning iterations must be >= 0");
  if (m.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw InvalidArgumentError("thinning: mask size does not match the image");
  if (iterations == 0) return 0;
  const auto& table = thinning_table().deletable;
  const std::ptrdiff_t w = width;
  // Candidates: important vertices that are not boundary vertices. Boundary vertices include the
  // image border, so every candidate has all eight neighbours inside the image.
  std::vector<std::ptrdiff_t> candidates;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i] == 1) candidates.push_back(static_cast<std::ptrdiff_t>(i));
  std::vector<std::ptrdiff_t> marked;
  std::vector<std::uint8_t> start;
  const std::ptrdiff_t size = static_cast<std::ptrdiff_t>(m.size());
  // A band that is two vertices wide at the start of an iteration is a sharp edge between two
  // colours, not a thick transition: both sides carry a colour and neither is peeled. (Odd widths
  // end as the middle line, even widths as the middle two.) Directions: N, E, S, W.
  const std::ptrdiff_t step[4] = {-w, 1, w, -1};
  auto sharp_edge = [&](std::ptrdiff_t i) {
    for (int k = 0; k < 4; ++k) {
      if (start[static_cast<std::size_t>(i + step[k])]) continue;  // not open towards k
      const std::ptrdiff_t inner = i - step[k], beyond = i - 2 * step[k];
      const bool wrapped = (k == 1 || k == 3) && (beyond / w != i / w);
      if (start[static_cast<std::size_t>(inner)] &&
          (beyond < 0 || beyond >= size || wrapped || !start[static_cast<std::size_t>(beyond)]))
        return true;
    }
    return false;
  };
  int effective = 0;
  for (int iteration = 0; iteration < iterations && !candidates.empty(); ++iteration) {
    bool removed = false;
    start = m;
    for (int sub = 0; sub < 2; ++sub) {
      const std::uint8_t bit = static_cast<std::uint8_t>(1 << sub);
      marked.clear();
      // Parallel test against the state at the start of the sub-iteration ...
      for (const std::ptrdiff_t i : candidates)
        if ((table[static_cast<std::size_t>(neighbour_code(m.data(), i, w))] & bit) && !sharp_edge(i))
          marked.push_back(i);
      // ... and each deletion re-checked against the deletions already made (this keeps 2x2
      // squares and 2-wide diagonal bands, which plain Zhang-Suen erases completely).
      for (const std::ptrdiff_t i : marked) {
        if (table[static_cast<std::size_t>(neighbour_code(m.data(), i, w))] & bit) {
          m[static_cast<std::size_t>(i)] = 0;
          removed = true;
        }
      }
      std::erase_if(candidates, [&](std::ptrdiff_t i) { return m[static_cast<std::size_t>(i)] == 0; });
    }
    if (!removed) break;
    ++effective;
  }
  return effective;
}

}  // namespace amesh::image
