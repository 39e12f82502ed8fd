#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/image/raster.h"
#include "core/image/render.h"
#include "core/topology.h"

namespace amesh::image {

namespace {

struct Face {
  std::array<std::array<double, 3>, 3> p;  // world coordinates
  Rgba colour;
};

// The faces a layer shows, in world coordinates: every triangle of a surface or 2D mesh; for
// tetrahedra the boundary faces and the faces between marked and unmarked cells.
std::vector<Face> layer_faces(const SceneLayer& layer) {
  const Mesh& m = *layer.mesh;
  std::vector<Face> out;
  const auto d = static_cast<std::size_t>(m.dimension);
  auto world = [&](Index v) {
    const double* q = m.points.data() + static_cast<std::size_t>(v) * d;
    return layer.placement.apply({q[0], q[1], d == 3 ? q[2] : 0.0});
  };
  auto marked = [&](std::size_t c) { return layer.marked && c < layer.marked->size() && (*layer.marked)[c]; };
  if (m.cell_dimension == 2) {
    out.reserve(m.cell_count());
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      const Index* v = m.cells.data() + 3 * c;
      out.push_back({{world(v[0]), world(v[1]), world(v[2])}, marked(c) ? layer.mark_colour : layer.colour});
    }
  } else if (m.cell_dimension == 3) {
    const std::vector<Index> nb = cell_neighbours(m);
    const std::vector<Index> faces = boundary_faces(m);
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      for (std::size_t f = 0; f < 4; ++f) {
        const Index n = nb[4 * c + f];
        const bool show = n < 0 || (marked(c) && !marked(static_cast<std::size_t>(n)));
        if (!show) continue;
        const Index* v = faces.data() + (4 * c + f) * 3;
        out.push_back({{world(v[0]), world(v[1]), world(v[2])}, marked(c) ? layer.mark_colour : layer.colour});
      }
    }
  } else {
    throw InvalidArgumentError("render: " + std::string(cell_kind_plural(m.cell_dimension)) +
                               " cannot be drawn (triangles or tetrahedra needed)");
  }
  return out;
}

}  // namespace

