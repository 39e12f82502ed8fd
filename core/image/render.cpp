#include "core/image/render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/image/raster.h"
#include "core/quality.h"

namespace amesh::image {

Rgba region_palette(std::size_t k) {
  static const Rgba palette[kRegionPaletteSize] = {
      {31, 119, 180, 255}, {255, 127, 14, 255},  {44, 160, 44, 255},   {214, 39, 40, 255},  {148, 103, 189, 255},
      {140, 86, 75, 255},  {227, 119, 194, 255}, {127, 127, 127, 255}, {188, 189, 34, 255}, {23, 190, 207, 255}};
  return palette[k % kRegionPaletteSize];
}

std::map<Index, Rgba> region_colours(const Mesh& mesh) {
  std::map<Index, Rgba> out;
  for (const Index r : mesh.regions) out.emplace(r, Rgba{});
  std::size_t k = 0;
  for (auto& [region, colour] : out) colour = region_palette(k++);
  return out;
}

namespace {

Rgba quality_colour(double q) {
  const double t = std::clamp(std::isfinite(q) ? q : 0.0, 0.0, 1.0);
  // red -> yellow -> green
  const double r = t < 0.5 ? 1.0 : 2.0 * (1.0 - t);
  const double g = t < 0.5 ? 2.0 * t : 1.0;
  return {static_cast<float>(215 * r + 30), static_cast<float>(190 * g + 30), 50.0f, 255.0f};
}

void blend(Image& img, int x, int row, const Rgba& c, double coverage) {
  if (x < 0 || row < 0 || x >= img.width || row >= img.height) return;
  float* p = img.rgba.data() +
             (static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4;
  const double a = std::clamp(coverage * c[3] / 255.0, 0.0, 1.0);
  for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(p[k] * (1 - a) + c[static_cast<std::size_t>(k)] * a);
}

// An antialiased line (Xiaolin Wu) in raster space.
void draw_line(Image& img, RasterPoint a, RasterPoint b, const Rgba& c) {
  double x0 = a.x - 0.5, y0 = a.y - 0.5, x1 = b.x - 0.5, y1 = b.y - 0.5;
  const bool steep = std::fabs(y1 - y0) > std::fabs(x1 - x0);
  if (steep) {
    std::swap(x0, y0);
    std::swap(x1, y1);
  }
  if (x0 > x1) {
    std::swap(x0, x1);
    std::swap(y0, y1);
  }
  const double dx = x1 - x0;
  const double gradient = dx > 0 ? (y1 - y0) / dx : 0.0;
  const int xs = static_cast<int>(std::round(x0)), xe = static_cast<int>(std::round(x1));
  for (int x = xs; x <= xe; ++x) {
    const double y = y0 + gradient * (x - x0);
    const int yi = static_cast<int>(std::floor(y));
    const double f = y - yi;
    if (steep) {
      blend(img, yi, x, c, 1 - f);
      blend(img, yi + 1, x, c, f);
    } else {
      blend(img, x, yi, c, 1 - f);
      blend(img, x, yi + 1, c, f);
    }
  }
}

}  // namespace

Colouring parse_colouring(std::string_view name) {
  if (name == "auto") return Colouring::Auto;
  if (name == "color" || name == "colour") return Colouring::Colour;
  if (name == "region") return Colouring::Region;
  if (name == "quality") return Colouring::Quality;
  if (name == "solid") return Colouring::Solid;
  throw InvalidArgumentError("unknown colouring '" + std::string(name) +
                             "' (expected auto, color, region, quality or solid)");
}

std::string_view colouring_name(Colouring c) {
  switch (c) {
    case Colouring::Auto:
      return "auto";
    case Colouring::Colour:
      return "color";
    case Colouring::Region:
      return "region";
    case Colouring::Quality:
      return "quality";
    case Colouring::Solid:
      return "solid";
  }
  return "auto";
}

namespace {

// The colouring asked for, auto resolved (the mesh's colours, else its regions, else quality),
// refused when the mesh has nothing to draw by it.
Colouring resolve_colouring(const Mesh& mesh, Colouring colouring, const Attribute* vcol, const Attribute* ccol) {
  if (colouring == Colouring::Auto) {
    colouring = (vcol || ccol) ? Colouring::Colour : mesh.has_regions() ? Colouring::Region : Colouring::Quality;
  }
  if (colouring == Colouring::Colour && !vcol && !ccol)
    throw InvalidArgumentError("render: the mesh has no 'color' attribute to draw", Remedy::ColourByQuality);
  if (colouring == Colouring::Region && !mesh.has_regions())
    throw InvalidArgumentError("render: the mesh has no regions");
  return colouring;
}

// Every edge of the triangles once, so that shared edges are not blended twice.
template <class Raster>
void draw_edges(const Mesh& mesh, Image& img, const Raster& raster, const Rgba& colour) {
  std::vector<std::pair<Index, Index>> edges;
  edges.reserve(3 * mesh.cell_count());
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const Index* v = mesh.cells.data() + 3 * c;
    for (int e = 0; e < 3; ++e) edges.emplace_back(std::min(v[e], v[(e + 1) % 3]), std::max(v[e], v[(e + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) draw_line(img, raster(a), raster(b), colour);
}

}  // namespace

Image render_mesh(const Mesh& mesh, const RenderOptions& options) {
  if (mesh.dimension != 2 || mesh.cell_dimension != 2)
    throw InvalidArgumentError("render draws 2D triangle meshes; this mesh has " +
                               std::string(cell_kind_plural(mesh.cell_dimension)) + " in R^" +
                               std::to_string(mesh.dimension));
  if (mesh.cell_count() == 0) throw InvalidArgumentError("render: the mesh has no triangles");
  if (options.size < 16 || options.size > 16384) throw InvalidArgumentError("render size must lie in 16..16384 pixels");
  validate(mesh);
  const Attribute* vcol = mesh.find_vertex_attribute("color");
  const Attribute* ccol = mesh.find_cell_attribute("color");
  if (vcol && vcol->components < 3) vcol = nullptr;
  if (ccol && ccol->components < 3) ccol = nullptr;
  const Colouring colouring = resolve_colouring(mesh, options.colouring, vcol, ccol);

  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    xmin = std::min(xmin, mesh.points[2 * v]);
    xmax = std::max(xmax, mesh.points[2 * v]);
    ymin = std::min(ymin, mesh.points[2 * v + 1]);
    ymax = std::max(ymax, mesh.points[2 * v + 1]);
  }
  const double extent = std::max(xmax - xmin, ymax - ymin);
  if (!(extent > 0)) throw InvalidArgumentError("render: the mesh has no extent");
  const double scale = options.size / extent;
  const int width = std::max(1, static_cast<int>(std::ceil((xmax - xmin) * scale - 1e-9)));
  const int height = std::max(1, static_cast<int>(std::ceil((ymax - ymin) * scale - 1e-9)));
  Image img = make_image(width, height, options.background);
  img.source = "rendering";
  auto raster = [&](Index v) {
    return RasterPoint{(mesh.points[2 * static_cast<std::size_t>(v)] - xmin) * scale,
                       (ymax - mesh.points[2 * static_cast<std::size_t>(v) + 1]) * scale};
  };
  std::vector<double> quality;
  if (colouring == Colouring::Quality) quality = cell_quality(mesh, QualityMeasure::Shape);
  // In the image's colours, triangles over ignored pixels stay background (their edges are drawn).
  const Attribute* ignored = colouring == Colouring::Colour ? mesh.find_cell_attribute(kIgnoredAttribute) : nullptr;
  if (ignored && (ignored->components != 1 || ignored->values.size() != mesh.cell_count())) ignored = nullptr;
  const std::map<Index, Rgba> regions = colouring == Colouring::Region ? region_colours(mesh) : std::map<Index, Rgba>{};
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (ignored && ignored->values[c] != 0) continue;
    const Index* v = mesh.cells.data() + 3 * c;
    Rgba flat{200, 200, 200, 255};
    const bool smooth = colouring == Colouring::Colour && vcol;
    if (colouring == Colouring::Colour && !vcol) {
      for (int k = 0; k < ccol->components && k < 4; ++k)
        flat[static_cast<std::size_t>(k)] = static_cast<float>(
            ccol->values[static_cast<std::size_t>(ccol->components) * c + static_cast<std::size_t>(k)]);
    } else if (colouring == Colouring::Region) {
      flat = regions.at(mesh.regions[c]);
    } else if (colouring == Colouring::Quality) {
      flat = quality_colour(quality[c]);
    }
    const double* c0 =
        smooth ? vcol->values.data() + static_cast<std::size_t>(vcol->components) * static_cast<std::size_t>(v[0])
               : nullptr;
    const double* c1 =
        smooth ? vcol->values.data() + static_cast<std::size_t>(vcol->components) * static_cast<std::size_t>(v[1])
               : nullptr;
    const double* c2 =
        smooth ? vcol->values.data() + static_cast<std::size_t>(vcol->components) * static_cast<std::size_t>(v[2])
               : nullptr;
    rasterize_triangle(
        raster(v[0]), raster(v[1]), raster(v[2]), width, height, [&](int x, int row, double l0, double l1, double l2) {
          float* p =
              img.rgba.data() +
              (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
          // Colours with alpha are composited over the background (transparent areas stay background).
          const double alpha = smooth && vcol->components >= 4
                                   ? std::clamp((l0 * c0[3] + l1 * c1[3] + l2 * c2[3]) / 255.0, 0.0, 1.0)
                                   : flat[3] / 255.0;
          for (int k = 0; k < 3; ++k) {
            const double colour = smooth ? l0 * c0[k] + l1 * c1[k] + l2 * c2[k] : flat[static_cast<std::size_t>(k)];
            p[k] = static_cast<float>(colour * alpha + options.background[static_cast<std::size_t>(k)] * (1.0 - alpha));
          }
          p[3] = 255.0f;
        });
  }
  if (options.edges) draw_edges(mesh, img, raster, options.edge_colour);
  return img;
}

}  // namespace amesh::image
