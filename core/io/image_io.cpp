#include "core/io/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>

#include "core/errors.h"
#include "core/io/text_reader.h"
#include "core/io/image_plugin.h"
#include "core/io/plugin_loader.h"
#include "core/io/mesh_io.h"

namespace amesh::io {
namespace {

struct Loaded {
  const plugin::ImagePluginApi* api = nullptr;
  std::string why;  // what was tried, when it failed
};

const Loaded& loaded() {
  static const Loaded result = [] {
    Loaded r;
    using Entry = const plugin::ImagePluginApi* (*)();
    auto matching = [](void* entry) {
      const plugin::ImagePluginApi* api = reinterpret_cast<Entry>(entry)();
      return api && api->version == plugin::kImagePluginVersion && api->image_size == sizeof(image::Image);
    };
    if (void* entry = open_plugin("libamesh_oiio.so", "amesh_image_plugin", matching, r.why))
      r.api = reinterpret_cast<Entry>(entry)();
    return r;
  }();
  return result;
}

const plugin::ImagePluginApi& api(const std::string& path) {
  const Loaded& l = loaded();
  if (!l.api)
    throw FileError(
        path +
        ": image support is not available: the OpenImageIO plugin libamesh_oiio.so was not found or not loaded:" +
        l.why);
  return *l.api;
}

void check(plugin::Status status, const std::string& path, const std::string& error) {
  if (status == plugin::Status::Ok) return;
  if (status == plugin::Status::ParseError) throw ParseError(path, 0, -1, error);
  throw FileError(path + ": " + error);
}

}  // namespace

image::Image read_image(const std::string& path) {
  require_regular_file(path, "an image");
  const auto& oiio = api(path);
  image::Image img;
  std::string error;
  check(oiio.read(path, img, error), path, error);
  return img;
}

image::Image read_image_page(const std::string& path, int page, int& pages) {
  require_regular_file(path, "an image");
  const auto& oiio = api(path);
  image::Image img;
  std::string error;
  check(oiio.read_page(path, page, img, pages, error), path, error);
  return img;
}

int image_page_count(const std::string& path) {
  require_regular_file(path, "an image");
  const auto& oiio = api(path);
  image::Image img;
  std::string error;
  int pages = 0;
  check(oiio.read_page(path, -1, img, pages, error), path, error);
  return pages;
}

namespace {

// An image write through the plugin, atomically: `encode` fills the bytes (written here, every
// write checked) or, for a format that cannot encode to memory, writes the temporary itself.
template <typename Encode>
void write_encoded(const std::string& path, Encode&& encode) {
  write_atomically(path, [&](const std::string& temporary) {
    std::string error;
    std::vector<unsigned char> encoded;
    check(encode(temporary, encoded, error), path, error);
    if (!encoded.empty())
      write_checked(temporary, {reinterpret_cast<const char*>(encoded.data()), encoded.size()}, path);
  });
}

void write_pixels(const std::string& path, int width, int height, int channels, int bits, const void* data,
                  std::size_t size) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 ||
      size != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw InvalidArgumentError(path + ": image size and pixel data disagree");
  }
  const auto& oiio = api(path);
  write_encoded(path, [&](const std::string& temporary, std::vector<unsigned char>& encoded, std::string& error) {
    return oiio.write(temporary, width, height, channels, bits, data, encoded, error);
  });
}

}  // namespace

void write_image(const std::string& path, int width, int height, int channels,
                 const std::vector<std::uint8_t>& pixels) {
  write_pixels(path, width, height, channels, 8, pixels.data(), pixels.size());
}

void write_image(const std::string& path, int width, int height, int channels,
                 const std::vector<std::uint16_t>& pixels) {
  write_pixels(path, width, height, channels, 16, pixels.data(), pixels.size());
}

void write_image(const std::string& path, const image::Image& image) {
  if (image.eight_bit()) return write_image(path, image.width, image.height, 4, image.rgba8);
  std::vector<std::uint8_t> bytes(image.rgba.size());
  for (std::size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<std::uint8_t>(std::lround(std::clamp(image.rgba[i], 0.0f, 255.0f)));
  write_image(path, image.width, image.height, 4, bytes);
}

void write_animation(const std::string& path, const std::vector<image::Image>& frames, double fps) {
  if (frames.empty()) throw FileError(path + ": an animation needs at least one frame");
  for (const auto& f : frames)
    if (f.width != frames[0].width || f.height != frames[0].height)
      throw FileError(path + ": the frames of an animation must have one size");
  const auto& oiio = api(path);
  write_encoded(path, [&](const std::string& temporary, std::vector<unsigned char>& encoded, std::string& error) {
    return oiio.write_animation(temporary, frames, fps, encoded, error);
  });
}

std::vector<std::string> image_extensions() {
  const Loaded& l = loaded();
  return l.api ? l.api->extensions() : std::vector<std::string>{};
}

std::string image_library_version() {
  const Loaded& l = loaded();
  return l.api ? std::string(l.api->library_version()) : std::string("(not loaded)");
}

}  // namespace amesh::io
