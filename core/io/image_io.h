// Reading and writing raster images through OpenImageIO: every format it reads (PNG with palette
// and alpha, JPEG, TIFF including 16-bit, BMP, GIF, ...). Colours are kept unassociated (PNG's
// alpha is not premultiplied into the colour channels). OpenImageIO lives in a plugin
// (libamesh_oiio.so, see image_plugin.h) opened on the first call; when it cannot be opened, these
// functions throw FileError saying where it was looked for.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace amesh::io {

// Reads the first subimage as RGBA on the 0..255 scale (grey replicated to RGB, missing alpha
// 255). Throws FileError when the file cannot be opened, ParseError when it is not a readable
// image (the decoder's message, e.g. a corrupt PNG) or has no pixels.
image::Image read_image(const std::string& path);
// Page `page` (0 the first) of a multi-image file (a multi-page TIFF), and the number of pages.
image::Image read_image_page(const std::string& path, int page, int& pages);
// The number of pages (subimages) of an image file, without decoding them.
int image_page_count(const std::string& path);

// Writes 8-bit pixels (channels 1..4, row 0 on top) in the format of the extension (.png, .tif,
// .jpg, ...). Throws FileError.
void write_image(const std::string& path, int width, int height, int channels, const std::vector<std::uint8_t>& pixels);

// The same with 16-bit pixels (for formats that hold them: .png, .tif).
void write_image(const std::string& path, int width, int height, int channels,
                 const std::vector<std::uint16_t>& pixels);

// Writes an Image (values rounded and clamped to 0..255).
void write_image(const std::string& path, const image::Image& image);

// An animated GIF of equally sized frames (OpenImageIO's GIF writer, one subimage per frame)
// played at `fps` frames per second and looping, or a multi-page TIFF (a page per frame: a stack
// read_volume reads back). Throws FileError.
void write_animation(const std::string& path, const std::vector<image::Image>& frames, double fps);

// File extensions OpenImageIO reads here, lower case with the dot (".png", ".gif", ...); empty
// when the plugin cannot be loaded.
std::vector<std::string> image_extensions();
// OpenImageIO's version string ("(not loaded)" without the plugin).
std::string image_library_version();

}  // namespace amesh::io
