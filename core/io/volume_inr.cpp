// INRIMAGE-4 (.inr, or .inr.gz compressed as a whole): the reader, and write_inr (for tests and
// samples).
#include <zlib.h>

#include <bit>
#include <cmath>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/output_file.h"
#include "core/io/volume_formats.h"

namespace amesh::io {
namespace detail {

Volume read_inr(Input& in, const VolumeReadOptions& options) {
  const std::string& path = in.path();
  std::string header;
  char block[256];
  // The header: 256-byte blocks until the one holding "##}".
  for (;;) {
    const std::size_t got = in.read(block, 256);
    header.append(block, got);
    if (header.rfind("#INRIMAGE-4#{", 0) != 0) fail(path, "not an INRIMAGE-4 file (it must begin with #INRIMAGE-4#{)");
    if (got != 256) fail(path, "the INRIMAGE header is truncated (it must fill 256-byte blocks)");
    if (header.find("##}") != std::string::npos) break;
    if (header.size() >= 64 * 256) fail(path, "no end of the INRIMAGE header (\"##}\") in its first 16 KB");
  }
  std::map<std::string, std::string> keys;
  std::istringstream lines(header.substr(0, header.find("##}")));
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const auto eq = line.find('=');
    if (line.empty() || line[0] == '#' || eq == std::string::npos) continue;
    keys[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  auto integer = [&](const char* key, std::int64_t fallback) -> std::int64_t {
    auto it = keys.find(key);
    if (it == keys.end()) return fallback;
    try {
      std::size_t used = 0;
      const long long v = std::stoll(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("");
      return v;
    } catch (const std::exception&) {
      fail(path, std::string(key) + "=" + it->second + " is not a whole number");
    }
  };
  auto real = [&](const char* key, double fallback) -> double {
    auto it = keys.find(key);
    if (it == keys.end()) return fallback;
    try {
      std::size_t used = 0;
      const double v = std::stod(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("");
      return v;
    } catch (const std::exception&) {
      fail(path, std::string(key) + "=" + it->second + " is not a number");
    }
  };
  for (const char* key : {"XDIM", "YDIM", "ZDIM"})
    if (!keys.count(key)) fail(path, std::string("the INRIMAGE header has no ") + key);
  Volume v;
  v.source = path;
  v.dims = {integer("XDIM", 0), integer("YDIM", 0), integer("ZDIM", 0)};
  const std::int64_t vdim = integer("VDIM", 1);
  if (vdim != 1) fail(path, "VDIM=" + std::to_string(vdim) + ": vector images are not supported (one value per voxel)");
  check_dims(path, v.dims);
  const std::string type = lower(keys.count("TYPE") ? keys["TYPE"] : "unsigned fixed");
  const std::string pixsize = keys.count("PIXSIZE") ? keys["PIXSIZE"] : "8 bits";
  const std::int64_t bits = [&] {
    try {
      return static_cast<std::int64_t>(std::stoll(pixsize));
    } catch (const std::exception&) {
      fail(path, "PIXSIZE=" + pixsize + " is not a number of bits");
    }
  }();
  if (type == "unsigned fixed" && bits == 8)
    v.type = VoxelType::U8;
  else if (type == "unsigned fixed" && bits == 16)
    v.type = VoxelType::U16;
  else if (type == "unsigned fixed" && bits == 32)
    v.type = VoxelType::U32;
  else if (type == "signed fixed" && bits == 8)
    v.type = VoxelType::I8;
  else if (type == "signed fixed" && bits == 16)
    v.type = VoxelType::I16;
  else if (type == "signed fixed" && bits == 32)
    v.type = VoxelType::I32;
  else if (type == "float" && bits == 32)
    v.type = VoxelType::F32;
  else if (type == "float" && bits == 64)
    v.type = VoxelType::F64;
  else
    fail(path, "TYPE=" + type + " with PIXSIZE=" + pixsize + " is not a voxel type this reader takes");
  v.spacing = {real("VX", 1), real("VY", 1), real("VZ", 1)};
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  v.origin = {real("TX", 0), real("TY", 0), real("TZ", 0)};
  for (const double o : v.origin)
    if (!std::isfinite(o)) fail(path, "the origin (TX, TY, TZ) is not finite");
  const std::string cpu = lower(keys.count("CPU") ? keys["CPU"] : "decm");
  bool big = false;
  if (cpu == "sun" || cpu == "sgi")
    big = true;
  else if (cpu != "decm" && cpu != "alpha" && cpu != "pc")
    fail(path, "CPU=" + cpu + " names no byte order (decm, alpha, pc: little endian; sun, sgi: big endian)");
  read_voxels(in, v, big);
  return v;
}

}  // namespace detail

using namespace detail;

void write_inr(const Volume& v, const std::string& path) {
  if (!v.consistent()) throw InvalidArgumentError(path + ": the volume's voxel store does not match its size");
  std::ostringstream h;
  const VoxelType t = v.type;
  const bool integer = volume::is_integer(t);
  const bool is_signed = t == VoxelType::I8 || t == VoxelType::I16 || t == VoxelType::I32;
  h << "#INRIMAGE-4#{\nXDIM=" << v.dims[0] << "\nYDIM=" << v.dims[1] << "\nZDIM=" << v.dims[2]
    << "\nVDIM=1\nTYPE=" << (integer ? (is_signed ? "signed fixed" : "unsigned fixed") : "float")
    << "\nPIXSIZE=" << 8 * volume::voxel_bytes(t) << " bits\nCPU=decm\nVX=" << format_double(v.spacing[0])
    << "\nVY=" << format_double(v.spacing[1]) << "\nVZ=" << format_double(v.spacing[2]);
  if (v.origin != std::array<double, 3>{0, 0, 0})
    h << "\nTX=" << format_double(v.origin[0]) << "\nTY=" << format_double(v.origin[1])
      << "\nTZ=" << format_double(v.origin[2]);
  h << "\n";
  std::string header = h.str();
  const std::string end = "##}\n";
  const std::size_t total = (header.size() + end.size() + 255) / 256 * 256;
  header += std::string(total - header.size() - end.size(), '\n') + end;
  std::string bytes = header;
  bytes.append(reinterpret_cast<const char*>(v.bytes.data()), v.bytes.size());
  if (std::endian::native == std::endian::big)
    throw InvalidArgumentError("write_inr: big-endian hosts are not supported");
  if (ends_with(lower(path), ".gz")) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw FileError(path + ": zlib cannot start");
    std::string out(deflateBound(&z, static_cast<uLong>(bytes.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(bytes.data());
    z.avail_in = static_cast<uInt>(bytes.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int status = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (status != Z_STREAM_END) throw FileError(path + ": compressing failed");
    write_file(path, out);
  } else {
    write_file(path, bytes);
  }
}

}  // namespace amesh::io
