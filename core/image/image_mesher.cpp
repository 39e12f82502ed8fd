#include "core/image/image_mesher.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "core/errors.h"
#include "core/image/error_driven.h"
#include "core/image/raster.h"
#include "core/parallel.h"

namespace amesh::image {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Four float channels as one vector (GCC/Clang vector extension: SSE on x86-64).
using Lanes = float __attribute__((vector_size(16)));
Lanes load_lanes(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// Four byte channels as one vector, and four bytes widened to four floats.
using ByteLanes = std::uint8_t __attribute__((vector_size(4)));
ByteLanes load_bytes(const std::uint8_t* p) {
  ByteLanes b;
  std::memcpy(&b, p, sizeof b);
  return b;
}
ByteLanes byte_difference(ByteLanes a, ByteLanes b) { return a > b ? a - b : b - a; }
ByteLanes byte_maximum(ByteLanes a, ByteLanes b) { return a > b ? a : b; }
Lanes load_lanes(const std::uint8_t* p) { return __builtin_convertvector(load_bytes(p), Lanes); }
using Quad = double __attribute__((vector_size(32)));  // four channels in double precision
Lanes absolute(Lanes v) { return v < 0 ? -v : v; }
Lanes maximum(Lanes a, Lanes b) { return a > b ? a : b; }

// Tolerance in channel units: percent of 256.
double channel_tolerance(double percent) { return percent * 256.0 / 100.0; }

template <class T>
bool matches(const T* p, const IgnoreLayer& layer) {
  const double tol = channel_tolerance(layer.tolerance_percent);
  const int channels = layer.has_alpha ? 4 : 3;
  for (int c = 0; c < channels; ++c) {
    if (std::fabs(static_cast<double>(p[c]) - layer.colour[static_cast<std::size_t>(c)]) > tol) return false;
  }
  return true;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The uniform colour of the image border, if every border pixel lies within `percent` of the
// top-left one.
std::optional<Rgba> uniform_border(const Image& image, double percent) {
  if (image.width <= 0 || image.height <= 0) return std::nullopt;
  IgnoreLayer probe{image.at(0, 0), true, percent};
  auto check = [&](int x, int row) { return matches(image.at(x, row).data(), probe); };
  for (int x = 0; x < image.width; ++x)
    if (!check(x, 0) || !check(x, image.height - 1)) return std::nullopt;
  for (int row = 0; row < image.height; ++row)
    if (!check(0, row) || !check(image.width - 1, row)) return std::nullopt;
  return probe.colour;
}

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

// Deterministic k-means of colours (weighted), initialised by farthest-point selection from the
// weighted mean. Returns one class per item, classes numbered 1..k by increasing luminance.
std::vector<Index> colour_classes(const std::vector<std::array<double, 3>>& colours, const std::vector<double>& weights, int k) {
  const std::size_t n = colours.size();
  std::vector<Index> label(n, 1);
  if (n == 0 || k <= 1) return label;
  auto dist2 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  std::array<double, 3> mean{};
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) mean[static_cast<std::size_t>(c)] += weights[i] * colours[i][static_cast<std::size_t>(c)];
    total += weights[i];
  }
  if (total > 0)
    for (auto& v : mean) v /= total;
  std::vector<std::array<double, 3>> centres;
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::array<double, 3> next = mean;
  for (int c = 0; c < k; ++c) {
    centres.push_back(next);
    double best = -1;
    for (std::size_t i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], dist2(colours[i], centres.back()));
      if (nearest[i] > best) {
        best = nearest[i];
        next = colours[i];
      }
    }
    if (best <= 0) break;  // fewer distinct colours than classes
  }
  const std::size_t kk = centres.size();
  std::vector<std::size_t> assign(n, 0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t best = 0;
      double bd = dist2(colours[i], centres[0]);
      for (std::size_t c = 1; c < kk; ++c) {
        const double d = dist2(colours[i], centres[c]);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      if (best != assign[i] || iteration == 0) changed = changed || best != assign[i];
      assign[i] = best;
    }
    std::vector<std::array<double, 3>> sum(kk, {0, 0, 0});
    std::vector<double> weight(kk, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) sum[assign[i]][static_cast<std::size_t>(c)] += weights[i] * colours[i][static_cast<std::size_t>(c)];
      weight[assign[i]] += weights[i];
    }
    for (std::size_t c = 0; c < kk; ++c)
      if (weight[c] > 0)
        for (int j = 0; j < 3; ++j) centres[c][static_cast<std::size_t>(j)] = sum[c][static_cast<std::size_t>(j)] / weight[c];
    if (!changed && iteration > 0) break;
  }
  std::vector<std::size_t> order(kk);
  for (std::size_t c = 0; c < kk; ++c) order[c] = c;
  auto luminance = [](const std::array<double, 3>& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return luminance(centres[a]) < luminance(centres[b]); });
  std::vector<Index> rank(kk);
  for (std::size_t r = 0; r < kk; ++r) rank[order[r]] = static_cast<Index>(r + 1);
  for (std::size_t i = 0; i < n; ++i) label[i] = rank[assign[i]];
  return label;
}

// The first x in [x, end) with row[x] != 0 (or with a[x] & b[x] != 0), or end; zero bytes are
// skipped eight at a time, since the masks scanned here are mostly zero.
std::uint64_t load8(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
int next_set(const std::uint8_t* a, int x, int end) {
  while (x + 8 <= end && load8(a + x) == 0) x += 8;
  while (x < end && a[x] == 0) ++x;
  return x;
}
int next_set_both(const std::uint8_t* a, const std::uint8_t* b, int x, int end) {
  while (x + 8 <= end && (load8(a + x) & load8(b + x)) == 0) x += 8;
  while (x < end && (a[x] & b[x]) == 0) ++x;
  return x;
}

RasterPoint to_raster(const Mesh& mesh, Index v, int height) {
  const double* p = mesh.points.data() + 2 * static_cast<std::size_t>(v);
  return {p[0], height - p[1]};
}

}  // namespace

