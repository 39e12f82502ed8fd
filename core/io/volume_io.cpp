#include "core/io/volume_io.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/output_file.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace fs = std::filesystem;
using volume::Volume;
using volume::VoxelType;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, const std::string& problem, std::int64_t line = 0,
                       std::int64_t offset = -1) {
  throw ParseError(path, line, offset, problem);
}

// The file's bytes in order, gzip-decompressed when the file is gzip (zlib's gzread passes other
// files through).
class Input {
 public:
  explicit Input(const std::string& path) : path_(path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw FileError(path + ": is a directory");
    file_ = gzopen(path.c_str(), "rb");
    if (!file_) throw FileError(path + ": cannot open (" + std::string(std::strerror(errno)) + ")");
    gzbuffer(file_, 1 << 17);
    const auto size = fs::file_size(path, ec);
    if (!ec) file_size_ = size;
  }
  ~Input() {
    if (file_) gzclose(file_);
  }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  // Up to n bytes; fewer only at the end of the data.
  std::size_t read(void* to, std::size_t n) {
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
  // Skips n bytes; false when the data ends first.
  bool skip(std::uint64_t n) {
    std::vector<char> scratch(1 << 16);
    while (n > 0) {
      const std::size_t m = read(scratch.data(), static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size())));
      if (m == 0) return false;
      n -= m;
    }
    return true;
  }
  // A line of text (without its newline), at most `limit` bytes; false at the end of the data.
  bool line(std::string& out, std::size_t limit = 1 << 16) {
    out.clear();
    char c = 0;
    while (read(&c, 1) == 1) {
      if (c == '\n') return true;
      out += c;
      if (out.size() > limit) fail(path_, "a header line is longer than " + std::to_string(limit) + " bytes");
    }
    return !out.empty();
  }
  bool compressed() const { return gzdirect(file_) == 0; }
  // The bytes left when the file is not compressed (unknown otherwise).
  std::optional<std::uint64_t> left() const {
    if (compressed() || !file_size_) return std::nullopt;
    return *file_size_ >= offset_ ? *file_size_ - offset_ : 0;
  }
  std::uint64_t offset() const { return offset_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  gzFile file_ = nullptr;
  std::uint64_t offset_ = 0;
  std::optional<std::uint64_t> file_size_;
};

std::string type_words(VoxelType t) { return std::string(volume::voxel_type_name(t)); }

std::string dims_text(const std::array<std::int64_t, 3>& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

// Checks the declared size against kMaxVoxels before anything is allocated.
void check_dims(const std::string& path, const std::array<std::int64_t, 3>& dims, std::int64_t frames = 1) {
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

void swap_bytes(Volume& v) {
  const std::size_t w = volume::voxel_bytes(v.type);
  if (w == 1) return;
  for (std::size_t i = 0; i < v.bytes.size(); i += w)
    std::reverse(v.bytes.begin() + static_cast<std::ptrdiff_t>(i),
                 v.bytes.begin() + static_cast<std::ptrdiff_t>(i + w));
}

// Reads the voxels that follow in `in`: exactly voxel_count * width bytes; the store grows as the
// data arrives, so a header that claims more than the file holds costs no more memory than the
// file's data.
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

// ---- INRIMAGE-4 ----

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

// ---- NIfTI-1 ----

template <class T>
T field(const unsigned char* h, std::size_t at, bool swap) {
  T v;
  std::memcpy(&v, h + at, sizeof(T));
  if (swap) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof(T));
  }
  return v;
}

