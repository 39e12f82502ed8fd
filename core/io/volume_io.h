// Readers of 3D images (core/volume/volume.h): INRIMAGE-4 (.inr), NIfTI-1 (.nii), MetaImage (.mha,
// or .mhd with its data file), NRRD (.nrrd, raw or gzip data, attached or detached), each also
// gzip-compressed as a whole (.inr.gz, .nii.gz: recognised by the gzip magic, not the name), and
// a folder of 2D slices in any format the image reader takes (sorted by name, one slice per
// file, z = the slice's position). All own code on zlib: no heavy library for a header and a
// block of voxels.
//
// Bad input is a ParseError naming the file and what is wrong (truncated data, dimensions that do
// not match the data, a vector or 4D image without a chosen frame, a size above
// volume::kMaxVoxels), checked before the voxels are allocated where the file's size tells.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "core/volume/volume.h"

namespace amesh::io {

struct VolumeReadOptions {
  // Voxel size for formats or folders without one (slices), or to override the header's.
  std::optional<std::array<double, 3>> spacing;
  // The frame (0-based) of a 4D image; required when it has more than one.
  std::optional<std::int64_t> frame;
};

// Whether `path` names a 3D image this reader takes (by its extension, a directory, or a TIFF of
// two or more pages: that one is opened to count them).
bool is_volume_path(const std::string& path);

// "INRIMAGE-4", "NIfTI-1", "MetaImage", "NRRD", "multi-page TIFF" or "2D slices" (by the name, as
// read_volume decides).
std::string volume_format(const std::string& path);

volume::Volume read_volume(const std::string& path, const VolumeReadOptions& options = {});

// Writes `volume` as INRIMAGE-4 (gzip-compressed when the path ends in .gz): for tests and
// samples. Throws FileError.
void write_inr(const volume::Volume& volume, const std::string& path);

}  // namespace amesh::io
