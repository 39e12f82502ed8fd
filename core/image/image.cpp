#include "core/image/image.h"

#include <algorithm>
#include <cmath>

namespace amesh::image {

Image make_image(int width, int height, Rgba fill) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(image.pixel_count() * 4);
  for (std::size_t i = 0; i < image.pixel_count(); ++i)
    std::copy(fill.begin(), fill.end(), image.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
  image.source = "generated " + std::to_string(width) + "x" + std::to_string(height) + " image";
  return image;
}

void set_pixel(Image& image, int x, int row, Rgba colour) {
  const std::size_t i = image.index(x, row);
  if (image.eight_bit()) {
    for (std::size_t c = 0; c < 4; ++c)
      image.rgba8[i + c] = static_cast<std::uint8_t>(std::lround(std::clamp(colour[c], 0.0f, 255.0f)));
  } else {
    std::copy(colour.begin(), colour.end(), image.rgba.begin() + static_cast<std::ptrdiff_t>(i));
  }
}

Image as_float(const Image& image) {
  Image out = image;
  if (image.eight_bit()) {
    out.rgba.assign(image.rgba8.begin(), image.rgba8.end());
    out.rgba8 = {};
  }
  return out;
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
  const Rgba p00 = image.at(x0, y0), p10 = image.at(x1, y0), p01 = image.at(x0, y1), p11 = image.at(x1, y1);
  for (std::size_t c = 0; c < 4; ++c) {
    const double top = p00[c] + (p10[c] - p00[c]) * fu;
    const double bottom = p01[c] + (p11[c] - p01[c]) * fu;
    out[c] = static_cast<float>(top + (bottom - top) * fv);
  }
  return out;
}

Image sample_picture(int width, int height) {
  Image img = make_image(width, height, {255, 255, 255, 0});
  img.source = "sample picture";
  const double s = std::min(width, height) / 240.0;
  // Coverage of a shape by 4 x 4 subsamples per pixel (antialiasing), then "over" compositing.
  auto paint = [&](auto inside, auto colour) {
    for (int row = 0; row < height; ++row) {
      for (int x = 0; x < width; ++x) {
        int hits = 0;
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx) hits += inside(x + (sx + 0.5) / 4.0, row + (sy + 0.5) / 4.0) ? 1 : 0;
        if (hits == 0) continue;
        const double a = hits / 16.0;
        const Rgba c = colour(x + 0.5, row + 0.5);
        float* p = img.rgba.data() +
                   (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
        const double ca = a * c[3] / 255.0, da = p[3] / 255.0;
        const double out_a = ca + da * (1 - ca);
        for (int k = 0; k < 3; ++k) {
          const double v = out_a > 0 ? (c[static_cast<std::size_t>(k)] * ca + p[k] * da * (1 - ca)) / out_a : 0.0;
          p[k] = static_cast<float>(std::round(v));
        }
        p[3] = static_cast<float>(std::round(255.0 * out_a));
      }
    }
  };
  auto flat = [](Rgba c) { return [c](double, double) { return c; }; };
  // Square with a horizontal gradient from orange to yellow.
  const double x0 = 150 * s, x1 = 290 * s, y0 = 30 * s, y1 = 150 * s;
  paint([&](double x, double y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; },
        [&](double x, double) {
          const double t = (x - x0) / (x1 - x0);
          return Rgba{250.0f, static_cast<float>(std::round(120 + 120 * t)), 30.0f, 255.0f};
        });
  // Disc with a thick dark outline.
  const double cx = 95 * s, cy = 110 * s, r = 70 * s;
  paint([&](double x, double y) { return std::hypot(x - cx, y - cy) <= r; }, flat({20, 30, 60, 255}));
  paint([&](double x, double y) { return std::hypot(x - cx, y - cy) <= r - 7 * s; }, flat({60, 120, 210, 255}));
  // Triangle.
  const double ax = 170 * s, ay = 220 * s, bx = 300 * s, by = 215 * s, qx = 230 * s, qy = 120 * s;
  auto edge = [](double px, double py, double ux, double uy, double vx, double vy) {
    return (vx - ux) * (py - uy) - (vy - uy) * (px - ux);
  };
  paint(
      [&](double x, double y) {
        const double e0 = edge(x, y, ax, ay, bx, by), e1 = edge(x, y, bx, by, qx, qy), e2 = edge(x, y, qx, qy, ax, ay);
        return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
      },
      flat({200, 40, 50, 255}));
  // A thin grey line across the picture.
  paint(
      [&](double x, double y) {
        return std::fabs((y - 200 * s) - 0.25 * (x - 20 * s)) <= 1.0 * s && x >= 20 * s && x <= 140 * s;
      },
      flat({90, 90, 90, 255}));
  return img;
}

}  // namespace amesh::image
