#include "core/io/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "core/io/mesh_io.h"

namespace amesh::io {
namespace {

std::string last_oiio_error() {
  std::string message = OIIO::geterror();
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message.empty() ? "unknown decoder error" : message;
}

}  // namespace

image::Image read_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw FileError(path + ": is a directory, not an image");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(path, &config);
  if (!input) throw ParseError(path, 0, -1, "not a readable image: " + last_oiio_error());
  const OIIO::ImageSpec& spec = input->spec();
  const int width = spec.width, height = spec.height, channels = spec.nchannels;
  if (width <= 0 || height <= 0) throw ParseError(path, 0, -1, "the image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels: nothing to mesh");
  if (channels <= 0) throw ParseError(path, 0, -1, "the image has no channels");
  if (static_cast<double>(width) * height > 1.0e9) throw ParseError(path, 0, -1, "the image is larger than a gigapixel");
  image::Image img;
  img.width = width;
  img.height = height;
  img.source = path;
  img.source_channels = channels;
  img.source_bits = static_cast<int>(spec.format.size() * 8);
  const std::size_t n = img.pixel_count();
  std::vector<float> raw(n * static_cast<std::size_t>(channels));
  if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, raw.data())) {
    std::string why = input->geterror();
    if (why.empty()) why = last_oiio_error();
    throw ParseError(path, 0, -1, "cannot decode the pixels: " + why);
  }
  input->close();
  // Channel layout: grey, grey + alpha, RGB, RGBA (further channels ignored). The alpha channel
  // is the one the file names alpha, else the 2nd (of 2) or the 4th.
  int alpha = spec.alpha_channel;
  if (alpha >= channels) alpha = -1;
  if (alpha < 0 && (channels == 2 || channels >= 4)) alpha = channels == 2 ? 1 : 3;
  const int colour_channels = channels >= 3 ? 3 : 1;
  img.rgba.resize(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = raw.data() + i * static_cast<std::size_t>(channels);
    float* q = img.rgba.data() + 4 * i;
    for (int c = 0; c < 3; ++c) q[c] = 255.0f * p[colour_channels == 3 ? c : 0];
    q[3] = alpha >= 0 ? 255.0f * p[alpha] : 255.0f;
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(q[c])) q[c] = 0.0f;
      q[c] = std::clamp(q[c], 0.0f, 255.0f);
    }
  }
  return img;
}

namespace {

void write_pixels_now(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type, const void* data, std::size_t size);

void write_pixels(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type, const void* data, std::size_t size) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 ||
      size != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw InvalidArgumentError(path + ": image size and pixel data disagree");
  }
  write_atomically(path, [&](const std::string& temporary) { write_pixels_now(temporary, width, height, channels, type, data, size); });
}

void write_pixels_now(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type, const void* data, std::size_t size) {
  (void)size;
  auto output = OIIO::ImageOutput::create(path);
  if (!output) throw FileError(path + ": no image writer for this extension: " + last_oiio_error());
  OIIO::ImageSpec spec(width, height, channels, type);
  if (channels == 4) spec.alpha_channel = 3;
  if (!output->open(path, spec)) throw FileError(path + ": cannot write: " + output->geterror());
  if (!output->write_image(type, data)) throw FileError(path + ": cannot write: " + output->geterror());
  if (!output->close()) throw FileError(path + ": cannot write: " + output->geterror());
}

}  // namespace

void write_image(const std::string& path, int width, int height, int channels, const std::vector<std::uint8_t>& pixels) {
  write_pixels(path, width, height, channels, OIIO::TypeDesc::UINT8, pixels.data(), pixels.size());
}

void write_image(const std::string& path, int width, int height, int channels, const std::vector<std::uint16_t>& pixels) {
  write_pixels(path, width, height, channels, OIIO::TypeDesc::UINT16, pixels.data(), pixels.size());
}

void write_image(const std::string& path, const image::Image& image) {
  std::vector<std::uint8_t> bytes(image.rgba.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(std::lround(std::clamp(image.rgba[i], 0.0f, 255.0f)));
  write_image(path, image.width, image.height, 4, bytes);
}

static void write_animation_now(const std::string& path, const std::vector<image::Image>& frames, double fps);

void write_animation(const std::string& path, const std::vector<image::Image>& frames, double fps) {
  write_atomically(path, [&](const std::string& temporary) { write_animation_now(temporary, frames, fps); });
}

static void write_animation_now(const std::string& path, const std::vector<image::Image>& frames, double fps) {
  if (frames.empty()) throw FileError(path + ": an animation needs at least one frame");
  const int w = frames[0].width, h = frames[0].height;
  for (const auto& f : frames)
    if (f.width != w || f.height != h) throw FileError(path + ": the frames of an animation must have one size");
  auto output = OIIO::ImageOutput::create(path);
  if (!output) throw FileError(path + ": no image writer for this extension: " + last_oiio_error());
  if (frames.size() > 1 && !output->supports("multiimage")) throw FileError(path + ": this format cannot hold an animation (use .gif)");
  std::vector<OIIO::ImageSpec> specs(frames.size(), OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8));
  const int rate = std::max(1, static_cast<int>(std::lround(fps)));
  for (auto& spec : specs) {
    spec.attribute("FramesPerSecond", OIIO::TypeRational, std::vector<int>{rate, 1}.data());
    spec.attribute("oiio:LoopCount", 0);
    spec.attribute("gif:LoopCount", 0);
  }
  if (!output->open(path, static_cast<int>(specs.size()), specs.data())) throw FileError(path + ": cannot write: " + output->geterror());
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i > 0 && !output->open(path, specs[i], OIIO::ImageOutput::AppendSubimage)) throw FileError(path + ": cannot write: " + output->geterror());
    const auto& f = frames[i];
    for (std::size_t p = 0; p < rgb.size() / 3; ++p)
      for (std::size_t k = 0; k < 3; ++k) rgb[3 * p + k] = static_cast<std::uint8_t>(std::lround(std::clamp(f.rgba[4 * p + k], 0.0f, 255.0f)));
    if (!output->write_image(OIIO::TypeDesc::UINT8, rgb.data())) throw FileError(path + ": cannot write: " + output->geterror());
  }
  if (!output->close()) throw FileError(path + ": cannot write: " + output->geterror());
}

std::vector<std::string> image_extensions() {
  std::vector<std::string> out;
  std::string list;
  OIIO::getattribute("extension_list", list);
  // "png:png;jpeg:jpg,jpe,jpeg;..."
  std::stringstream formats(list);
  std::string entry;
  while (std::getline(formats, entry, ';')) {
    const auto colon = entry.find(':');
    if (colon == std::string::npos) continue;
    std::stringstream exts(entry.substr(colon + 1));
    std::string ext;
    while (std::getline(exts, ext, ',')) out.push_back("." + ext);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string image_library_version() { return OIIO_VERSION_STRING; }

}  // namespace amesh::io
