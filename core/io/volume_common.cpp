// The helpers the 3D image readers share (volume_formats.h): the byte source, the checks of a
// header's size and spacing, and the reading of raw and compressed voxels.
#include "core/io/volume_formats.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "core/errors.h"
#include "core/io/formats.h"

namespace amesh::io::detail {
namespace fs = std::filesystem;

namespace {

std::string type_words(VoxelType t) { return std::string(volume::voxel_type_name(t)); }

void swap_bytes(Volume& v) {
  const std::size_t w = volume::voxel_bytes(v.type);
  if (w == 1) return;
  for (std::size_t i = 0; i < v.bytes.size(); i += w)
    std::reverse(v.bytes.begin() + static_cast<std::ptrdiff_t>(i),
                 v.bytes.begin() + static_cast<std::ptrdiff_t>(i + w));
}

}  // namespace

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, const std::string& problem, std::int64_t line, std::int64_t offset) {
  throw ParseError(path, line, offset, problem);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

Input::Input(const std::string& path) : path_(path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw FileError(path + ": is a directory");
  file_ = gzopen(path.c_str(), "rb");
  if (!file_) throw FileError(path + ": cannot open (" + std::string(std::strerror(errno)) + ")");
  gzbuffer(file_, 1 << 17);
  const auto size = fs::file_size(path, ec);
  if (!ec) file_size_ = size;
}

Input::~Input() {
  if (file_) gzclose(file_);
}

std::size_t Input::read(void* to, std::size_t n) {
  auto* out = static_cast<unsigned char*>(to);
  std::size_t got = 0;
  while (got < n) {
    const auto want = static_cast<unsigned>(std::min<std::size_t>(n - got, 1u << 30));
    const int r = gzread(file_, out + got, want);
    if (r < 0) {
      int code = 0;
      const char* why = gzerror(file_, &code);
      fail(path_, std::string("the compressed data is damaged (") + (why ? why : "zlib error") + ")", 0,
           static_cast<std::int64_t>(offset_ + got));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  offset_ += got;
  return got;
}

bool Input::skip(std::uint64_t n) {
  std::vector<char> scratch(1 << 16);
  while (n > 0) {
    const std::size_t m = read(scratch.data(), static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size())));
    if (m == 0) return false;
    n -= m;
  }
  return true;
}

bool Input::line(std::string& out, std::size_t limit) {
  out.clear();
  char c = 0;
  while (read(&c, 1) == 1) {
    if (c == '\n') return true;
    out += c;
    if (out.size() > limit) fail(path_, "a header line is longer than " + std::to_string(limit) + " bytes");
  }
  return !out.empty();
}

std::string dims_text(const std::array<std::int64_t, 3>& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

void check_dims(const std::string& path, const std::array<std::int64_t, 3>& dims, std::int64_t frames) {
  double count = static_cast<double>(frames);
  for (const std::int64_t d : dims) {
    if (d < 1) fail(path, "the dimensions " + dims_text(dims) + " are not all positive");
    count *= static_cast<double>(d);
  }
  if (count / static_cast<double>(frames) > static_cast<double>(volume::kMaxVoxels))
    fail(path, "the volume of " + dims_text(dims) + " voxels is larger than the " + std::to_string(volume::kMaxVoxels) +
                   " voxels this program reads");
}

void check_spacing(const std::string& path, const std::array<double, 3>& s) {
  for (const double x : s)
    if (!(std::isfinite(x) && x > 0 && x < 1e300))
      fail(path, "the voxel spacing " + format_double(s[0]) + " " + format_double(s[1]) + " " + format_double(s[2]) +
                     " is not positive and finite (--spacing overrides it)");
}

void read_voxels(Input& in, Volume& v, bool big_endian) {
  const std::uint64_t want = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  const auto short_by = [&](std::uint64_t have) {
    fail(in.path(),
         "the data is truncated: the header declares " + dims_text(v.dims) + " voxels of " + type_words(v.type) + " (" +
             std::to_string(want) + " bytes) but the file holds " + std::to_string(have) + " bytes of voxel data",
         0, static_cast<std::int64_t>(in.offset()));
  };
  if (const auto left = in.left(); left && *left < want) short_by(*left);
  v.bytes.clear();
  while (v.bytes.size() < want) {
    const std::size_t before = v.bytes.size();
    // Doubling steps from 1 MB: memory follows the data that arrives, not the header's claim.
    const std::uint64_t chunk = std::max<std::uint64_t>(1 << 20, before);
    const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(chunk, want - before));
    v.bytes.resize(before + step);
    const std::size_t got = in.read(v.bytes.data() + before, step);
    if (got < step) short_by(before + got);
  }
  if (big_endian != (std::endian::native == std::endian::big)) swap_bytes(v);
}

// ---- MetaImage and NRRD share: the (optionally compressed) data and the header's numbers ----

void inflate_voxels(const std::string& path, const std::string& compressed, Volume& v, bool big_endian) {
  const std::uint64_t want = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) fail(path, "zlib cannot start");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, inflateEnd);
  v.bytes.clear();
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(compressed.size(), std::numeric_limits<uInt>::max()));
  std::size_t fed = z.avail_in;
  int status = Z_OK;
  while (v.bytes.size() < want && status != Z_STREAM_END) {
    const std::size_t before = v.bytes.size();
    const std::uint64_t chunk = std::max<std::uint64_t>(1 << 20, before);  // doubling, as read_voxels
    const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(chunk, want - before));
    v.bytes.resize(before + step);
    z.next_out = v.bytes.data() + before;
    z.avail_out = static_cast<uInt>(step);
    while (z.avail_out > 0) {
      if (z.avail_in == 0 && fed < compressed.size()) {
        z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data() + fed));
        z.avail_in =
            static_cast<uInt>(std::min<std::size_t>(compressed.size() - fed, std::numeric_limits<uInt>::max()));
        fed += z.avail_in;
      }
      status = inflate(&z, Z_NO_FLUSH);
      if (status == Z_STREAM_END) break;
      if (status != Z_OK)
        fail(path, std::string("the compressed voxel data is damaged (") + (z.msg ? z.msg : "zlib error") + ")");
      if (z.avail_in == 0 && fed >= compressed.size()) break;
    }
    v.bytes.resize(before + step - z.avail_out);
    if (v.bytes.size() < before + step) break;
  }
  if (v.bytes.size() < want)
    fail(path, "the compressed data is truncated: the header declares " + dims_text(v.dims) + " voxels of " +
                   type_words(v.type) + " (" + std::to_string(want) + " bytes) but it holds " +
                   std::to_string(v.bytes.size()));
  if (big_endian != (std::endian::native == std::endian::big)) swap_bytes(v);
}

std::string rest_of(Input& in, std::uint64_t limit) {
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t got = in.read(buffer, sizeof buffer);
    if (got == 0) break;
    out.append(buffer, got);
    if (out.size() > limit) break;
  }
  return out;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::int64_t whole_number(const std::string& path, const std::string& key, const std::string& value, double x,
                          double lo, double hi) {
  if (!(x >= lo && x <= hi && x == std::floor(x)))
    fail(path, key + " = " + value + ": a whole number from " + std::to_string(static_cast<std::int64_t>(lo)) + " to " +
                   std::to_string(static_cast<std::int64_t>(hi)) + " expected");
  return static_cast<std::int64_t>(x);
}

}  // namespace amesh::io::detail
