// Stage 2 of image meshing: ignored layers and the pixel domain (kept pixels, boundary, contrast).
#include "core/image/image_mesher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "core/errors.h"
#include "core/image/stage_support.h"
#include "core/parallel.h"

namespace amesh::image {
namespace {

using namespace detail;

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

}  // namespace

IgnoreLayer parse_ignore_layer(std::string_view text) {
  const std::string original(text);
  auto fail = [&](const std::string& why) {
    throw InvalidArgumentError("ignore layer '" + original + "': " + why +
                               " (expected #RRGGBB or #RRGGBBAA, optionally ~TOL%)");
  };
  IgnoreLayer layer;
  const auto tilde = text.find('~');
  std::string_view colour = text.substr(0, tilde);
  if (colour.empty() || colour[0] != '#') fail("a colour starts with '#'");
  colour.remove_prefix(1);
  if (colour.size() != 6 && colour.size() != 8)
    fail("the colour has " + std::to_string(colour.size()) + " hex digits, not 6 or 8");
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
    std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X%02X~%g%%", byte(layer.colour[0]), byte(layer.colour[1]),
                  byte(layer.colour[2]), byte(layer.colour[3]), layer.tolerance_percent);
  } else {
    std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X~%g%%", byte(layer.colour[0]), byte(layer.colour[1]),
                  byte(layer.colour[2]), layer.tolerance_percent);
  }
  return buffer;
}

namespace {

// Kept: not fully transparent (when asked) and in no ignored layer. Rows in parallel.
template <class T>
void mark_kept(const T* px, const std::vector<IgnoreLayer>& layers, bool ignore_transparent, PixelDomain& d) {
  const std::size_t rows = static_cast<std::size_t>(d.height), width = static_cast<std::size_t>(d.width);
  parallel_for_chunks(
      rows,
      [&](std::size_t r0, std::size_t r1) {
        for (std::size_t i = r0 * width; i < r1 * width; ++i) {
          const T* p = px + 4 * i;
          bool ignored = ignore_transparent && p[3] <= 0.0f;
          for (std::size_t l = 0; !ignored && l < layers.size(); ++l) ignored = matches(p, layers[l]);
          d.kept[i] = ignored ? 0 : 1;
        }
      },
      64);
}

struct RowCounts {
  std::size_t blocks = 0, kept = 0, boundary = 0;
};

// Row r's complete 2x2 blocks (with row r + 1) and boundary pixels: kept, and on the image border
// or with an ignored pixel among the 8 neighbours.
RowCounts blocks_and_boundary_row(PixelDomain& d, std::size_t r) {
  const std::size_t rows = static_cast<std::size_t>(d.height), width = static_cast<std::size_t>(d.width);
  const std::size_t bw = width > 1 ? width - 1 : 0, bh = rows > 1 ? rows - 1 : 0;
  RowCounts counts;
  const std::uint8_t* k0 = d.kept.data() + r * width;
  if (r < bh) {
    const std::uint8_t* k1 = k0 + width;
    std::uint8_t* out = d.blocks.data() + r * bw;
    for (std::size_t x = 0; x < bw; ++x) {
      out[x] = k0[x] & k0[x + 1] & k1[x] & k1[x + 1];
      counts.blocks += out[x];
    }
  }
  const bool border_row = r == 0 || r + 1 == rows;
  const std::uint8_t* up = border_row ? k0 : k0 - width;
  const std::uint8_t* down = border_row ? k0 : k0 + width;
  std::uint8_t* bnd = d.boundary.data() + r * width;
  for (std::size_t x = 0; x < width; ++x) {
    if (!k0[x]) {
      bnd[x] = 0;
      continue;
    }
    ++counts.kept;
    bool edge = border_row || x == 0 || x + 1 == width;
    if (!edge) edge = !(up[x - 1] & up[x] & up[x + 1] & k0[x - 1] & k0[x + 1] & down[x - 1] & down[x] & down[x + 1]);
    bnd[x] = edge ? 1 : 0;
    counts.boundary += edge;
  }
  return counts;
}

// Row r's contrast: the largest channel difference to a kept raw-mesh neighbour (left, right, up,
// down, up-left, down-right).
template <class T>
void contrast_row(const T* px, PixelDomain& d, std::size_t r) {
  const std::size_t rows = static_cast<std::size_t>(d.height), width = static_cast<std::size_t>(d.width);
  const std::uint8_t* k0 = d.kept.data() + r * width;
  const T* p = px + 4 * r * width;
  using Value = T;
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

}  // namespace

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
  d.kept.resize(n);  // every entry of these is written below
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
  const std::size_t rows = static_cast<std::size_t>(h);
  d.blocks.resize((w > 1 ? static_cast<std::size_t>(w - 1) : 0) * (h > 1 ? static_cast<std::size_t>(h - 1) : 0));
  std::vector<RowCounts> counts(rows);
  // The passes read the image's own store (bytes or floats): one instance of them for each. Rows
  // are independent in every pass (each pixel writes only its own entries), so they run in
  // parallel; the results do not depend on the schedule.
  image.for_pixels([&](const auto* px) {
    mark_kept(px, layers, options.ignore_transparent, d);
    parallel_for_chunks(
        rows,
        [&](std::size_t r0, std::size_t r1) {
          for (std::size_t r = r0; r < r1; ++r) {
            counts[r] = blocks_and_boundary_row(d, r);
            contrast_row(px, d, r);
          }
        },
        32);
  });
  std::size_t blocks = 0;
  for (const RowCounts& c : counts) {
    blocks += c.blocks;
    d.kept_count += c.kept;
    d.boundary_count += c.boundary;
  }
  d.raw_triangles = 2 * blocks;
  return d;
}

}  // namespace amesh::image
