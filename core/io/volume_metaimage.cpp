// MetaImage (.mha, or .mhd with its data file): raw or compressed data, 2D, 3D or a frame of a 4D
// image.
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>

#include "core/errors.h"
#include "core/io/volume_formats.h"

namespace amesh::io::detail {
namespace fs = std::filesystem;

Volume read_metaimage(Input& in, const VolumeReadOptions& options) {
  const std::string& path = in.path();
  std::map<std::string, std::string> keys;
  std::string line;
  std::int64_t number = 0;
  while (in.line(line)) {
    ++number;
    const auto eq = line.find('=');
    if (trim(line).empty()) continue;
    if (eq == std::string::npos) fail(path, "\"" + trim(line) + "\" is no \"Key = Value\" line", number);
    const std::string key = trim(line.substr(0, eq));
    keys[key] = trim(line.substr(eq + 1));
    if (key == "ElementDataFile") break;
    if (number > 1000) fail(path, "no ElementDataFile in the first 1000 header lines");
  }
  if (!keys.count("ElementDataFile"))
    fail(path, "the MetaImage header has no ElementDataFile (it must be the last key)");
  if (!keys.count("DimSize")) fail(path, "the MetaImage header has no DimSize");
  const std::int64_t ndims = keys.count("NDims") ? whole_number(path, "NDims", keys["NDims"],
                                                                numbers<1>(path, "NDims", keys["NDims"])[0], 1, 99)
                                                 : 3;
  if (ndims < 2 || ndims > 4) fail(path, "NDims = " + keys["NDims"] + ": 2, 3 or 4 dimensions are read");
  Volume v;
  v.source = path;
  std::int64_t frames = 1;
  {
    const auto d = words(keys["DimSize"]);
    if (static_cast<std::int64_t>(d.size()) < ndims)
      fail(path, "DimSize = " + keys["DimSize"] + ": " + std::to_string(ndims) + " sizes expected");
    std::array<double, 4> sizes{1, 1, 1, 1};
    const auto parsed = numbers<2>(path, "DimSize", keys["DimSize"]);
    sizes[0] = parsed[0];
    sizes[1] = parsed[1];
    if (ndims >= 3) sizes[2] = numbers<3>(path, "DimSize", keys["DimSize"])[2];
    if (ndims == 4) sizes[3] = numbers<4>(path, "DimSize", keys["DimSize"])[3];
    for (const double s : sizes)
      if (!(s >= 1 && s < 1e12 && s == std::floor(s)))
        fail(path, "DimSize = " + keys["DimSize"] + " is not a list of positive whole numbers");
    v.dims = {static_cast<std::int64_t>(sizes[0]), static_cast<std::int64_t>(sizes[1]),
              static_cast<std::int64_t>(sizes[2])};
    frames = static_cast<std::int64_t>(sizes[3]);
  }
  check_dims(path, v.dims, frames);
  static const std::map<std::string, VoxelType> types{{"MET_UCHAR", VoxelType::U8},   {"MET_CHAR", VoxelType::I8},
                                                      {"MET_USHORT", VoxelType::U16}, {"MET_SHORT", VoxelType::I16},
                                                      {"MET_UINT", VoxelType::U32},   {"MET_INT", VoxelType::I32},
                                                      {"MET_FLOAT", VoxelType::F32},  {"MET_DOUBLE", VoxelType::F64}};
  const auto type = types.find(keys["ElementType"]);
  if (type == types.end())
    fail(path, "ElementType = " + keys["ElementType"] +
                   " is not a voxel type this reader takes (MET_UCHAR, MET_CHAR, "
                   "MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE)");
  v.type = type->second;
  if (keys.count("ElementNumberOfChannels") && trim(keys["ElementNumberOfChannels"]) != "1")
    fail(path, "ElementNumberOfChannels = " + keys["ElementNumberOfChannels"] + ": one value per voxel is read");
  // The first of `names` the header has, as a vector of ndims numbers (a 2D image's z: `z`).
  auto vector_of = [&](std::initializer_list<const char*> names, std::array<double, 3>& out, double z) {
    for (const char* key : names)
      if (keys.count(key)) {
        if (ndims == 2) {
          const auto a = numbers<2>(path, key, keys[key]);
          out = {a[0], a[1], z};
        } else {
          out = numbers<3>(path, key, keys[key]);
        }
        return;
      }
  };
  vector_of({"ElementSpacing", "ElementSize"}, v.spacing, 1.0);
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  vector_of({"Offset", "Origin", "Position"}, v.origin, 0.0);
  for (const double o : v.origin)
    if (!std::isfinite(o)) fail(path, "the origin (Offset) is not finite");
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation"})
    if (keys.count(key)) {
      // Row a: the direction of axis a (ITK's reading); 2D: a 2x2 matrix, the third axis z.
      std::array<double, 9> axes{0, 0, 0, 0, 0, 0, 0, 0, 1};
      if (ndims == 2) {
        const auto m = numbers<4>(path, key, keys[key]);
        axes = {m[0], m[1], 0, m[2], m[3], 0, 0, 0, 1};
      } else if (ndims == 3) {
        axes = numbers<9>(path, key, keys[key]);
      } else {  // 4D: the spatial 3x3 of the 4x4
        const auto m = numbers<16>(path, key, keys[key]);
        for (std::size_t r = 0; r < 3; ++r)
          for (std::size_t c = 0; c < 3; ++c) axes[3 * r + c] = m[4 * r + c];
      }
      try {
        v.direction = volume::direction_from_axes(axes);
      } catch (const InvalidArgumentError& e) {
        fail(path, std::string(key) + ": the directions " + e.what());
      }
      break;
    }
  auto truth = [&](const char* key) { return keys.count(key) && lower(keys[key]) == "true"; };
  const bool big = truth("BinaryDataByteOrderMSB") || truth("ElementByteOrderMSB");
  const bool compressed = truth("CompressedData");
  std::int64_t frame = 0;
  if (frames > 1) {
    if (!options.frame)
      fail(path, "a 4D image with " + std::to_string(frames) + " frames: choose one (--frame N, 0-based)");
    frame = *options.frame;
    if (frame < 0 || frame >= frames)
      fail(path, "frame " + std::to_string(frame) + " does not exist (0.." + std::to_string(frames - 1) + ")");
    if (compressed) fail(path, "frames of compressed 4D MetaImage data are not supported");
  }
  const std::string data = keys["ElementDataFile"];
  const std::uint64_t frame_bytes = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  auto load = [&](Input& from) {
    if (compressed) {
      inflate_voxels(from.path(), rest_of(from, 4 * frame_bytes + (1 << 20)), v, big);
      return;
    }
    if (!from.skip(static_cast<std::uint64_t>(frame) * frame_bytes))
      fail(from.path(), "the data is truncated: it ends before frame " + std::to_string(frame));
    read_voxels(from, v, big);
  };
  if (data == "LOCAL") {
    load(in);
  } else {
    if (data == "LIST" || data.find('%') != std::string::npos || data.find(' ') != std::string::npos)
      fail(path, "ElementDataFile = " + data + ": lists of slice files are not supported (one data file is)");
    const fs::path file = fs::path(path).parent_path() / data;
    Input detached(file.string());
    if (keys.count("HeaderSize")) {
      const std::int64_t skip = whole_number(path, "HeaderSize", keys["HeaderSize"],
                                             numbers<1>(path, "HeaderSize", keys["HeaderSize"])[0], -1, 1e15);
      if (skip < 0)
        fail(path, "HeaderSize = -1 (the data at the end of the file) is not supported: give the header's size");
      if (skip > 0 && !detached.skip(static_cast<std::uint64_t>(skip))) fail(file.string(), "shorter than HeaderSize");
    }
    load(detached);
  }
  return v;
}

}  // namespace amesh::io::detail
