// A software rendering of a 2D triangle mesh into an image (amesh render, the README's pictures):
// triangles filled by a colouring, optionally with their edges drawn. No OpenGL needed.
#pragma once

#include <cstddef>
#include <string_view>

#include "core/image/image.h"
#include "core/mesh.h"

namespace amesh::image {

enum class Colouring {
  Auto,     // vertex colours if the mesh has them, else cell colours, else regions, else quality
  Colour,   // the vertex attribute "color" interpolated (or the cell attribute "color")
  Region,   // one colour per region id
  Quality,  // shape quality on a red (0) .. green (1) ramp
  Solid,    // light grey
};
Colouring parse_colouring(std::string_view name);  // auto, color, region, quality, solid
std::string_view colouring_name(Colouring c);

struct RenderOptions {
  int size = 1024;           // pixels along the longer side of the mesh's bounding box
  bool edges = false;        // draw the triangle edges
  Colouring colouring = Colouring::Auto;
  Rgba background{255, 255, 255, 255};
  Rgba edge_colour{20, 20, 20, 150};
};

// The qualitative palette for regions (the studio's region colouring uses it too): colour k,
// repeating after kRegionPaletteSize.
constexpr std::size_t kRegionPaletteSize = 10;
Rgba region_palette(std::size_t k);

// Renders triangles in R^2 (throws InvalidArgumentError for other meshes or a missing attribute).
Image render_mesh(const Mesh& mesh, const RenderOptions& options = {});

}  // namespace amesh::image