Image render_scene(const std::vector<SceneLayer>& layers, const SceneOptions& options) {
  if (options.size < 16 || options.size > 16384) throw InvalidArgumentError("render size must lie in 16..16384 pixels");
  bool three_d = false;
  for (const SceneLayer& l : layers) {
    if (!l.mesh) throw InvalidArgumentError("render: a layer without a mesh");
    validate(*l.mesh);
    three_d |= l.mesh->dimension == 3;
  }
  // Camera: world -> (screen x, screen y, depth); 2D scenes are seen from above.
  const double az = options.azimuth * 3.14159265358979323846 / 180,
               el = options.elevation * 3.14159265358979323846 / 180;
  std::array<double, 3> right{1, 0, 0}, up{0, 1, 0}, towards{0, 0, 1};
  if (three_d) {
    towards = {std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};  // from the scene to the eye
    right = {std::cos(az), std::sin(az), 0};
    up = {towards[1] * right[2] - towards[2] * right[1], towards[2] * right[0] - towards[0] * right[2],
          towards[0] * right[1] - towards[1] * right[0]};
  }
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  std::vector<std::vector<Face>> faces;
  for (const SceneLayer& l : layers) faces.push_back(layer_faces(l));
  // The screen box of the frame (or of everything drawn).
  double sx0 = std::numeric_limits<double>::infinity(), sy0 = sx0, sx1 = -sx0, sy1 = -sx0;
  auto extend = [&](const std::array<double, 3>& w) {
    const double x = dot(w, right), y = dot(w, up);
    sx0 = std::min(sx0, x);
    sx1 = std::max(sx1, x);
    sy0 = std::min(sy0, y);
    sy1 = std::max(sy1, y);
  };
  const auto& fr = options.frame;
  if (fr[3] > fr[0] || fr[4] > fr[1] || fr[5] > fr[2]) {
    for (int corner = 0; corner < 8; ++corner)
      extend({fr[(corner & 1) ? 3 : 0], fr[(corner & 2) ? 4 : 1], fr[(corner & 4) ? 5 : 2]});
  } else {
    for (const auto& fs : faces)
      for (const Face& f : fs)
        for (const auto& p : f.p) extend(p);
  }
  const double extent = std::max(sx1 - sx0, sy1 - sy0);
  if (!(extent > 0) || !std::isfinite(extent))
    throw InvalidArgumentError("render: nothing to draw (the scene has no extent)");
  const double margin = 0.03 * extent;
  sx0 -= margin;
  sy0 -= margin;
  sx1 += margin;
  sy1 += margin;
  const double scale = options.size / std::max(sx1 - sx0, sy1 - sy0);
  const int width = std::max(1, static_cast<int>(std::ceil((sx1 - sx0) * scale)));
  const int height = std::max(1, static_cast<int>(std::ceil((sy1 - sy0) * scale)));
  Image img = make_image(width, height, options.background);
  img.source = "rendering";
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> depth(pixels, -std::numeric_limits<double>::infinity());
  const std::array<double, 3> light{towards[0] + 0.3 * right[0] + 0.4 * up[0],
                                    towards[1] + 0.3 * right[1] + 0.4 * up[1],
                                    towards[2] + 0.3 * right[2] + 0.4 * up[2]};
  const double light_len = std::sqrt(dot(light, light));
  // Draws the faces of one layer into (colour, depth) buffers.
  auto draw = [&](const std::vector<Face>& fs, std::vector<float>& rgba, std::vector<double>& z,
                  std::vector<std::size_t>* hit, bool shade_2d) {
    for (const Face& f : fs) {
      RasterPoint r[3];
      double zs[3];
      for (int k = 0; k < 3; ++k) {
        r[k] = {(dot(f.p[k], right) - sx0) * scale, (sy1 - dot(f.p[k], up)) * scale};
        zs[k] = dot(f.p[k], towards);
      }
      double shade = 1.0;
      if (three_d && !shade_2d) {
        const std::array<double, 3> u{f.p[1][0] - f.p[0][0], f.p[1][1] - f.p[0][1], f.p[1][2] - f.p[0][2]};
        const std::array<double, 3> v{f.p[2][0] - f.p[0][0], f.p[2][1] - f.p[0][1], f.p[2][2] - f.p[0][2]};
        const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const double len = std::sqrt(dot(n, n));
        const double c = len > 0 ? std::fabs(dot(n, light)) / (len * light_len) : 0.5;  // two-sided
        shade = 0.35 + 0.65 * c;
      }
      rasterize_triangle(r[0], r[1], r[2], width, height, [&](int x, int row, double l0, double l1, double l2) {
        const std::size_t i =
            static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
        const double zz = l0 * zs[0] + l1 * zs[1] + l2 * zs[2];
        if (zz < z[i]) return;
        z[i] = zz;
        for (int k = 0; k < 3; ++k)
          rgba[4 * i + static_cast<std::size_t>(k)] = static_cast<float>(f.colour[static_cast<std::size_t>(k)] * shade);
        if (hit) hit->push_back(i);
      });
    }
  };
  // Opaque layers first, into the image; 2D layers are drawn in order (later on top).
  for (std::size_t li = 0; li < layers.size(); ++li) {
    if (layers[li].opacity < 1.0) continue;
    if (!three_d) std::fill(depth.begin(), depth.end(), -std::numeric_limits<double>::infinity());
    draw(faces[li], img.rgba, depth, nullptr, false);
  }
  // Translucent layers: the nearest face of the layer, blended where it lies in front.
  for (std::size_t li = 0; li < layers.size(); ++li) {
    const double alpha = std::clamp(layers[li].opacity, 0.0, 1.0);
    if (alpha >= 1.0) continue;
    std::vector<float> rgba(4 * pixels, 0.0f);
    std::vector<double> z(pixels, -std::numeric_limits<double>::infinity());
    std::vector<std::size_t> hit;
    draw(faces[li], rgba, z, &hit, false);
    std::sort(hit.begin(), hit.end());
    hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
    for (std::size_t i : hit) {
      if (three_d && z[i] < depth[i]) continue;  // behind an opaque surface
      for (std::size_t k = 0; k < 3; ++k)
        img.rgba[4 * i + k] = static_cast<float>(img.rgba[4 * i + k] * (1 - alpha) + rgba[4 * i + k] * alpha);
    }
  }
  return img;
}

}  // namespace amesh::image