IgnoreLayer parse_ignore_layer(std::string_view text) {
  const std::string original(text);
  auto fail = [&](const std::string& why) {
    throw InvalidArgumentError("ignore layer '" + original + "': " + why + " (expected #RRGGBB or #RRGGBBAA, optionally ~TOL%)");
  };
  IgnoreLayer layer;
  const auto tilde = text.find('~');
  std::string_view colour = text.substr(0, tilde);
  if (colour.empty() || colour[0] != '#') fail("a colour starts with '#'");
  colour.remove_prefix(1);
  if (colour.size() != 6 && colour.size() != 8) fail("the colour has " + std::to_string(colour.size()) + " hex digits, not 6 or 8");
  for (std::size_t c = 0; c < colour.size() / 2; ++c) {
    const int hi = hex_digit(colour[2 * c]);
    const int lo = hex_digit(colour[2 * c + 1]);
    if (hi < 0 || lo < 0) fail("'" + std::string(colour.substr(2 * c, 2)) + "' is not a hex number");
    layer.colour[c] = static_cast<float>(hi * 16 + lo);
  }
  layer.has_alpha = colour.size() == 8;
  if (tilde != std::string_view::npos) {
    std::string tol(text.substr(tilde + 1));
    if (!tol.empty() && tol.back() == '%') tol.pop_back();
    if (tol.empty()) fail("the tolerance after '~' is missing");
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(tol, &used);
    } catch (const std::exception&) {
      fail("the tolerance '" + tol + "' is not a number");
    }
    if (used != tol.size()) fail("the tolerance '" + tol + "' is not a number");
    if (!(value >= 0 && value <= 100)) fail("the tolerance must lie in 0..100 %");
    layer.tolerance_percent = value;
  }
  return layer;
}

std::string format_ignore_layer(const IgnoreLayer& layer) {
  char buffer[64];
  auto byte = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 255.0f))); };
  if (layer.has_alpha) {
    std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X%02X~%g%%", byte(layer.colour[0]), byte(layer.colour[1]), byte(layer.colour[2]),
                  byte(layer.colour[3]), layer.tolerance_percent);
  } else {
    std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X~%g%%", byte(layer.colour[0]), byte(layer.colour[1]), byte(layer.colour[2]),
                  layer.tolerance_percent);
  }
  return buffer;
}

