// The interface between core/io/image_io.cpp and the OpenImageIO plugin (libamesh_oiio.so).
//
// OpenImageIO pulls in about 260 shared libraries (OpenCV, GDAL, DCMTK, FFmpeg, ...), which cost
// the CLI and the studio a few hundred milliseconds at every start although most commands never
// read an image. The plugin is therefore opened with dlopen on the first image call. Both sides
// are built from this tree with one compiler, so the functions take C++ types; no exception
// crosses the boundary: a failure is a status and a message that image_io.cpp turns into the
// documented error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace amesh::io::plugin {

enum class Status : int { Ok = 0, FileError = 1, ParseError = 2 };

struct ImagePluginApi {
  int version;             // kImagePluginVersion
  std::size_t image_size;  // sizeof(image::Image) in the plugin's build: a layout check

  // Decodes the first subimage into `out` (RGBA 0..255, source, width, height, channels, bits).
  Status (*read)(const std::string& path, image::Image& out, std::string& error);
  // Decodes subimage `page` (0 the first) as `read` does, and counts the file's subimages into
  // `pages` (a multi-page TIFF: the slices of a 3D image); page -1 only counts.
  Status (*read_page)(const std::string& path, int page, image::Image& out, int& pages, std::string& error);
  // Encodes `bits` (8 or 16) bit pixels, `channels` 1..4, row 0 on top, in the format of `path`'s
  // extension: into `encoded` where the format's writer can write to memory (the caller writes the
  // bytes and checks every write), otherwise to the file `path` (`encoded` left empty).
  Status (*write)(const std::string& path, int width, int height, int channels, int bits, const void* pixels,
                  std::vector<unsigned char>& encoded, std::string& error);
  // An animated GIF (or another multi-image format) of equally sized frames, as `write` does.
  Status (*write_animation)(const std::string& path, const std::vector<image::Image>& frames, double fps,
                            std::vector<unsigned char>& encoded, std::string& error);
  // The extensions the library reads, lower case with the dot, sorted.
  std::vector<std::string> (*extensions)();
  const char* (*library_version)();
};

// 2: Image has the byte store; 3: writes to memory; 4: read_page
inline constexpr int kImagePluginVersion = 4;

}  // namespace amesh::io::plugin

// The plugin's one exported symbol.
extern "C" const amesh::io::plugin::ImagePluginApi* amesh_image_plugin();
