// libFuzzer target for the image-meshing pipeline on small decoded images (no file format in
// between): the first bytes choose the size (1..48 x 1..48) and the parameters (threshold,
// thinning, fill or holes, a minimum angle, colour classes, transparency and background layers,
// the strategy: threshold or error-driven with a budget or a PSNR target), the rest are the RGBA
// bytes (repeated when short). Errors of the project's own kinds are the
// expected answer (an image without area to mesh, ...); a crash, a sanitizer report, another
// exception or a mesh that fails validation is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/errors.h"
#include "core/image/image_mesher.h"
#include "core/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  amesh::image::Image image;
  image.width = 1 + data[0] % 48;
  image.height = 1 + data[1] % 48;
  image.source = "fuzz";
  amesh::image::ImageMeshParams params;
  params.threshold_percent = data[2] % 101;
  params.thinning_iterations = data[3] % 4;
  params.remesh.mode = (data[4] & 1) ? amesh::image::FillMode::Holes : amesh::image::FillMode::Fill;
  params.remesh.min_angle = (data[4] & 2) ? 20.0 : 0.0;
  params.remesh.classes = (data[4] & 4) ? 1 + data[5] % 4 : 0;
  params.layers.ignore_transparent = (data[4] & 8) != 0;
  params.layers.auto_background = (data[4] & 16) != 0;
  // Bit 6: the error-driven strategy, with a vertex budget (data[6] + 1) or a PSNR target (data[6] % 60 + 5 dB),
  // and bit 7 of data[5] the vertex colours (sampled or fitted).
  if (data[4] & 64) {
    params.strategy = amesh::image::Strategy::Error;
    if (data[4] & 128) {
      params.psnr_db = data[6] % 60 + 5;
    } else {
      params.vertices = std::size_t{data[6]} + 1;
    }
    params.remesh.colours =
        (data[5] & 128) ? amesh::image::VertexColours::Sampled : amesh::image::VertexColours::Fitted;
  }
  const std::uint8_t* pixels = data + 8;
  const std::size_t available = size - 8;
  // Either store: bytes (as 8-bit files decode) or floats.
  if (data[4] & 32) {
    image.rgba8.resize(image.pixel_count() * 4);
    for (std::size_t i = 0; i < image.rgba8.size(); ++i) image.rgba8[i] = available ? pixels[i % available] : 0;
  } else {
    image.rgba.resize(image.pixel_count() * 4);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = available ? pixels[i % available] : 0.0f;
  }
  try {
    const amesh::image::ImageMeshResult r = amesh::image::mesh_image(image, params);
    amesh::validate(r.mesh);  // a returned mesh is a valid one
  } catch (const amesh::Error&) {
    // the expected answer to an image that cannot be meshed
  }
  return 0;
}
