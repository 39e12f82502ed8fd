// Image meshing: an image from a file or a numpy array, meshed by threshold or error strategy.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/image/image.h"
#include "core/image/image_mesher.h"
#include "core/image/image_report.h"
#include "core/io/image_io.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

py::dict image_report_dict(const image::ImageMeshReport& r) { return py::dict(to_python(image::report_node(r))); }

image::Image image_from_array(const py::array& array) {
  if (array.ndim() != 2 && array.ndim() != 3)
    throw InvalidArgumentError("image: expected an array of shape (height, width) or (height, width, channels)");
  const int channels = array.ndim() == 3 ? static_cast<int>(array.shape(2)) : 1;
  if (channels < 1 || channels > 4)
    throw InvalidArgumentError("image: 1 to 4 channels (grey, grey+alpha, RGB, RGBA), got " + std::to_string(channels));
  double scale = 1.0;  // to the 0..255 scale of image::Image
  int bits = 8;
  if (py::isinstance<py::array_t<std::uint8_t>>(array)) {
    scale = 1.0;
  } else if (py::isinstance<py::array_t<std::uint16_t>>(array)) {
    scale = 255.0 / 65535.0;
    bits = 16;
  } else if (py::isinstance<py::array_t<float>>(array) || py::isinstance<py::array_t<double>>(array)) {
    scale = 255.0;  // floats in 0..1
    bits = 32;
  } else {
    throw InvalidArgumentError("image: dtype must be uint8, uint16 or float (0..1)");
  }
  if (array.shape(0) < 1 || array.shape(1) < 1) throw InvalidArgumentError("image: empty");
  if (static_cast<double>(array.shape(0)) * static_cast<double>(array.shape(1)) >
      static_cast<double>(image::kMaxPixels))
    throw InvalidArgumentError("image: " + std::to_string(array.shape(1)) + " x " + std::to_string(array.shape(0)) +
                               " pixels is more than the " + std::to_string(image::kMaxPixels / 1'000'000) +
                               " megapixels an image may have");
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  image::Image img;
  img.height = static_cast<int>(array.shape(0));
  img.width = static_cast<int>(array.shape(1));
  img.source = "array";
  img.source_channels = channels;
  img.source_bits = bits;
  // uint8 arrays go into the byte store (as 8-bit files do), the others into floats.
  auto fill = [&](auto* out_store) {
    using T = std::remove_reference_t<decltype(*out_store)>;
    const double* v = values.data();
    for (std::size_t p = 0; p < img.pixel_count(); ++p) {
      const double* px = v + p * static_cast<std::size_t>(channels);
      T* out = out_store + p * 4;
      for (int c = 0; c < channels; ++c) {
        if (!std::isfinite(px[c])) throw InvalidArgumentError("image: pixel " + std::to_string(p) + " is not finite");
      }
      const bool grey = channels <= 2;
      for (int c = 0; c < 3; ++c) out[c] = static_cast<T>((grey ? px[0] : px[c]) * scale);
      out[3] = channels == 2 || channels == 4 ? static_cast<T>(px[channels - 1] * scale) : static_cast<T>(255);
    }
  };
  if (bits == 8) {
    img.rgba8.resize(img.pixel_count() * 4);
    fill(img.rgba8.data());
  } else {
    img.rgba.resize(img.pixel_count() * 4);
    fill(img.rgba.data());
  }
  return img;
}

}  // namespace

void bind_image(py::module_& m) {
  m.def(
      "mesh_image",
      [](const py::object& source, double threshold, int thinning, const std::string& mode, double min_angle,
         double max_area, int classes, const std::vector<std::string>& ignore, bool ignore_transparent,
         bool auto_background, const std::string& engine, const std::string& strategy, std::size_t vertices,
         double psnr, const std::string& colours, bool flips) {
        image::Image img;
        if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
          const std::string path = py::str(py::module_::import("os").attr("fsdecode")(source));
          py::gil_scoped_release release;
          img = io::read_image(path);
        } else {
          img = image_from_array(source.cast<py::array>());
        }
        image::ImageMeshParams p;
        p.strategy = image::parse_strategy(strategy);
        if (p.strategy == image::Strategy::Error && (vertices > 0) == (psnr > 0))
          throw InvalidArgumentError("strategy 'error' needs exactly one of vertices=N and psnr=DB");
        if (p.strategy == image::Strategy::Threshold && (vertices > 0 || psnr > 0))
          throw InvalidArgumentError("vertices and psnr belong to strategy='error'");
        p.vertices = vertices;
        p.psnr_db = psnr;
        p.flips = flips;
        p.remesh.colours = image::parse_vertex_colours(colours);
        p.threshold_percent = threshold;
        p.thinning_iterations = thinning;
        p.remesh.mode = image::parse_fill_mode(mode);
        p.remesh.min_angle = min_angle;
        p.remesh.max_area = max_area;
        p.remesh.classes = classes;
        p.remesh.engine = engine;
        for (const std::string& layer : ignore) p.layers.ignore.push_back(image::parse_ignore_layer(layer));
        p.layers.ignore_transparent = ignore_transparent;
        p.layers.auto_background = auto_background;
        image::ImageMeshResult result;
        {
          py::gil_scoped_release release;
          result = image::mesh_image(img, p);
        }
        return std::make_pair(share(std::move(result.mesh)), image_report_dict(result.report));
      },
      py::arg("image"), py::arg("threshold") = 4.0, py::arg("thinning") = 0, py::arg("mode") = "fill",
      py::arg("min_angle") = 0.0, py::arg("max_area") = 0.0, py::arg("classes") = 0,
      py::arg("ignore") = std::vector<std::string>{}, py::arg("ignore_transparent") = true,
      py::arg("auto_background") = false, py::arg("engine") = "cgal2d", py::arg("strategy") = "threshold",
      py::arg("vertices") = 0, py::arg("psnr") = 0.0, py::arg("colours") = "auto", py::arg("flips") = true,
      R"(Meshes an image (a file path, or an array (h, w[, c]) of uint8, uint16 or floats in 0..1): the
thesis' threshold method (strategy="threshold", threshold, thinning) or error-driven greedy insertion
(strategy="error" with vertices=N, every vertex counted, or psnr=DB, the fewest vertices reaching it).
colours: "sampled", "fitted" (least squares) or "auto" (sampled for threshold, fitted for error).
flips: the error strategy's own triangulation with data-dependent edge flips (False: the engine's
Delaunay triangulation of the chosen pixels); under min_angle/max_area, the engine's quality mesh
with its vertices moved and edges flipped within the bounds (False: as the engine made it).
Returns (mesh, report) with the vertex and cell colours as point/cell data "color" and the report's
fidelity (psnr_db) computed with those colours.)");
}

}  // namespace amesh::python