PixelDomain classify_pixels(const Image& image, const LayerOptions& options) {
  if (image.width <= 0 || image.height <= 0) throw InvalidArgumentError(image.source + ": the image has no pixels");
  if (!image.consistent()) throw InvalidArgumentError(image.source + ": pixel data does not match the size");
  for (const IgnoreLayer& layer : options.ignore) {
    if (!(layer.tolerance_percent >= 0 && layer.tolerance_percent <= 100))
      throw InvalidArgumentError("ignore layer tolerance must lie in 0..100 %");
  }
  PixelDomain d;
  const int w = image.width, h = image.height;
  d.width = w;
  d.height = h;
  const std::size_t n = image.pixel_count();
  d.kept.resize(n);  // every entry of the three is written below
  d.boundary.resize(n);
  // The contrast of 8-bit pixels is a whole number 0..255: one byte per pixel, not a float.
  if (image.eight_bit()) {
    d.contrast8.resize(n);
  } else {
    d.contrast.resize(n);
  }
  std::vector<IgnoreLayer> layers = options.ignore;
  if (options.auto_background) {
    d.background = uniform_border(image, options.auto_background_tolerance);
    if (d.background) layers.push_back({*d.background, true, options.auto_background_tolerance});
  }
  const std::size_t rows = static_cast<std::size_t>(h), width = static_cast<std::size_t>(w);
  const std::size_t bw = w > 1 ? static_cast<std::size_t>(w - 1) : 0;
  const std::size_t bh = h > 1 ? static_cast<std::size_t>(h - 1) : 0;
  std::vector<std::size_t> row_blocks(rows, 0), row_kept(rows, 0), row_boundary(rows, 0);
  // The passes read the image's own store (bytes or floats): one instance of them for each.
  image.for_pixels([&](const auto* px) {
  // Rows are independent in every pass below (each pixel writes only its own entries), so they
  // run in parallel; the results do not depend on the schedule.
  parallel_for_chunks(rows, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t i = r0 * width; i < r1 * width; ++i) {
      const auto* p = px + 4 * i;
      bool ignored = options.ignore_transparent && p[3] <= 0.0f;
      for (std::size_t l = 0; !ignored && l < layers.size(); ++l) ignored = matches(p, layers[l]);
      d.kept[i] = ignored ? 0 : 1;
    }
  }, 64);
  d.blocks.resize(bw * bh);  // written in full below
  parallel_for_chunks(rows, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) {
      const std::uint8_t* k0 = d.kept.data() + r * width;
      // Complete 2x2 blocks.
      if (r < bh) {
        const std::uint8_t* k1 = k0 + width;
        std::uint8_t* out = d.blocks.data() + r * bw;
        std::size_t count = 0;
        for (std::size_t x = 0; x < bw; ++x) {
          out[x] = k0[x] & k0[x + 1] & k1[x] & k1[x + 1];
          count += out[x];
        }
        row_blocks[r] = count;
      }
      // Boundary: kept, and on the image border or with an ignored pixel among the 8 neighbours.
      const bool border_row = r == 0 || r + 1 == rows;
      const std::uint8_t* up = border_row ? k0 : k0 - width;
      const std::uint8_t* down = border_row ? k0 : k0 + width;
      std::uint8_t* bnd = d.boundary.data() + r * width;
      std::size_t kept = 0, boundary = 0;
      for (std::size_t x = 0; x < width; ++x) {
        if (!k0[x]) {
          bnd[x] = 0;
          continue;
        }
        ++kept;
        bool edge = border_row || x == 0 || x + 1 == width;
        if (!edge) edge = !(up[x - 1] & up[x] & up[x + 1] & k0[x - 1] & k0[x + 1] & down[x - 1] & down[x] & down[x + 1]);
        bnd[x] = edge ? 1 : 0;
        boundary += edge;
      }
      row_kept[r] = kept;
      row_boundary[r] = boundary;
      // Contrast: the largest channel difference to a kept raw-mesh neighbour (left, right, up,
      // down, up-left, down-right).
      const auto* p = px + 4 * r * width;
      using Value = std::remove_const_t<std::remove_pointer_t<decltype(px)>>;
      using Contrast = std::conditional_t<std::is_same_v<Value, std::uint8_t>, std::uint8_t, float>;
      Contrast* con;
      if constexpr (std::is_same_v<Contrast, std::uint8_t>) {
        con = d.contrast8.data() + r * width;
      } else {
        con = d.contrast.data() + r * width;
      }
      auto diff = [](const auto* a, const auto* b) {
        auto dist = [](float u, float v) { return std::fabs(u - v); };
        return std::max(std::max(dist(a[0], b[0]), dist(a[1], b[1])), std::max(dist(a[2], b[2]), dist(a[3], b[3])));
      };
      const std::ptrdiff_t stride = 4 * static_cast<std::ptrdiff_t>(width);
      auto contrast_at = [&](std::size_t x) {
        if (!k0[x]) return 0.0f;
        const auto* q = p + 4 * x;
        float c = 0.0f;
        if (x > 0 && k0[x - 1]) c = std::max(c, diff(q, q - 4));
        if (x + 1 < width && k0[x + 1]) c = std::max(c, diff(q, q + 4));
        if (r > 0) {
          const std::uint8_t* ku = k0 - width;
          if (ku[x]) c = std::max(c, diff(q, q - stride));
          if (x > 0 && ku[x - 1]) c = std::max(c, diff(q, q - stride - 4));
        }
        if (r + 1 < rows) {
          const std::uint8_t* kd = k0 + width;
          if (kd[x]) c = std::max(c, diff(q, q + stride));
          if (x + 1 < width && kd[x + 1]) c = std::max(c, diff(q, q + stride + 4));
        }
        return c;
      };
      if (r > 0 && r + 1 < rows && width > 2) {
        // Away from the border every neighbour exists: four channels at a time, and an ignored
        // neighbour's difference multiplied by zero instead of a branch.
        const std::uint8_t* ku = k0 - width;
        const std::uint8_t* kd = k0 + width;
        con[0] = static_cast<Contrast>(contrast_at(0));
        for (std::size_t x = 1; x + 1 < width; ++x) {
          if (!k0[x]) {
            con[x] = 0;
            continue;
          }
          const auto* q = p + 4 * x;
          if constexpr (std::is_same_v<Value, std::uint8_t>) {
            // Bytes: absolute differences and maxima on the bytes themselves, an ignored
            // neighbour masked out (the same values as the float path, without conversions).
            const ByteLanes centre = load_bytes(q);
            auto term = [&](const std::uint8_t* neighbour, std::uint8_t neighbour_kept) {
              return byte_difference(centre, load_bytes(neighbour)) & static_cast<std::uint8_t>(-neighbour_kept);
            };
            ByteLanes m = term(q - 4, k0[x - 1]);
            m = byte_maximum(m, term(q + 4, k0[x + 1]));
            m = byte_maximum(m, term(q - stride, ku[x]));
            m = byte_maximum(m, term(q - stride - 4, ku[x - 1]));
            m = byte_maximum(m, term(q + stride, kd[x]));
            m = byte_maximum(m, term(q + stride + 4, kd[x + 1]));
            con[x] = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
            continue;
          }
          const Lanes centre = load_lanes(q);
          Lanes m = absolute(centre - load_lanes(q - 4)) * static_cast<float>(k0[x - 1]);
          m = maximum(m, absolute(centre - load_lanes(q + 4)) * static_cast<float>(k0[x + 1]));
          m = maximum(m, absolute(centre - load_lanes(q - stride)) * static_cast<float>(ku[x]));
          m = maximum(m, absolute(centre - load_lanes(q - stride - 4)) * static_cast<float>(ku[x - 1]));
          m = maximum(m, absolute(centre - load_lanes(q + stride)) * static_cast<float>(kd[x]));
          m = maximum(m, absolute(centre - load_lanes(q + stride + 4)) * static_cast<float>(kd[x + 1]));
          con[x] = static_cast<Contrast>(std::max(std::max(m[0], m[1]), std::max(m[2], m[3])));
        }
        con[width - 1] = static_cast<Contrast>(contrast_at(width - 1));
      } else {
        for (std::size_t x = 0; x < width; ++x) con[x] = static_cast<Contrast>(contrast_at(x));
      }
    }
  }, 32);
  });
  std::size_t blocks = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    blocks += row_blocks[r];
    d.kept_count += row_kept[r];
    d.boundary_count += row_boundary[r];
  }
  d.raw_triangles = 2 * blocks;
  return d;
}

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
  if (m.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) throw InvalidArgumentError("thinning: mask size does not match the image");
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
      if (start[static_cast<std::size_t>(inner)] && (beyond < 0 || beyond >= size || wrapped || !start[static_cast<std::size_t>(beyond)])) return true;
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
        if ((table[static_cast<std::size_t>(neighbour_code(m.data(), i, w))] & bit) && !sharp_edge(i)) marked.push_back(i);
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

std::string_view strategy_name(Strategy strategy) { return strategy == Strategy::Threshold ? "threshold" : "error"; }

Strategy parse_strategy(std::string_view name) {
  if (name == "threshold") return Strategy::Threshold;
  if (name == "error") return Strategy::Error;
  throw InvalidArgumentError("unknown strategy '" + std::string(name) + "' (expected threshold or error)");
}

std::string_view vertex_colours_name(VertexColours colours) {
  return colours == VertexColours::Auto ? "auto" : colours == VertexColours::Sampled ? "sampled" : "fitted";
}

VertexColours parse_vertex_colours(std::string_view name) {
  if (name == "auto") return VertexColours::Auto;
  if (name == "sampled") return VertexColours::Sampled;
  if (name == "fitted") return VertexColours::Fitted;
  throw InvalidArgumentError("unknown vertex colours '" + std::string(name) + "' (expected auto, sampled or fitted)");
}

