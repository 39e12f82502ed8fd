// libamesh_oiio.so: image decoding and encoding through OpenImageIO (see image_plugin.h).
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/filesystem.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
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

// libpng prints its own "libpng error: ..." lines to the standard error before OpenImageIO turns
// them into an error message: while a file is decoded, the standard error goes to a memory file
// (one decode at a time holds it; what the library said is dropped, its message comes back as
// the error).
class QuietStandardError {
 public:
  QuietStandardError() : lock_(mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int sink = ::memfd_create("amesh-image-decoder", MFD_CLOEXEC);
    if (saved_ >= 0 && sink >= 0) ::dup2(sink, STDERR_FILENO);
    if (sink >= 0) ::close(sink);
  }
  ~QuietStandardError() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  QuietStandardError(const QuietStandardError&) = delete;
  QuietStandardError& operator=(const QuietStandardError&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

// The error of a failed decode; every pending message of the input and of the library is taken
// (OpenImageIO prints messages nobody retrieved when the input is destroyed).
std::string take_errors(OIIO::ImageInput& input) {
  std::string error = input.geterror();
  input.close();
  input.geterror();
  const std::string global = last_oiio_error();
  if (error.empty()) error = global;
  while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
  if (const auto nl = error.find('\n'); nl != std::string::npos) error.erase(nl);  // (the first line says it)
  return error;
}

// One pixel's channels as RGBA (0..255): grey, grey + alpha, RGB, RGBA (further channels ignored).
struct Layout {
  int channels, colour_channels, alpha;
};

template <typename In, typename Out, typename Scale>
void to_rgba(const In* p, Out* q, const Layout& l, Scale scale) {
  for (int c = 0; c < 3; ++c) q[c] = scale(p[l.colour_channels == 3 ? c : 0]);
  q[3] = l.alpha >= 0 ? scale(p[l.alpha]) : static_cast<Out>(255);
}

Status read_page(const std::string& path, int page, amesh::image::Image& img, int& pages, std::string& error) try {
  const QuietStandardError quiet;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(path, &config);
  if (!input) {
    error = "not a readable image: " + last_oiio_error();
    return Status::ParseError;
  }
  pages = 1;
  while (pages < 1'000'000 && input->seek_subimage(pages, 0)) ++pages;
  if (page == -1) return Status::Ok;
  if (page < 0 || page >= pages || !input->seek_subimage(page, 0)) {
    error = "page " + std::to_string(page) + " of " + std::to_string(pages) + " cannot be read";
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
  // Checked before any pixel is stored: a small file may declare a huge image.
  const double pixels = static_cast<double>(width) * height;
  if (pixels > static_cast<double>(amesh::image::kMaxPixels)) {
    std::ostringstream why;
    why << "the image is " << width << " x " << height << " pixels (" << std::llround(pixels / 1e6)
        << " megapixels); at most " << amesh::image::kMaxPixels / 1'000'000
        << " megapixels are read (image meshing needs about 12 bytes per pixel): scale it down first";
    error = why.str();
    return Status::ParseError;
  }
  img.width = width;
  img.height = height;
  img.source = path;
  img.source_channels = channels;
  img.source_bits = static_cast<int>(spec.format.size() * 8);
  // The alpha channel is the one the file names alpha, else the 2nd (of 2) or the 4th.
  Layout layout{channels, channels >= 3 ? 3 : 1, spec.alpha_channel};
  if (layout.alpha >= channels) layout.alpha = -1;
  if (layout.alpha < 0 && (channels == 2 || channels >= 4)) layout.alpha = channels == 2 ? 1 : 3;
  // Decoded in strips of rows straight into the RGBA store: 8-bit files as bytes (4 bytes per
  // pixel), the others as floats; no copy of the whole image in the file's channels.
  const bool bytes = spec.format == OIIO::TypeDesc::UINT8;
  const auto w = static_cast<std::size_t>(width), stride = static_cast<std::size_t>(channels);
  const int rows = static_cast<int>(std::clamp<std::size_t>((std::size_t{8} << 20) / (w * stride * 4), 1, 4096));
  (bytes ? img.rgba8.resize(img.pixel_count() * 4) : img.rgba.resize(img.pixel_count() * 4));
  std::vector<std::uint8_t> strip8(bytes ? w * stride * static_cast<std::size_t>(rows) : 0);
  std::vector<float> strip(bytes ? 0 : w * stride * static_cast<std::size_t>(rows));
  for (int y = spec.y; y < spec.y + height; y += rows) {
    const int end = std::min(y + rows, spec.y + height);
    const bool ok = bytes ? input->read_scanlines(page, 0, y, end, 0, 0, channels, OIIO::TypeDesc::UINT8, strip8.data())
                          : input->read_scanlines(page, 0, y, end, 0, 0, channels, OIIO::TypeDesc::FLOAT, strip.data());
    if (!ok) {
      error = "cannot decode the pixels: " + take_errors(*input);
      return Status::ParseError;
    }
    const std::size_t first = static_cast<std::size_t>(y - spec.y) * w;
    const std::size_t count = static_cast<std::size_t>(end - y) * w;
    for (std::size_t i = 0; i < count; ++i) {
      if (bytes) {
        to_rgba(strip8.data() + i * stride, img.rgba8.data() + 4 * (first + i), layout,
                [](std::uint8_t v) { return v; });
      } else {
        float* q = img.rgba.data() + 4 * (first + i);
        to_rgba(strip.data() + i * stride, q, layout, [](float v) { return 255.0f * v; });
        for (int c = 0; c < 4; ++c) q[c] = std::isfinite(q[c]) ? std::clamp(q[c], 0.0f, 255.0f) : 0.0f;
      }
    }
  }
  input->close();
  return Status::Ok;
} catch (const std::exception& e) {  // out of memory, or OpenImageIO throwing
  error = std::string("cannot decode: ") + e.what();
  return Status::ParseError;
}

Status read(const std::string& path, amesh::image::Image& img, std::string& error) {
  int pages = 0;
  return read_page(path, 0, img, pages, error);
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
  // TIFF's writer appends its pages through the file, not through a memory proxy (to memory it
  // kept the first page only): several pages go to the file itself.
  const bool tiff = output->format_name() == std::string("tiff");
  if (frames.size() == 1 || !tiff) to_memory(*output, memory);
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
                                             read_page,
                                             write,
                                             write_animation,
                                             extensions,
                                             library_version};

}  // namespace

extern "C" __attribute__((visibility("default"))) const amesh::io::plugin::ImagePluginApi* amesh_image_plugin() {
  return &kApi;
}