Volume read_nifti(Input& in, const VolumeReadOptions& options) {
  const std::string& path = in.path();
  unsigned char h[348];
  if (in.read(h, sizeof h) != sizeof h) fail(path, "the NIfTI header is truncated (348 bytes needed)");
  bool swap = false;
  if (field<std::int32_t>(h, 0, false) != 348) {
    if (field<std::int32_t>(h, 0, true) != 348) fail(path, "not a NIfTI-1 file (sizeof_hdr is not 348)");
    swap = true;
  }
  const std::string magic(reinterpret_cast<const char*>(h + 344), 3);
  if (magic == "ni1")
    fail(path, "a NIfTI header/image pair (.hdr + .img) is not supported: convert it to a single .nii file");
  if (magic != "n+1") fail(path, "not a NIfTI-1 file (no \"n+1\" magic at byte 344)");
  std::int16_t dim[8];
  for (int k = 0; k < 8; ++k) dim[k] = field<std::int16_t>(h, 40 + 2 * static_cast<std::size_t>(k), swap);
  if (dim[0] < 1 || dim[0] > 7)
    fail(path, "dim[0] = " + std::to_string(dim[0]) + " is not a number of dimensions (1..7)");
  Volume v;
  v.source = path;
  v.dims = {dim[1], dim[0] >= 2 ? dim[2] : 1, dim[0] >= 3 ? dim[3] : 1};
  std::int64_t frames = 1;
  for (int k = 4; k <= dim[0]; ++k) {
    if (dim[k] < 1) fail(path, "dim[" + std::to_string(k) + "] = " + std::to_string(dim[k]) + " is not positive");
    frames *= dim[k];
  }
  check_dims(path, v.dims, frames);
  const auto datatype = field<std::int16_t>(h, 70, swap);
  switch (datatype) {
    case 2:
      v.type = VoxelType::U8;
      break;
    case 4:
      v.type = VoxelType::I16;
      break;
    case 8:
      v.type = VoxelType::I32;
      break;
    case 16:
      v.type = VoxelType::F32;
      break;
    case 64:
      v.type = VoxelType::F64;
      break;
    case 256:
      v.type = VoxelType::I8;
      break;
    case 512:
      v.type = VoxelType::U16;
      break;
    case 768:
      v.type = VoxelType::U32;
      break;
    default:
      fail(path, "NIfTI datatype " + std::to_string(datatype) +
                     " is not supported (8/16/32-bit integers, float32 and float64 are; RGB, complex and 64-bit "
                     "integers are not)");
  }
  std::int64_t frame = 0;
  if (frames > 1) {
    if (!options.frame)
      fail(path, "a 4D image with " + std::to_string(frames) + " frames of " + dims_text(v.dims) +
                     " voxels: choose one (--frame N, 0-based)");
    frame = *options.frame;
    if (frame < 0 || frame >= frames)
      fail(path, "frame " + std::to_string(frame) + " does not exist (the image has " + std::to_string(frames) +
                     " frames, 0.." + std::to_string(frames - 1) + ")");
  }
  const std::array<float, 3> pix{field<float>(h, 80, swap), field<float>(h, 84, swap), field<float>(h, 88, swap)};
  for (int k = 0; k < 3; ++k)
    v.spacing[static_cast<std::size_t>(k)] =
        std::abs(pix[static_cast<std::size_t>(k)]) > 0 ? std::abs(pix[static_cast<std::size_t>(k)]) : 1.0;
  if (dim[0] < 3) v.spacing[2] = 1.0;
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  // The voxel-to-world map: the sform (any affine; used when it is a rotation and scaling), else
  // the qform (a quaternion, always rigid), else none (the axes as they are).
  const auto sform = field<std::int16_t>(h, 254, swap), qform = field<std::int16_t>(h, 252, swap);
  bool placed = false;
  if (sform > 0) {
    std::array<double, 9> axes{};  // axis a's world vector: column a of the srow rows
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t a = 0; a < 3; ++a) axes[3 * a + r] = field<float>(h, 280 + 16 * r + 4 * a, swap);
    std::array<double, 3> lengths{};
    try {
      v.direction = volume::direction_from_axes(axes, &lengths);
      if (!options.spacing && dim[0] >= 3) v.spacing = lengths;
      v.origin = {field<float>(h, 280 + 12, swap), field<float>(h, 296 + 12, swap), field<float>(h, 312 + 12, swap)};
      placed = true;
    } catch (const InvalidArgumentError& e) {
      if (!(qform > 0)) fail(path, std::string("the sform's directions ") + e.what());
    }
  }
  if (!placed && qform > 0) {
    const double b = field<float>(h, 256, swap), c = field<float>(h, 260, swap), d = field<float>(h, 264, swap);
    const double qfac = field<float>(h, 76, swap) < 0 ? -1.0 : 1.0;
    if (!std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d) || b * b + c * c + d * d > 1.0 + 1e-6)
      fail(path, "the qform's quaternion (" + format_double(b) + ", " + format_double(c) + ", " + format_double(d) +
                     ") is not a rotation");
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    // The quaternion's rotation matrix (NIfTI-1's formula), the third column times qfac; given
    // here as its columns (each axis' vector).
    const std::array<double, 9> axes{
        a * a + b * b - c * c - d * d, 2 * (b * c + a * d),           2 * (b * d - a * c),
        2 * (b * c - a * d),           a * a + c * c - b * b - d * d, 2 * (c * d + a * b),
        qfac * 2 * (b * d + a * c),    qfac * 2 * (c * d - a * b),    qfac * (a * a + d * d - c * c - b * b)};
    try {
      v.direction = volume::direction_from_axes(axes);
    } catch (const InvalidArgumentError& e) {
      fail(path, std::string("the qform's directions ") + e.what());
    }
    v.origin = {field<float>(h, 268, swap), field<float>(h, 272, swap), field<float>(h, 276, swap)};
  }
  check_spacing(path, v.spacing);
  for (const double o : v.origin)
    if (!std::isfinite(o)) fail(path, "the origin (qoffset or srow) is not finite");
  const float offset = field<float>(h, 108, swap);
  if (!(offset >= 348) || offset > 1e12f) fail(path, "vox_offset " + format_double(offset) + " lies inside the header");
  const std::uint64_t frame_bytes = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  if (!in.skip(static_cast<std::uint64_t>(offset) - 348 + static_cast<std::uint64_t>(frame) * frame_bytes))
    fail(path, "the data is truncated: it ends before the voxels of frame " + std::to_string(frame));
  read_voxels(in, v, swap != (std::endian::native == std::endian::big));
  // Scaled values (scl_slope, scl_inter) become float32, unless the scaling is the identity.
  const float slope = field<float>(h, 112, swap), inter = field<float>(h, 116, swap);
  if (std::isfinite(slope) && std::isfinite(inter) && slope != 0 && !(slope == 1 && inter == 0)) {
    Volume scaled = volume::make_volume(v.dims, VoxelType::F32);
    scaled.spacing = v.spacing;
    scaled.origin = v.origin;
    scaled.source = v.source;
    for (std::size_t i = 0; i < v.voxel_count(); ++i) volume::set_voxel(scaled, i, v.at(i) * slope + inter);
    return scaled;
  }
  return v;
}