std::string_view fill_mode_name(FillMode mode) { return mode == FillMode::Fill ? "fill" : "holes"; }

FillMode parse_fill_mode(std::string_view name) {
  if (name == "fill") return FillMode::Fill;
  if (name == "holes") return FillMode::Holes;
  throw InvalidArgumentError("unknown mode '" + std::string(name) + "' (expected fill or holes)");
}

engines::MeshRequest remesh_request(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                                    const ImageMeshParams& params) {
  if (important.size() != d.kept.size()) throw InvalidArgumentError("importance mask does not match the image");
  const bool holes = params.remesh.mode == FillMode::Holes;
  const int w = d.width, h = d.height;
  // The error strategy's masks name their boundary points (kMaskBoundaryPoint): no contrast breaks a run.
  const float t = params.strategy == Strategy::Error ? std::numeric_limits<float>::infinity()
                                                     : static_cast<float>(channel_tolerance(params.threshold_percent));
  auto block = [&](int x, int row) { return x >= 0 && row >= 0 && x < w - 1 && row < h - 1 && d.blocks[d.block_index(x, row)]; };
  // Boundary edges at vertex (x, row): right, left, up, down.
  auto edges = [&](int x, int row) {
    const bool right = block(x, row - 1) != block(x, row);
    const bool left = block(x - 1, row - 1) != block(x - 1, row);
    const bool up = block(x - 1, row - 1) != block(x, row - 1);
    const bool down = block(x - 1, row) != block(x, row);
    return std::array<bool, 4>{right, left, up, down};
  };
  auto breaking = [&](int x, int row) {
    const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    if (important[i] == kMaskBoundaryPoint || d.contrast_at(i) > t) return true;
    const auto e = edges(x, row);
    const bool straight_h = e[0] && e[1] && !e[2] && !e[3];
    const bool straight_v = !e[0] && !e[1] && e[2] && e[3];
    return !straight_h && !straight_v;
  };

  engines::MeshRequest request;
  request.triangulation = engines::Triangulation::Constrained;
  request.min_angle = params.remesh.min_angle;
  request.max_size = params.remesh.max_area;
  // The points are pixel centres: fewer than two triangles per pixel, so the budget is at least
  // that (a 100-megapixel image is not refused).
  request.max_cells = std::max(request.max_cells, 2 * image.pixel_count() + 1024);
  Plc& plc = request.input;
  plc.dimension = 2;
  // Point ids of the pixels that segments refer to (boundary vertices and corners); interior
  // points are never looked up, so a small map does instead of an image-sized array.
  std::unordered_map<std::size_t, Index> point_of;
  point_of.reserve(d.boundary_count + 8);
  auto new_point = [&](int x, int row) {
    const auto c = pixel_center(image, x, row);
    const auto id = static_cast<Index>(plc.points.size() / 2);
    plc.points.push_back(c[0]);
    plc.points.push_back(c[1]);
    return id;
  };
  auto add_point = [&](int x, int row) {
    const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    const auto [it, inserted] = point_of.try_emplace(i, 0);
    if (inserted) it->second = new_point(x, row);
    return it->second;
  };
  for (int row = 0; row < h; ++row) {
    const std::uint8_t* marks = important.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    for (int x = next_set(marks, 0, w); x < w; x = next_set(marks, x + 1, w)) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (important[i] == 1) {
        new_point(x, row);  // interior: never on a segment
      } else if (important[i] >= 2) {
        const auto e = edges(x, row);
        const bool on_blocks = e[0] || e[1] || e[2] || e[3] || block(x, row) || block(x - 1, row) || block(x, row - 1) || block(x - 1, row - 1);
        if (!on_blocks) {
          if (!holes) add_point(x, row);  // a kept pixel in no 2x2 block: a point of its own
        } else if (breaking(x, row)) {
          add_point(x, row);
        }
      }
    }
  }
  if (!holes) {
    // The image rectangle as constraints: the engine's domain is everything inside it (the CDT
    // splits these segments at the border points already inserted).
    const Index corners[4] = {add_point(0, 0), add_point(w - 1, 0), add_point(w - 1, h - 1), add_point(0, h - 1)};
    for (int k = 0; k < 4; ++k) {
      if (corners[k] == corners[(k + 1) % 4]) continue;
      plc.segments.push_back(corners[k]);
      plc.segments.push_back(corners[(k + 1) % 4]);
    }
  }
  // Boundary runs, split at the points kept on them.
  auto segment = [&](int x0, int r0, int x1, int r1) {
    plc.segments.push_back(add_point(x0, r0));
    plc.segments.push_back(add_point(x1, r1));
  };
  for (int row = 0; row < h; ++row) {
    int run = -1;
    const std::uint8_t* on_boundary = d.boundary.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    for (int x = 0; x + 1 < w; ++x) {
      if (!(on_boundary[x] & on_boundary[x + 1])) {  // a boundary edge joins two boundary vertices
        run = -1;
        x = next_set_both(on_boundary, on_boundary + 1, x + 1, w - 1) - 1;
        continue;
      }
      const bool edge = block(x, row - 1) != block(x, row);
      if (!edge) continue;
      if (run < 0) run = x;
      const bool continues = x + 2 < w && block(x + 1, row - 1) != block(x + 1, row);
      if (!continues || breaking(x + 1, row)) {
        segment(run, row, x + 1, row);
        run = continues ? x + 1 : -1;
      }
    }
  }
  // Vertical runs, row by row (one open run per column) so that memory is read in order.
  std::vector<int> column_run(static_cast<std::size_t>(w), -1);
  for (int row = 0; row + 1 < h; ++row) {
    const std::uint8_t* here = d.boundary.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    const std::uint8_t* below = here + w;
    for (int x = 0; x < w; ++x) {
      if (!(here[x] & below[x])) {
        const int next = next_set_both(here, below, x + 1, w);
        std::fill(column_run.begin() + x, column_run.begin() + next, -1);
        x = next - 1;
        continue;
      }
      int& run = column_run[static_cast<std::size_t>(x)];
      const bool edge = block(x - 1, row) != block(x, row);
      if (!edge) continue;
      if (run < 0) run = row;
      const bool continues = row + 2 < h && block(x - 1, row + 1) != block(x, row + 1);
      if (!continues || breaking(x, row + 1)) {
        segment(x, run, x, row + 1);
        run = continues ? row + 1 : -1;
      }
    }
  }
  // Hole seeds: one point inside each 4-connected component of missing blocks.
  if (holes && w > 1 && h > 1) {
    std::vector<std::uint8_t> seen(d.blocks.size(), 0);
    std::vector<std::size_t> stack;
    const std::size_t bw = static_cast<std::size_t>(w - 1);
    for (std::size_t b = 0; b < d.blocks.size(); ++b) {
      if (d.blocks[b] || seen[b]) continue;
      const int bx = static_cast<int>(b % bw), br = static_cast<int>(b / bw);
      plc.holes.push_back(bx + 1.0);
      plc.holes.push_back(h - br - 1.0);
      seen[b] = 1;
      stack.push_back(b);
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        const std::size_t cx = c % bw, cy = c / bw;
        auto visit = [&](std::size_t nb) {
          if (!d.blocks[nb] && !seen[nb]) {
            seen[nb] = 1;
            stack.push_back(nb);
          }
        };
        if (cx > 0) visit(c - 1);
        if (cx + 1 < bw) visit(c + 1);
        if (cy > 0) visit(c - bw);
        if (c + bw < d.blocks.size()) visit(c + bw);
      }
    }
  }
  return request;
}

