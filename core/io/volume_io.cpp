// The 3D images by their names: which paths are 3D images, their format, and read_volume, which
// hands each to its format's reader (volume_formats.h).
#include "core/io/volume_io.h"

#include <filesystem>

#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/volume_formats.h"

namespace amesh::io {
namespace fs = std::filesystem;
using namespace detail;

bool is_volume_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return true;
  const std::string p = lower(path);
  for (const char* ext : {".inr", ".inr.gz", ".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr"})
    if (ends_with(p, ext)) return true;
  // A TIFF of several pages is a stack of slices; of one page, a 2D image.
  if (ends_with(p, ".tif") || ends_with(p, ".tiff")) {
    try {
      return image_page_count(path) >= 2;
    } catch (const Error&) {
      return false;  // the 2D reader says what is wrong with it
    }
  }
  return false;
}

std::string volume_format(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "2D slices";
  const std::string p = lower(path);
  if (ends_with(p, ".nii") || ends_with(p, ".nii.gz")) return "NIfTI-1";
  if (ends_with(p, ".mha") || ends_with(p, ".mhd")) return "MetaImage";
  if (ends_with(p, ".nrrd") || ends_with(p, ".nhdr")) return "NRRD";
  if (ends_with(p, ".tif") || ends_with(p, ".tiff")) return "multi-page TIFF";
  return "INRIMAGE-4";
}

Volume read_volume(const std::string& path, const VolumeReadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return read_slices(path, options);
  if (!fs::exists(path, ec)) throw FileError(path + ": no such file");
  const std::string p = lower(path);
  if (ends_with(p, ".tif") || ends_with(p, ".tiff")) return read_pages(path, options);
  Input in(path);
  Volume v;
  if (ends_with(p, ".nii") || ends_with(p, ".nii.gz"))
    v = read_nifti(in, options);
  else if (ends_with(p, ".mha") || ends_with(p, ".mhd"))
    v = read_metaimage(in, options);
  else if (ends_with(p, ".nrrd") || ends_with(p, ".nhdr"))
    v = read_nrrd(in, options);
  else if (ends_with(p, ".inr") || ends_with(p, ".inr.gz"))
    v = read_inr(in, options);
  else
    fail(path,
         "not a 3D image by its name (.inr, .inr.gz, .nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr, a multi-page .tif, or "
         "a folder of slices)");
  v.source = path;
  return v;
}

}  // namespace amesh::io
