// NRRD (.nrrd, or .nhdr with a detached data file): raw, gzip or text data, 2D or 3D, placed by
// its space directions and origin.
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/io/volume_formats.h"

namespace amesh::io::detail {
namespace fs = std::filesystem;

Volume read_nrrd(Input& in, const VolumeReadOptions& options) {
  const std::string& path = in.path();
  std::string line;
  if (!in.line(line) || line.rfind("NRRD000", 0) != 0) fail(path, "not a NRRD file (it must begin with NRRD000N)", 1);
  std::map<std::string, std::string> keys;
  std::int64_t number = 1;
  while (in.line(line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;  // the data follows
    if (line[0] == '#') continue;
    auto colon = line.find(":=");  // key/value pairs
    if (colon != std::string::npos) continue;
    colon = line.find(':');
    if (colon == std::string::npos) fail(path, "\"" + line + "\" is no \"field: value\" line", number);
    keys[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 1));
    if (number > 1000) fail(path, "no end of the NRRD header in its first 1000 lines");
  }
  for (const char* key : {"type", "dimension", "sizes", "encoding"})
    if (!keys.count(key)) fail(path, std::string("the NRRD header has no \"") + key + "\" field");
  const std::string t = lower(keys["type"]);
  static const std::map<std::string, VoxelType> types{{"uchar", VoxelType::U8},
                                                      {"unsigned char", VoxelType::U8},
                                                      {"uint8", VoxelType::U8},
                                                      {"uint8_t", VoxelType::U8},
                                                      {"signed char", VoxelType::I8},
                                                      {"int8", VoxelType::I8},
                                                      {"int8_t", VoxelType::I8},
                                                      {"short", VoxelType::I16},
                                                      {"short int", VoxelType::I16},
                                                      {"signed short", VoxelType::I16},
                                                      {"signed short int", VoxelType::I16},
                                                      {"int16", VoxelType::I16},
                                                      {"int16_t", VoxelType::I16},
                                                      {"ushort", VoxelType::U16},
                                                      {"unsigned short", VoxelType::U16},
                                                      {"unsigned short int", VoxelType::U16},
                                                      {"uint16", VoxelType::U16},
                                                      {"uint16_t", VoxelType::U16},
                                                      {"int", VoxelType::I32},
                                                      {"signed int", VoxelType::I32},
                                                      {"int32", VoxelType::I32},
                                                      {"int32_t", VoxelType::I32},
                                                      {"uint", VoxelType::U32},
                                                      {"unsigned int", VoxelType::U32},
                                                      {"uint32", VoxelType::U32},
                                                      {"uint32_t", VoxelType::U32},
                                                      {"float", VoxelType::F32},
                                                      {"double", VoxelType::F64}};
  const auto type = types.find(t);
  if (type == types.end()) fail(path, "type: " + keys["type"] + " is not a voxel type this reader takes");
  Volume v;
  v.source = path;
  v.type = type->second;
  const double dimension = numbers<1>(path, "dimension", keys["dimension"])[0];
  if (dimension != 3 && dimension != 2)
    fail(path, "dimension: " + keys["dimension"] + ": 2D and 3D images are read (one value per voxel)");
  if (dimension == 2) {
    const auto s = numbers<2>(path, "sizes", keys["sizes"]);
    for (const double x : s)
      if (!(x >= 1 && x < 1e12 && x == std::floor(x)))
        fail(path, "sizes: " + keys["sizes"] + " are not positive whole numbers");
    v.dims = {static_cast<std::int64_t>(s[0]), static_cast<std::int64_t>(s[1]), 1};
  } else {
    const auto s = numbers<3>(path, "sizes", keys["sizes"]);
    for (const double x : s)
      if (!(x >= 1 && x < 1e12 && x == std::floor(x)))
        fail(path, "sizes: " + keys["sizes"] + " are not positive whole numbers");
    v.dims = {static_cast<std::int64_t>(s[0]), static_cast<std::int64_t>(s[1]), static_cast<std::int64_t>(s[2])};
  }
  check_dims(path, v.dims);
  if (keys.count("spacings")) {
    if (dimension == 2) {
      const auto s = numbers<2>(path, "spacings", keys["spacings"]);
      v.spacing = {s[0], s[1], 1.0};
    } else {
      v.spacing = numbers<3>(path, "spacings", keys["spacings"]);
    }
  } else if (keys.count("space directions")) {
    // (a,b,c) per axis: the spacing is each vector's length, the direction the vector's.
    std::string d = keys["space directions"];
    for (char& c : d)
      if (c == '(' || c == ')' || c == ',') c = ' ';
    auto w = numbers<9>(path, "space directions", dimension == 3 ? d : d + " 0 0 0");
    if (dimension == 2) {  // a slice in space: its normal is the third axis
      w[6] = w[1] * w[5] - w[2] * w[4];
      w[7] = w[2] * w[3] - w[0] * w[5];
      w[8] = w[0] * w[4] - w[1] * w[3];
    }
    std::array<double, 3> lengths{};
    try {
      v.direction = volume::direction_from_axes(w, &lengths);
    } catch (const InvalidArgumentError& e) {
      fail(path, std::string("space directions: the directions ") + e.what());
    }
    for (std::size_t k = 0; k < static_cast<std::size_t>(dimension); ++k) v.spacing[k] = lengths[k];
  }
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  if (keys.count("space origin")) {
    std::string o = keys["space origin"];
    for (char& c : o)
      if (c == '(' || c == ')' || c == ',') c = ' ';
    v.origin = numbers<3>(path, "space origin", dimension == 3 ? o : o + " 0");
    for (const double x : v.origin)
      if (!std::isfinite(x)) fail(path, "the space origin is not finite");
  }
  const std::string encoding = lower(keys["encoding"]);
  const bool big = lower(keys.count("endian") ? keys["endian"] : "little") == "big";
  const std::uint64_t bytes = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  auto load = [&](Input& from) {
    if (keys.count("byte skip")) {
      const std::int64_t skip = whole_number(path, "byte skip", keys["byte skip"],
                                             numbers<1>(path, "byte skip", keys["byte skip"])[0], -1, 1e15);
      if (skip < 0)
        fail(path, "byte skip: -1 (the data at the end of the file) is not supported: give the number of bytes");
      if (skip > 0 && !from.skip(static_cast<std::uint64_t>(skip))) fail(from.path(), "shorter than its byte skip");
    }
    if (encoding == "raw") {
      read_voxels(from, v, big);
    } else if (encoding == "gzip" || encoding == "gz") {
      inflate_voxels(from.path(), rest_of(from, 4 * bytes + (1 << 20)), v, big);
    } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
      const std::string text = rest_of(from, 64 * bytes + (1 << 20));
      // Each value takes at least two characters (a digit and a separator): a shorter text is
      // truncated, found before the volume is allocated.
      if (text.size() + 1 < 2 * v.voxel_count())
        fail(from.path(), "the text data is truncated: " + std::to_string(text.size()) + " characters cannot hold " +
                              std::to_string(v.voxel_count()) + " values");
      Volume out = volume::make_volume(v.dims, v.type);
      std::istringstream values(text);
      std::size_t k = 0;
      for (double x; k < out.voxel_count() && values >> x; ++k) volume::set_voxel(out, k, x);
      if (k < out.voxel_count())
        fail(from.path(), "the text data is truncated: " + std::to_string(k) + " of " +
                              std::to_string(out.voxel_count()) + " values");
      v.bytes = std::move(out.bytes);
    } else {
      fail(path, "encoding: " + keys["encoding"] + " is not supported (raw, gzip and ascii are)");
    }
  };
  std::string detached;
  for (const char* key : {"data file", "datafile"})
    if (keys.count(key)) detached = keys[key];
  if (detached.empty()) {
    load(in);
  } else {
    if (detached.rfind("LIST", 0) == 0 || detached.find('%') != std::string::npos ||
        detached.find(' ') != std::string::npos)
      fail(path, "data file: " + detached + ": lists of data files are not supported (one data file is)");
    Input file((fs::path(path).parent_path() / detached).string());
    load(file);
  }
  return v;
}

}  // namespace amesh::io::detail