// ---- MetaImage and NRRD share: a type name table and the (optionally compressed) data ----

// Inflates zlib or gzip data (`compressed`) into exactly the volume's bytes.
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

// The rest of `in` as bytes (compressed data), at most `limit`.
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

template <std::size_t N>
std::array<double, N> numbers(const std::string& path, const std::string& key, const std::string& value) {
  const auto w = words(value);
  if (w.size() < N) fail(path, key + " = " + value + ": " + std::to_string(N) + " numbers expected");
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    try {
      std::size_t used = 0;
      out[k] = std::stod(w[k], &used);
      if (used != w[k].size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
      fail(path, key + " = " + value + ": \"" + w[k] + "\" is not a number");
    }
  }
  return out;
}

// A header number that must be a whole number in [lo, hi]; checked before it is converted.
std::int64_t whole_number(const std::string& path, const std::string& key, const std::string& value, double x,
                          double lo, double hi) {
  if (!(x >= lo && x <= hi && x == std::floor(x)))
    fail(path, key + " = " + value + ": a whole number from " + std::to_string(static_cast<std::int64_t>(lo)) + " to " +
                   std::to_string(static_cast<std::int64_t>(hi)) + " expected");
  return static_cast<std::int64_t>(x);
}

// ---- MetaImage ----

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
  for (const char* key : {"ElementSpacing", "ElementSize"})
    if (keys.count(key)) {
      if (ndims == 2) {
        const auto s = numbers<2>(path, key, keys[key]);
        v.spacing = {s[0], s[1], 1.0};
      } else {
        v.spacing = numbers<3>(path, key, keys[key]);
      }
      break;
    }
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  for (const char* key : {"Offset", "Origin", "Position"})
    if (keys.count(key)) {
      if (ndims == 2) {
        const auto o = numbers<2>(path, key, keys[key]);
        v.origin = {o[0], o[1], 0.0};
      } else {
        v.origin = numbers<3>(path, key, keys[key]);
      }
      break;
    }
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

// ---- NRRD ----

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

// ---- a folder of 2D slices ----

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

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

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