ImageMeshResult remesh_image(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                             const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress) {
  if (image.width < 2 || image.height < 2) {
    throw InvalidArgumentError(image.source + ": the image is " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                               " pixels; a mesh over its pixel centres needs at least 2 x 2 pixels");
  }
  if (!cancel && progress) cancel = progress->cancel_flag();
  const RemeshOptions& opt = params.remesh;
  if (!(opt.min_angle >= 0) || !(opt.max_area >= 0)) throw InvalidArgumentError("minimum angle and maximum area must be >= 0");
  if (opt.classes < 0 || opt.classes > 256) throw InvalidArgumentError("colour classes must lie in 0..256");
  if (important.size() != d.kept.size()) throw InvalidArgumentError("importance mask does not match the image");
  if (d.width != image.width || d.height != image.height) throw InvalidArgumentError("pixel domain does not match the image");
  ImageMeshResult result;
  ImageMeshReport& rep = result.report;
  rep.width = image.width;
  rep.height = image.height;
  rep.pixels = image.pixel_count();
  rep.kept_pixels = d.kept_count;
  rep.raw_triangles = d.raw_triangles;
  rep.boundary_vertices = d.boundary_count;
  rep.important_after = count_important(important);
  rep.background = d.background;
  rep.strategy = params.strategy;
  const bool fitted = opt.colours == VertexColours::Fitted || (opt.colours == VertexColours::Auto && params.strategy == Strategy::Error);
  rep.colours = fitted ? VertexColours::Fitted : VertexColours::Sampled;
  if (d.kept_count == 0) throw InvalidArgumentError(image.source + ": every pixel is ignored: there is nothing to mesh");
  const bool holes = opt.mode == FillMode::Holes;
  if (holes && d.raw_triangles == 0) throw InvalidArgumentError(image.source + ": no 2x2 block of kept pixels: the non-ignored area is empty (try mode fill)");

  const int w = d.width, h = d.height;
  progress_stage(progress, "building the engine input");
  auto start = Clock::now();
  engines::MeshRequest request = remesh_request(image, d, important, params);
  rep.input_points = request.input.point_count();
  rep.constraints = request.input.segments.size() / 2;
  const double prepare = seconds_since(start);

  auto engine = engines::make_engine(opt.engine);
  if (engine->capabilities().dimension != 2) throw InvalidArgumentError("engine '" + opt.engine + "' does not mesh 2D input");
  // While the engine runs (on this thread), a second thread samples the colours of the input
  // points and marks the kept pixels still to compare; neither depends on the triangles.
  enum class Pending : std::uint8_t { no, yes };  // (not a char type: see the pass below)
  const std::vector<double>& input = request.input.points;
  std::vector<double> input_colour(2 * input.size());
  std::vector<Pending> todo(d.kept.size());
  {
    std::thread helper([&] {
      for (std::size_t v = 0; 2 * v < input.size(); ++v) {
        const Rgba c = sample(image, input[2 * v], input[2 * v + 1]);
        std::copy(c.begin(), c.end(), input_colour.begin() + static_cast<std::ptrdiff_t>(4 * v));
      }
      for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = d.kept[i] ? Pending::yes : Pending::no;
    });
    struct Join {
      std::thread& t;
      ~Join() { t.join(); }
    } join{helper};
    progress_set(progress, 0.05);
    if (progress) progress->stage_of_unknown_length("triangulating with " + opt.engine);
    engines::MeshResult meshed = engine->mesh(request, cancel);
    rep.engine = meshed.report;
    rep.warnings = meshed.report.warnings;
    result.mesh = std::move(meshed.mesh);
  }
  Mesh& mesh = result.mesh;
  rep.times.remesh = prepare + rep.engine.seconds;

  // Colours: vertices sample the image (exact at pixel centres); triangles average the pixels
  // whose centres they cover (the colour at their centroid when they cover none).
  engines::check_cancel(cancel);
  progress_set(progress, 0.7);
  progress_stage(progress, "colours and fidelity");
  start = Clock::now();
  const std::size_t nv = mesh.vertex_count(), nt = mesh.cell_count();
  Attribute vcol{"color", 4, std::vector<double>(4 * nv)};
  {
    // The engine puts the input points it uses first, in input order: match them by position
    // (a colour depends on the position only) and sample the rest.
    std::size_t next = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const double x = mesh.points[2 * v], y = mesh.points[2 * v + 1];
      while (2 * next < input.size() && !(input[2 * next] == x && input[2 * next + 1] == y)) ++next;
      double* out = vcol.values.data() + 4 * v;
      if (2 * next < input.size()) {
        std::copy_n(input_colour.begin() + static_cast<std::ptrdiff_t>(4 * next), 4, out);
        ++next;
      } else {
        const Rgba c = sample(image, x, y);
        std::copy(c.begin(), c.end(), out);
      }
    }
  }
  if (fitted) vcol.values = fit_vertex_colours(image, d, mesh, vcol.values);
  // One pass over the covered pixels gives the triangles' mean colours and the fidelity (the
  // interpolated vertex colours against the image; each kept pixel counted once, by the first
  // triangle that covers it). The image is cut into bands of rows processed in parallel; within a
  // band triangles go in order and the bands' sums are added in order, so the result does not
  // depend on the schedule.
  Attribute ccol{"color", 4, std::vector<double>(4 * nt)};
  std::vector<double> covered(nt, 0.0);
  struct Partial {
    std::size_t triangle;
    double sum[4];
    std::size_t count;
  };
  // Bands of rows small enough that a band's pixels stay in cache while its triangles are drawn.
  const int band_rows = 64;
  const int band_count = (h + band_rows - 1) / band_rows;
  std::vector<std::vector<Partial>> partials(static_cast<std::size_t>(band_count));
  std::vector<double> band_error(static_cast<std::size_t>(band_count), 0.0);
  std::vector<std::size_t> band_compared(static_cast<std::size_t>(band_count), 0);
  // Per triangle: the rows whose centres it may cover (clamped to the image), and the cosine of its
  // smallest angle (the one opposite its shortest edge), for the report's minimum angle.
  std::vector<std::pair<int, int>> extent(nt);
  std::mutex chunk_mutex;
  double largest_cos = -1.0;
  parallel_for_chunks(nt, [&](std::size_t first, std::size_t last) {
    double most = -1.0;
    for (std::size_t c = first; c < last; ++c) {
      const Index* v = mesh.cells.data() + 3 * c;
      const double* p[3] = {mesh.points.data() + 2 * static_cast<std::size_t>(v[0]), mesh.points.data() + 2 * static_cast<std::size_t>(v[1]),
                            mesh.points.data() + 2 * static_cast<std::size_t>(v[2])};
      // Raster rows run downwards: y_raster = h - y.
      const double ylo = h - std::max({p[0][1], p[1][1], p[2][1]}), yhi = h - std::min({p[0][1], p[1][1], p[2][1]});
      extent[c] = {std::clamp(static_cast<int>(std::ceil(ylo - 0.5)) - 1, 0, h - 1), std::clamp(static_cast<int>(std::floor(yhi - 0.5)) + 1, 0, h - 1)};
      double e[3];  // squared length of the edge opposite corner k
      for (int k = 0; k < 3; ++k) {
        const double* a = p[(k + 1) % 3];
        const double* b = p[(k + 2) % 3];
        e[k] = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      }
      const int k = e[0] <= e[1] ? (e[0] <= e[2] ? 0 : 2) : (e[1] <= e[2] ? 1 : 2);
      const double u = e[(k + 1) % 3], w2 = e[(k + 2) % 3];
      most = std::max(most, u > 0 && w2 > 0 ? std::clamp((u + w2 - e[k]) / (2.0 * std::sqrt(u * w2)), -1.0, 1.0) : 1.0);
    }
    const std::lock_guard lock(chunk_mutex);
    largest_cos = std::max(largest_cos, most);
  }, 4096);
  // Each band's triangles, in order of their top row (a stable counting sort into a CSR list).
  std::vector<std::size_t> order(nt), first_at(static_cast<std::size_t>(h) + 1, 0);
  for (std::size_t c = 0; c < nt; ++c) ++first_at[static_cast<std::size_t>(extent[c].first) + 1];
  for (std::size_t r = 1; r < first_at.size(); ++r) first_at[r] += first_at[r - 1];
  for (std::size_t c = 0; c < nt; ++c) order[first_at[static_cast<std::size_t>(extent[c].first)]++] = c;
  std::vector<std::size_t> band_start(static_cast<std::size_t>(band_count) + 1, 0);
  for (std::size_t c = 0; c < nt; ++c)
    for (int b = extent[c].first / band_rows; b <= extent[c].second / band_rows; ++b) ++band_start[static_cast<std::size_t>(b) + 1];
  for (std::size_t b = 1; b < band_start.size(); ++b) band_start[b] += band_start[b - 1];
  std::vector<std::uint32_t> band_triangles(band_start.back());
  {
    std::vector<std::size_t> fill(band_start.begin(), band_start.end() - 1);
    for (const std::size_t c : order)
      for (int b = extent[c].first / band_rows; b <= extent[c].second / band_rows; ++b)
        band_triangles[fill[static_cast<std::size_t>(b)]++] = static_cast<std::uint32_t>(c);
  }
  image.for_pixels([&](const auto* px) {  // the image's own store, bytes or floats
  parallel_for_chunks(
      static_cast<std::size_t>(band_count),
      [&](std::size_t first, std::size_t last) {
        for (std::size_t band = first; band < last; ++band) {
          const int r0 = static_cast<int>(band) * band_rows, r1 = std::min(h, r0 + band_rows);
          double error = 0;
          std::size_t compared = 0;
          {
            // Stream the band's pixels into cache first: the triangles visit them out of order.
            const char* p = reinterpret_cast<const char*>(px + 4 * static_cast<std::size_t>(r0) * static_cast<std::size_t>(w));
            const char* end = reinterpret_cast<const char*>(px + 4 * static_cast<std::size_t>(r1) * static_cast<std::size_t>(w));
            for (; p < end; p += 64) __builtin_prefetch(p);
          }
          for (std::size_t e = band_start[band]; e < band_start[band + 1]; ++e) {
            const std::size_t c = band_triangles[e];
            const Index* v = mesh.cells.data() + 3 * c;
            double c0[3], c1[3], c2[3];
            for (int k = 0; k < 3; ++k) {
              c0[k] = vcol.values[4 * static_cast<std::size_t>(v[0]) + static_cast<std::size_t>(k)];
              c1[k] = vcol.values[4 * static_cast<std::size_t>(v[1]) + static_cast<std::size_t>(k)];
              c2[k] = vcol.values[4 * static_cast<std::size_t>(v[2]) + static_cast<std::size_t>(k)];
            }
            // Running sums in locals, so that they stay in registers along a span.
            double s0 = 0, s1 = 0, s2 = 0, s3 = 0, err = 0;
            std::size_t n_cov = 0, n_cmp = 0;
            rasterize_spans(
                to_raster(mesh, v[0], h), to_raster(mesh, v[1], h), to_raster(mesh, v[2], h), w, h,
                [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
                  const std::size_t base = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
                  const auto* pix = px + 4 * base;
                  Pending* pending = todo.data() + base;
                  // The interpolated colour is linear along the span: its value at x0 and its step.
                  const double l2 = 1.0 - l0 - l1;
                  double i0 = l0 * c0[0] + l1 * c1[0] + l2 * c2[0];
                  double i1 = l0 * c0[1] + l1 * c1[1] + l2 * c2[1];
                  double i2 = l0 * c0[2] + l1 * c1[2] + l2 * c2[2];
                  const double g0 = d0 * (c0[0] - c2[0]) + d1 * (c1[0] - c2[0]);
                  const double g1 = d0 * (c0[1] - c2[1]) + d1 * (c1[1] - c2[1]);
                  const double g2 = d0 * (c0[2] - c2[2]) + d1 * (c1[2] - c2[2]);
                  n_cov += static_cast<std::size_t>(x1 - x0 + 1);
                  for (int x = x0; x <= x1; ++x, i0 += g0, i1 += g1, i2 += g2) {
                    const auto* p = pix + 4 * x;
                    s0 += p[0];
                    s1 += p[1];
                    s2 += p[2];
                    s3 += p[3];
                    if (pending[x] == Pending::no) continue;
                    pending[x] = Pending::no;
                    const double e0 = i0 - p[0], e1 = i1 - p[1], e2 = i2 - p[2];
                    err += e0 * e0 + e1 * e1 + e2 * e2;
                    ++n_cmp;
                  }
                },
                r0, r1);
            error += err;
            compared += n_cmp;
            if (extent[c].first >= r0 && extent[c].second < r1) {
              // Entirely in this band: no other band touches this triangle.
              double* out = ccol.values.data() + 4 * c;
              out[0] = s0, out[1] = s1, out[2] = s2, out[3] = s3;
              covered[c] = static_cast<double>(n_cov);
            } else if (n_cov) {
              partials[band].push_back({c, {s0, s1, s2, s3}, n_cov});
            }
          }
          band_error[band] = error;
          band_compared[band] = compared;
        }
      },
      1);
  });
  double error = 0;
  std::size_t compared = 0;
  for (int band = 0; band < band_count; ++band) {
    for (const Partial& part : partials[static_cast<std::size_t>(band)]) {
      for (int k = 0; k < 4; ++k) ccol.values[4 * part.triangle + static_cast<std::size_t>(k)] += part.sum[k];
      covered[part.triangle] += static_cast<double>(part.count);
    }
    error += band_error[static_cast<std::size_t>(band)];
    compared += band_compared[static_cast<std::size_t>(band)];
  }
  for (std::size_t c = 0; c < nt; ++c) {
    if (covered[c] == 0) {
      const Index* v = mesh.cells.data() + 3 * c;
      const double cx = (mesh.points[2 * static_cast<std::size_t>(v[0])] + mesh.points[2 * static_cast<std::size_t>(v[1])] + mesh.points[2 * static_cast<std::size_t>(v[2])]) / 3;
      const double cy = (mesh.points[2 * static_cast<std::size_t>(v[0]) + 1] + mesh.points[2 * static_cast<std::size_t>(v[1]) + 1] + mesh.points[2 * static_cast<std::size_t>(v[2]) + 1]) / 3;
      const Rgba s = sample(image, cx, cy);
      for (int k = 0; k < 4; ++k) ccol.values[4 * c + static_cast<std::size_t>(k)] = s[static_cast<std::size_t>(k)];
    } else {
      for (int k = 0; k < 4; ++k) ccol.values[4 * c + static_cast<std::size_t>(k)] /= covered[c];
    }
    covered[c] = std::max(covered[c], 1.0);
  }
  rep.fidelity.compared_pixels = compared;
  rep.fidelity.uncovered_pixels = d.kept_count - compared;
  rep.fidelity.mse = compared ? error / (3.0 * static_cast<double>(compared)) : 0.0;
  // An error below kExactMse (fitted colours of an exact mesh leave rounding noise) counts as none.
  if (rep.fidelity.mse < kExactMse) rep.fidelity.mse = 0.0;
  rep.fidelity.psnr_db = rep.fidelity.mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / rep.fidelity.mse) : std::numeric_limits<double>::infinity();
  progress_set(progress, 0.9);
  if (opt.classes > 0) {
    progress_stage(progress, "colour classes");
    std::vector<std::array<double, 3>> colours(nt);
    for (std::size_t c = 0; c < nt; ++c) colours[c] = {ccol.values[4 * c], ccol.values[4 * c + 1], ccol.values[4 * c + 2]};
    mesh.regions = colour_classes(colours, covered, opt.classes);
  } else {
    mesh.regions.clear();
  }
  mesh.set_vertex_attribute(std::move(vcol));
  mesh.set_cell_attribute(std::move(ccol));
  rep.times.colour = seconds_since(start);

  rep.vertices = nv;
  rep.triangles = nt;
  rep.steiner_points = rep.engine.steiner_points;
  rep.compression = nv ? static_cast<double>(rep.pixels) / static_cast<double>(nv) : 0.0;
  rep.min_angle = nt ? std::acos(largest_cos) * 180.0 / M_PI : 0.0;
  rep.quality = quality_summary(cell_quality(mesh, QualityMeasure::Shape), QualityMeasure::Shape);
  return result;
}

