// Software rendering of mesh layers (render.h): flat-shaded faces with a depth buffer, opaque layers
// first and translucent ones blended over them.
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

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// World -> (screen x, screen y, depth); 2D scenes are seen from above.
struct Camera {
  std::array<double, 3> right{1, 0, 0}, up{0, 1, 0}, towards{0, 0, 1};  // towards: from the scene to the eye
  bool three_d = false;
};

Camera camera_for(const SceneOptions& options, bool three_d) {
  Camera c;
  c.three_d = three_d;
  if (!three_d) return c;
  const double az = options.azimuth * 3.14159265358979323846 / 180,
               el = options.elevation * 3.14159265358979323846 / 180;
  c.towards = {std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};
  c.right = {std::cos(az), std::sin(az), 0};
  c.up = {c.towards[1] * c.right[2] - c.towards[2] * c.right[1], c.towards[2] * c.right[0] - c.towards[0] * c.right[2],
          c.towards[0] * c.right[1] - c.towards[1] * c.right[0]};
  return c;
}

// The screen box of the frame (or of everything drawn), with a margin of 3 %.
struct ScreenBox {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
};

ScreenBox screen_box(const Camera& cam, const SceneOptions& options, const std::vector<std::vector<Face>>& faces) {
  ScreenBox b;
  auto extend = [&](const std::array<double, 3>& w) {
    const double x = dot(w, cam.right), y = dot(w, cam.up);
    b.x0 = std::min(b.x0, x);
    b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y);
    b.y1 = std::max(b.y1, y);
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
  const double extent = std::max(b.x1 - b.x0, b.y1 - b.y0);
  if (!(extent > 0) || !std::isfinite(extent))
    throw InvalidArgumentError("render: nothing to draw (the scene has no extent)");
  const double margin = 0.03 * extent;
  b.x0 -= margin;
  b.y0 -= margin;
  b.x1 += margin;
  b.y1 += margin;
  return b;
}

// Draws faces into (colour, depth) buffers of width x height pixels, flat-shaded in 3D by a light
// from over the viewer's shoulder.
class Painter {
 public:
  Painter(const Camera& cam, const ScreenBox& box, double scale, int width, int height)
      : cam_(cam),
        box_(box),
        scale_(scale),
        width_(width),
        height_(height),
        light_{cam.towards[0] + 0.3 * cam.right[0] + 0.4 * cam.up[0],
               cam.towards[1] + 0.3 * cam.right[1] + 0.4 * cam.up[1],
               cam.towards[2] + 0.3 * cam.right[2] + 0.4 * cam.up[2]},
        light_len_(std::sqrt(dot(light_, light_))) {}

  // The pixels drawn go to `hit` when given.
  void draw(const std::vector<Face>& fs, std::vector<float>& rgba, std::vector<double>& z,
            std::vector<std::size_t>* hit) const {
    for (const Face& f : fs) {
      RasterPoint r[3];
      double zs[3];
      for (int k = 0; k < 3; ++k) {
        r[k] = {(dot(f.p[k], cam_.right) - box_.x0) * scale_, (box_.y1 - dot(f.p[k], cam_.up)) * scale_};
        zs[k] = dot(f.p[k], cam_.towards);
      }
      const double shade = shade_of(f);
      rasterize_triangle(r[0], r[1], r[2], width_, height_, [&](int x, int row, double l0, double l1, double l2) {
        const std::size_t i =
            static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
        const double zz = l0 * zs[0] + l1 * zs[1] + l2 * zs[2];
        if (zz < z[i]) return;
        z[i] = zz;
        for (int k = 0; k < 3; ++k)
          rgba[4 * i + static_cast<std::size_t>(k)] = static_cast<float>(f.colour[static_cast<std::size_t>(k)] * shade);
        if (hit) hit->push_back(i);
      });
    }
  }

 private:
  // Two-sided: 0.35 + 0.65 |cos| of the face's normal to the light (1 in 2D).
  double shade_of(const Face& f) const {
    if (!cam_.three_d) return 1.0;
    const std::array<double, 3> u{f.p[1][0] - f.p[0][0], f.p[1][1] - f.p[0][1], f.p[1][2] - f.p[0][2]};
    const std::array<double, 3> v{f.p[2][0] - f.p[0][0], f.p[2][1] - f.p[0][1], f.p[2][2] - f.p[0][2]};
    const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(dot(n, n));
    const double c = len > 0 ? std::fabs(dot(n, light_)) / (len * light_len_) : 0.5;
    return 0.35 + 0.65 * c;
  }

  const Camera& cam_;
  const ScreenBox& box_;
  double scale_;
  int width_, height_;
  std::array<double, 3> light_;
  double light_len_;
};

}  // namespace

Image render_scene(const std::vector<SceneLayer>& layers, const SceneOptions& options) {
  if (options.size < 16 || options.size > 16384) throw InvalidArgumentError("render size must lie in 16..16384 pixels");
  bool three_d = false;
  for (const SceneLayer& l : layers) {
    if (!l.mesh) throw InvalidArgumentError("render: a layer without a mesh");
    validate(*l.mesh);
    three_d |= l.mesh->dimension == 3;
  }
  const Camera cam = camera_for(options, three_d);
  std::vector<std::vector<Face>> faces;
  for (const SceneLayer& l : layers) faces.push_back(layer_faces(l));
  const ScreenBox box = screen_box(cam, options, faces);
  const double scale = options.size / std::max(box.x1 - box.x0, box.y1 - box.y0);
  const int width = std::max(1, static_cast<int>(std::ceil((box.x1 - box.x0) * scale)));
  const int height = std::max(1, static_cast<int>(std::ceil((box.y1 - box.y0) * scale)));
  Image img = make_image(width, height, options.background);
  img.source = "rendering";
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> depth(pixels, -std::numeric_limits<double>::infinity());
  const Painter painter(cam, box, scale, width, height);
  // Opaque layers first, into the image; 2D layers are drawn in order (later on top).
  for (std::size_t li = 0; li < layers.size(); ++li) {
    if (layers[li].opacity < 1.0) continue;
    if (!three_d) std::fill(depth.begin(), depth.end(), -std::numeric_limits<double>::infinity());
    painter.draw(faces[li], img.rgba, depth, nullptr);
  }
  // Translucent layers: the nearest face of the layer, blended where it lies in front.
  for (std::size_t li = 0; li < layers.size(); ++li) {
    const double alpha = std::clamp(layers[li].opacity, 0.0, 1.0);
    if (alpha >= 1.0) continue;
    std::vector<float> rgba(4 * pixels, 0.0f);
    std::vector<double> z(pixels, -std::numeric_limits<double>::infinity());
    std::vector<std::size_t> hit;
    painter.draw(faces[li], rgba, z, &hit);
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
