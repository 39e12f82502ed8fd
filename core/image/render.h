// A software rendering of a 2D triangle mesh into an image (amesh render, the README's pictures):
// triangles filled by a colouring, optionally with their edges drawn. No OpenGL needed.
#pragma once

#include <map>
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
  int size = 1024;     // pixels along the longer side of the mesh's bounding box
  bool edges = false;  // draw the triangle edges
  Colouring colouring = Colouring::Auto;
  Rgba background{255, 255, 255, 255};
  Rgba edge_colour{20, 20, 20, 150};
};

// The qualitative palette for regions (the studio's region colouring uses it too): colour k,
// repeating after kRegionPaletteSize.
constexpr std::size_t kRegionPaletteSize = 10;
Rgba region_palette(std::size_t k);
// The colour of each region id of `mesh`: the k-th smallest id present gets region_palette(k)
// (regions 10 and 20 differ; the studio's legend and `amesh render` agree).
std::map<Index, Rgba> region_colours(const Mesh& mesh);

// Renders triangles in R^2 (throws InvalidArgumentError for other meshes or a missing attribute).
Image render_mesh(const Mesh& mesh, const RenderOptions& options = {});

}  // namespace amesh::image

#include <array>
#include <vector>

#include "core/transform.h"

namespace amesh::image {

// A software view of several meshes at once (the frames of `amesh collide`, `amesh render` of a
// 3D mesh): 2D triangle meshes from above, 3D meshes as their boundary faces seen along a fixed
// oblique direction, flat shaded, with a depth buffer. A layer may be translucent (drawn over the
// opaque ones where it lies in front of them) and may mark cells: a marked cell is drawn in the
// mark colour and, in 3D, the faces between marked and unmarked cells are drawn too, so that
// marked cells inside the mesh show through a translucent layer in front of them.
struct SceneLayer {
  const Mesh* mesh = nullptr;
  Transform placement;  // own coordinates -> the view's world
  Rgba colour{200, 200, 200, 255};
  double opacity = 1.0;                               // below 1: translucent
  const std::vector<std::uint8_t>* marked = nullptr;  // per cell, optional
  Rgba mark_colour{220, 30, 30, 255};
};

struct SceneOptions {
  int size = 800;  // pixels along the longer side of the framed box
  Rgba background{255, 255, 255, 255};
  // The world box to frame {xmin, ymin, zmin, xmax, ymax, zmax}; all zeros: the layers' boxes.
  std::array<double, 6> frame{0, 0, 0, 0, 0, 0};
  double azimuth = 35, elevation = 25;  // viewing direction of 3D scenes, degrees
};

Image render_scene(const std::vector<SceneLayer>& layers, const SceneOptions& options = {});

}  // namespace amesh::image