namespace {

// Stages 3 and 4 with their times, shared by mesh_image and ImagePipeline.
MaskStage mask_stage(const PixelDomain& domain, const ImageMeshParams& params) {
  if (params.thinning_iterations < 0) throw InvalidArgumentError("thinning iterations must be >= 0");
  MaskStage m;
  auto start = Clock::now();
  m.mask = important_vertices(domain, params.threshold_percent);
  m.before = count_important(m.mask);
  m.importance = seconds_since(start);
  start = Clock::now();
  const int effective = thin(m.mask, domain.width, domain.height, params.thinning_iterations);
  m.after = effective > 0 ? count_important(m.mask) : m.before;
  m.thinning = seconds_since(start);
  return m;
}

// Stages 5-8 on the results of the earlier stages, with their counts and times in the report.
ImageMeshResult finish(const Image& image, const PixelDomain& domain, const MaskStage& m, double classify, const ImageMeshParams& params,
                       const engines::CancelFlag* cancel, Progress* progress) {
  Progress rest = progress_part(progress, 0.25, 1.0);
  ImageMeshResult result = remesh_image(image, domain, m.mask, params, cancel, progress ? &rest : nullptr);
  result.report.important_before = m.before;
  result.report.times.classify = classify;
  result.report.times.importance = m.importance;
  result.report.times.thinning = m.thinning;
  return result;
}

}  // namespace

