// A decoded raster image (DOMAIN.md section 7.1): RGBA channels on the 8-bit scale 0..255 as
// floats, so that 16-bit and float images keep their precision (a 16-bit value v is v * 255 / 65535).
// Row 0 is the top row of the file; mesh coordinates put y up (see pixel_center).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace amesh::image {

using Rgba = std::array<float, 4>;

// The largest image read (or built from an array): 250 megapixels, about 1 GB decoded and 3 GB
// while it is meshed; a larger one is refused before any pixel is stored.
inline constexpr std::size_t kMaxPixels = 250'000'000;

// The pixels are RGBA, row-major from the top row, in one of two stores: `rgba8` (bytes, 4 per
// pixel) for 8-bit files, where a float would only cost 4 times the memory, or `rgba` (floats) for
// 16-bit and float files and for images made in memory. Exactly one of the two holds the pixels;
// at() reads either, for_pixels() runs a loop on the store itself.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;          // width * height * 4, or empty when rgba8 holds the pixels
  std::vector<std::uint8_t> rgba8;  // width * height * 4, or empty
  std::string source;               // file name or description, for messages
  int source_channels = 4;          // channels in the file (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA)
  int source_bits = 8;              // bits per channel in the file (8, 16, 32 for float)

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  bool eight_bit() const { return !rgba8.empty(); }
  // Whether one store holds exactly width * height pixels.
  bool consistent() const {
    return eight_bit() ? rgba.empty() && rgba8.size() == pixel_count() * 4 : rgba.size() == pixel_count() * 4;
  }
  std::size_t index(int x, int row) const {
    return (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
  Rgba at(int x, int row) const {
    const std::size_t i = index(x, row);
    if (eight_bit()) return {float(rgba8[i]), float(rgba8[i + 1]), float(rgba8[i + 2]), float(rgba8[i + 3])};
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
  // Calls f(data) with the store's first value, a const std::uint8_t* or a const float*.
  template <class F>
  decltype(auto) for_pixels(F&& f) const {
    return eight_bit() ? f(rgba8.data()) : f(rgba.data());
  }
};

// Mesh coordinates of the centre of pixel (x, row): (x + 0.5, height - row - 0.5).
inline std::array<double, 2> pixel_center(const Image& image, int x, int row) {
  return {x + 0.5, image.height - row - 0.5};
}

// An image of the given size filled with one colour.
Image make_image(int width, int height, Rgba fill = {0, 0, 0, 255});

// The same image with its pixels in the float store (a copy).
Image as_float(const Image& image);
// Sets pixel (x, row) (rounded to whole numbers in 0..255 in the byte store).
void set_pixel(Image& image, int x, int row, Rgba colour);

// A generated test picture (the shipped sample resources/samples/shapes.png): on a transparent
// background a disc with a thick dark outline, a square with a colour gradient, a triangle and a
// thin line, antialiased. Deterministic.
Image sample_picture(int width = 320, int height = 240);

// The colour at mesh position (px, py), bilinearly interpolated between pixel centres and clamped
// to the image.
Rgba sample(const Image& image, double px, double py);

}  // namespace amesh::image
