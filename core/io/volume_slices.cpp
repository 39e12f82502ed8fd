// A 3D image from 2D images: a folder of slices (sorted by name, one slice per file) or the pages
// of a multi-page TIFF.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/volume_formats.h"

namespace amesh::io::detail {
namespace fs = std::filesystem;
namespace {

// Names compared with runs of digits as numbers ("slice2" before "slice10").
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      const auto sa = na.find_first_not_of('0'), sb = nb.find_first_not_of('0');
      const std::string ta = sa == std::string::npos ? "" : na.substr(sa),
                        tb = sb == std::string::npos ? "" : nb.substr(sb);
      if (ta.size() != tb.size()) return ta.size() < tb.size();
      if (ta != tb) return ta < tb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// Slice z of `count` into v (the first slice sizes v): grey as the first channel of grey images,
// else the luminance; 16-bit values back on their own scale; y up (row 0 of the file is the top:
// j = height - 1 - row).
void add_slice(Volume& v, const image::Image& slice, std::size_t z, std::size_t count, const std::string& source,
               const std::string& what, const std::string& first_name) {
  if (z == 0) {
    v.dims = {slice.width, slice.height, static_cast<std::int64_t>(count)};
    check_dims(source, v.dims);
    v.type = slice.source_bits <= 8 ? VoxelType::U8 : slice.source_bits <= 16 ? VoxelType::U16 : VoxelType::F32;
    v.bytes.assign(v.voxel_count() * volume::voxel_bytes(v.type), 0);
  } else if (slice.width != v.dims[0] || slice.height != v.dims[1]) {
    fail(source, what + " is " + std::to_string(slice.width) + " x " + std::to_string(slice.height) +
                     " pixels, the first (" + first_name + ") " + std::to_string(v.dims[0]) + " x " +
                     std::to_string(v.dims[1]));
  }
  const double scale = v.type == VoxelType::U16 ? 65535.0 / 255.0 : v.type == VoxelType::F32 ? 1.0 / 255.0 : 1.0;
  const bool grey = slice.source_channels <= 2;
  for (int row = 0; row < slice.height; ++row)
    for (int x = 0; x < slice.width; ++x) {
      const image::Rgba c = slice.at(x, row);
      const double g = grey ? c[0] : 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
      volume::set_voxel(v, v.index(x, slice.height - 1 - row, static_cast<std::int64_t>(z)), g * scale);
    }
}

}  // namespace

Volume read_slices(const std::string& folder, const VolumeReadOptions& options) {
  std::vector<std::string> extensions = image_extensions();
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string ext = lower(entry.path().extension().string());
    if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
      files.push_back(entry.path().string());
  }
  if (ec) throw FileError(folder + ": cannot list the folder (" + ec.message() + ")");
  if (files.empty()) fail(folder, "the folder holds no image files (slices)");
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    return natural_less(fs::path(a).filename().string(), fs::path(b).filename().string());
  });
  Volume v;
  v.source = folder;
  for (std::size_t z = 0; z < files.size(); ++z)
    add_slice(v, read_image(files[z]), z, files.size(), folder,
              "slice " + std::to_string(z) + " (" + fs::path(files[z]).filename().string() + ")",
              fs::path(files[0]).filename().string());
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(folder, v.spacing);
  return v;
}

// A multi-page TIFF: one page per slice, the first page z = 0.
Volume read_pages(const std::string& path, const VolumeReadOptions& options) {
  int pages = 0;
  image::Image first = read_image_page(path, 0, pages);
  if (pages < 2)
    fail(path, "a TIFF of one page is a 2D image (amesh image meshes it); a 3D image needs a page per slice");
  Volume v;
  v.source = path;
  for (int z = 0; z < pages; ++z) {
    int count = 0;
    const image::Image page = z == 0 ? std::move(first) : read_image_page(path, z, count);
    add_slice(v, page, static_cast<std::size_t>(z), static_cast<std::size_t>(pages), path, "page " + std::to_string(z),
              "page 0");
  }
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  return v;
}

}  // namespace amesh::io::detail