ImageMeshResult mesh_image(const Image& image, const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  const auto start = Clock::now();
  progress_stage(progress, "classifying pixels");
  const PixelDomain domain = classify_pixels(image, params.layers);
  const double classify = seconds_since(start);
  engines::check_cancel(cancel);
  progress_set(progress, 0.15);
  if (params.strategy == Strategy::Error) {
    progress_stage(progress, "greedy insertion");
    GreedyInserter greedy(image, domain, params);
    Progress rest = progress_part(progress, 0.15, 1.0);
    ImageMeshResult result = mesh_error_driven(image, domain, greedy, params, cancel, progress ? &rest : nullptr);
    result.report.times.classify = classify;
    return result;
  }
  progress_stage(progress, "important vertices and thinning");
  const MaskStage mask = mask_stage(domain, params);
  engines::check_cancel(cancel);
  progress_set(progress, 0.25);
  return finish(image, domain, mask, classify, params, cancel, progress);
}

ImagePipeline::ImagePipeline(Image image) : image_(std::move(image)) {}
ImagePipeline::~ImagePipeline() = default;

const PixelDomain& ImagePipeline::domain(const LayerOptions& layers) {
  if (!layers_ || !(*layers_ == layers)) {
    greedy_.reset();  // it refers to the domain
    layers_.reset();
    const auto start = Clock::now();
    domain_ = classify_pixels(image_, layers);
    layers_ = layers;
    mask_key_.reset();
    classify_seconds_ = seconds_since(start);
  }
  return domain_;
}

