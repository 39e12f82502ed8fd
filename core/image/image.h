// A decoded raster image (DOMAIN.md section 7.1): RGBA channels on the 8-bit scale 0..255 as
// floats, so that 16-bit and float images keep their precision (a 16-bit value v is v * 255 / 65535).
// Row 0 is the top row of the file; mesh coordinates put y up (see pixel_center).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace amesh::image {

using Rgba = std::array<float, 4>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width * height * 4, row-major from the top row
  std::string source;       // file name or description, for messages
  int source_channels = 4;  // channels in the file (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA)
  int source_bits = 8;      // bits per channel in the file (8, 16, 32 for float)

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  const float* pixel(int x, int row) const {
    return rgba.data() + (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
  Rgba at(int x, int row) const {
    const float* p = pixel(x, row);
    return {p[0], p[1], p[2], p[3]};
  }
};

// Mesh coordinates of the centre of pixel (x, row): (x + 0.5, height - row - 0.5).
inline std::array<double, 2> pixel_center(const Image& image, int x, int row) {
  return {x + 0.5, image.height - row - 0.5};
}

// An image of the given size filled with one colour.
Image make_image(int width, int height, Rgba fill = {0, 0, 0, 255});

// Sets pixel (x, row).
void set_pixel(Image& image, int x, int row, Rgba colour);

// A generated test picture (the shipped sample resources/samples/shapes.png): on a transparent
// background a disc with a thick dark outline, a square with a colour gradient, a triangle and a
// thin line, antialiased. Deterministic.
Image sample_picture(int width = 320, int height = 240);

// The colour at mesh position (px, py), bilinearly interpolated between pixel centres and clamped
// to the image.
Rgba sample(const Image& image, double px, double py);

}  // namespace amesh::image
