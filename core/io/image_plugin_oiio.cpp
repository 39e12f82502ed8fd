// libamesh_oiio.so: image decoding and encoding through OpenImageIO (see image_plugin.h).
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/filesystem.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "core/io/image_plugin.h"

namespace {

using amesh::io::plugin::Status;

std::string last_oiio_error() {
  std::string message = OIIO::geterror();
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message.empty() ? "unknown decoder error" : message;
}

Status read(const std::string& path, amesh::image::Image& img, std::string& error) try {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(path, &config);
  if (!input) {
    error = "not a readable image: " + last_oiio_error();
    return Status::ParseError;
  }
  const OIIO::ImageSpec& spec = input->spec();
  const int width = spec.width, height = spec.height, channels = spec.nchannels;
  if (width <= 0 || height <= 0) {
    error = "the image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels: nothing to mesh";
    return Status::ParseError;
  }
  if (channels <= 0) {
    error = "the image has no channels";
    return Status::ParseError;
  }
  if (static_cast<double>(width) * height > 1.0e9) {
    error = "the image is larger than a gigapixel";
    return Status::ParseError;
  }
  img.width = width;
  img.height = height;
  img.source = path;
  img.source_channels = channels;
  img.source_bits = static_cast<int>(spec.format.size() * 8);
  const std::size_t n = img.pixel_count();
  // Channel layout: grey, grey + alpha, RGB, RGBA (further channels ignored). The alpha channel
  // is the one the file names alpha, else the 2nd (of 2) or the 4th.
  int alpha = spec.alpha_channel;
  if (alpha >= channels) alpha = -1;
  if (alpha < 0 && (channels == 2 || channels >= 4)) alpha = channels == 2 ? 1 : 3;
  const int colour_channels = channels >= 3 ? 3 : 1;
  // 8-bit files are decoded as bytes into the byte store (no float copy: 4 bytes per pixel
  // instead of 16, and the file's channels as bytes on the way); the others as floats.
  const bool bytes = spec.format == OIIO::TypeDesc::UINT8;
  auto decode = [&](auto* raw, OIIO::TypeDesc type) {
    if (input->read_image(0, 0, 0, channels, type, raw)) return true;
    error = input->geterror();
    if (error.empty()) error = last_oiio_error();
    error = "cannot decode the pixels: " + error;
    return false;
  };
  const auto stride = static_cast<std::size_t>(channels);
  if (bytes) {
    std::vector<std::uint8_t> raw(n * stride);
    if (!decode(raw.data(), OIIO::TypeDesc::UINT8)) return Status::ParseError;
    input->close();
    img.rgba8.resize(n * 4);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = raw.data() + i * stride;
      std::uint8_t* q = img.rgba8.data() + 4 * i;
      for (int c = 0; c < 3; ++c) q[c] = p[colour_channels == 3 ? c : 0];
      q[3] = alpha >= 0 ? p[alpha] : 255;
    }
    return Status::Ok;
  }
  std::vector<float> raw(n * stride);
  if (!decode(raw.data(), OIIO::TypeDesc::FLOAT)) return Status::ParseError;
  input->close();
  img.rgba.resize(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = raw.data() + i * stride;
    float* q = img.rgba.data() + 4 * i;
    for (int c = 0; c < 3; ++c) q[c] = 255.0f * p[colour_channels == 3 ? c : 0];
    q[3] = alpha >= 0 ? 255.0f * p[alpha] : 255.0f;
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(q[c])) q[c] = 0.0f;
      q[c] = std::clamp(q[c], 0.0f, 255.0f);
    }
  }
  return Status::Ok;
} catch (const std::exception& e) {  // out of memory, or OpenImageIO throwing
  error = std::string("cannot decode: ") + e.what();
  return Status::ParseError;
}

// Where a writer can write to memory, it does (`memory` holds the bytes after close).
void to_memory(OIIO::ImageOutput& output, OIIO::Filesystem::IOVecOutput& memory) {
  if (output.supports("ioproxy")) output.set_ioproxy(&memory);
}

Status write(const std::string& path, int width, int height, int channels, int bits, const void* pixels,
             std::vector<unsigned char>& encoded, std::string& error) try {
  const OIIO::TypeDesc type = bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
  auto output = OIIO::ImageOutput::create(path);
  if (!output) {
    error = "no image writer for this extension: " + last_oiio_error();
    return Status::FileError;
  }
  OIIO::Filesystem::IOVecOutput memory(encoded);
  to_memory(*output, memory);
  OIIO::ImageSpec spec(width, height, channels, type);
  if (channels == 4) spec.alpha_channel = 3;
  if (!output->open(path, spec) || !output->write_image(type, pixels) || !output->close()) {
    error = "cannot write: " + output->geterror();
    return Status::FileError;
  }
  return Status::Ok;
} catch (const std::exception& e) {
  error = std::string("cannot write: ") + e.what();
  return Status::FileError;
}

Status write_animation(const std::string& path, const std::vector<amesh::image::Image>& frames, double fps,
                       std::vector<unsigned char>& encoded, std::string& error) try {
  const int w = frames[0].width, h = frames[0].height;
  auto output = OIIO::ImageOutput::create(path);
  if (!output) {
    error = "no image writer for this extension: " + last_oiio_error();
    return Status::FileError;
  }
  OIIO::Filesystem::IOVecOutput memory(encoded);
  to_memory(*output, memory);
  if (frames.size() > 1 && !output->supports("multiimage")) {
    error = "this format cannot hold an animation (use .gif)";
    return Status::FileError;
  }
  std::vector<OIIO::ImageSpec> specs(frames.size(), OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8));
  const int rate = std::max(1, static_cast<int>(std::lround(fps)));
  for (auto& spec : specs) {
    spec.attribute("FramesPerSecond", OIIO::TypeRational, std::vector<int>{rate, 1}.data());
    spec.attribute("oiio:LoopCount", 0);
    spec.attribute("gif:LoopCount", 0);
  }
  auto fail = [&] {
    error = "cannot write: " + output->geterror();
    return Status::FileError;
  };
  if (!output->open(path, static_cast<int>(specs.size()), specs.data())) return fail();
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i > 0 && !output->open(path, specs[i], OIIO::ImageOutput::AppendSubimage)) return fail();
    const auto& f = frames[i];
    for (std::size_t p = 0; p < rgb.size() / 3; ++p)
      for (std::size_t k = 0; k < 3; ++k) {
        const float v = f.eight_bit() ? f.rgba8[4 * p + k] : f.rgba[4 * p + k];
        rgb[3 * p + k] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
      }
    if (!output->write_image(OIIO::TypeDesc::UINT8, rgb.data())) return fail();
  }
  if (!output->close()) return fail();
  return Status::Ok;
} catch (const std::exception& e) {
  error = std::string("cannot write: ") + e.what();
  return Status::FileError;
}

std::vector<std::string> extensions() {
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

const char* library_version() { return OIIO_VERSION_STRING; }

const amesh::io::plugin::ImagePluginApi kApi{amesh::io::plugin::kImagePluginVersion,
                                             sizeof(amesh::image::Image),
                                             read,
                                             write,
                                             write_animation,
                                             extensions,
                                             library_version};

}  // namespace

extern "C" __attribute__((visibility("default"))) const amesh::io::plugin::ImagePluginApi* amesh_image_plugin() {
  return &kApi;
}
