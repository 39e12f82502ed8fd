#include "core/image/image.h"

#include <algorithm>
#include <cmath>

namespace amesh::image {

Image make_image(int width, int height, Rgba fill) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(image.pixel_count() * 4);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) std::copy(fill.begin(), fill.end(), image.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
  image.source = "generated " + std::to_string(width) + "x" + std::to_string(height) + " image";
  return image;
}

void set_pixel(Image& image, int x, int row, Rgba colour) {
  float* p = image.rgba.data() + (static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 4;
  std::copy(colour.begin(), colour.end(), p);
}

Rgba sample(const Image& image, double px, double py) {
  if (image.width <= 0 || image.height <= 0) return {0, 0, 0, 0};
  // Continuous pixel coordinates: u along x, v along rows, centres at integers.
  const double u = std::clamp(px - 0.5, 0.0, static_cast<double>(image.width - 1));
  const double v = std::clamp(image.height - py - 0.5, 0.0, static_cast<double>(image.height - 1));
  const int x0 = static_cast<int>(std::floor(u));
  const int y0 = static_cast<int>(std::floor(v));
  const int x1 = std::min(x0 + 1, image.width - 1);
  const int y1 = std::min(y0 + 1, image.height - 1);
  const double fu = u - x0;
  const double fv = v - y0;
  Rgba out{};
  const float* p00 = image.pixel(x0, y0);
  const float* p10 = image.pixel(x1, y0);
  const float* p01 = image.pixel(x0, y1);
  const float* p11 = image.pixel(x1, y1);
  for (int c = 0; c < 4; ++c) {
    const double top = p00[c] + (p10[c] - p00[c]) * fu;
    const double bottom = p01[c] + (p11[c] - p01[c]) * fu;
    out[static_cast<std::size_t>(c)] = static_cast<float>(top + (bottom - top) * fv);
  }
  return out;
}

}  // namespace amesh::image