GreedyInserter& ImagePipeline::greedy(const ImageMeshParams& params) {
  domain(params.layers);
  if (!greedy_ || greedy_mode_ != params.remesh.mode) {
    greedy_.reset();
    greedy_ = std::make_unique<GreedyInserter>(image_, domain_, params);
    greedy_mode_ = params.remesh.mode;
  }
  return *greedy_;
}

const std::vector<std::uint8_t>& ImagePipeline::important(const ImageMeshParams& params) {
  if (params.strategy == Strategy::Error) {
    GreedyInserter& g = greedy(params);
    if (params.vertices > 0) {
      if (params.vertices < g.initial_count())
        throw InvalidArgumentError("a budget of " + std::to_string(params.vertices) + " vertices is below the " + std::to_string(g.initial_count()) +
                                   " the boundary needs");
      g.insert_until_count(params.vertices);
      error_mask_ = g.mask(std::min(params.vertices, g.vertex_count()));
    } else {
      // The overlay's estimate: the running PSNR of sampled colours (mesh_error_driven searches
      // with the fitted ones, which need fewer vertices). An inserter that went further before
      // shows its whole sequence.
      g.insert_until_psnr(params.psnr_db, std::numeric_limits<std::size_t>::max());
      error_mask_ = g.mask(g.prefix_reaching(params.psnr_db));
    }
    return error_mask_;
  }
  domain(params.layers);
  const std::pair<double, int> key{params.threshold_percent, params.thinning_iterations};
  if (!mask_key_ || *mask_key_ != key) {
    mask_ = mask_stage(domain_, params);
    mask_key_ = key;
  }
  return mask_.mask;
}

StageTimes ImagePipeline::last_times() const {
  StageTimes t = times_;
  t.classify = classify_seconds_;
  t.importance = mask_.importance;
  t.thinning = mask_.thinning;
  return t;
}


ImageMeshResult ImagePipeline::run(const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress) {
  if (params.strategy == Strategy::Error) {
    const bool classified = !layers_ || !(*layers_ == params.layers);
    progress_stage(progress, classified ? "classifying pixels" : "greedy insertion");
    const auto start = Clock::now();
    GreedyInserter& g = greedy(params);
    const double setup = seconds_since(start);
    ImageMeshResult result = mesh_error_driven(image_, domain_, g, params, cancel, progress, &error_mask_);
    last_error_ = true;
    result.report.times.classify = classified ? classify_seconds_ : 0.0;
    result.report.times.importance += classified ? std::max(0.0, setup - classify_seconds_) : setup;
    times_ = result.report.times;
    return result;
  }
  // Stages served from the cache report no time.
  const bool classified = !layers_ || !(*layers_ == params.layers);
  const bool masked = classified || !mask_key_ || *mask_key_ != std::pair<double, int>{params.threshold_percent, params.thinning_iterations};
  progress_stage(progress, "classifying pixels and important vertices");
  important(params);
  last_error_ = false;
  ImageMeshResult result = finish(image_, domain_, mask_, classified ? classify_seconds_ : 0.0, params, cancel, progress);
  if (!masked) result.report.times.importance = result.report.times.thinning = 0.0;
  times_ = result.report.times;
  return result;
}

}  // namespace amesh::image
