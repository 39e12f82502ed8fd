// The pieces the 3D image readers share (internal to core/io): the byte source, the checks of a
// header, the reading of raw and compressed voxels, and each format's reader (volume_<format>.cpp).
#pragma once

#include <zlib.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/text_reader.h"
#include "core/io/volume_io.h"

namespace amesh::io::detail {

using volume::Volume;
using volume::VoxelType;

// (lower: text_reader.h's.)
std::string trim(const std::string& s);
bool ends_with(const std::string& s, const std::string& tail);
// A ParseError naming the file (and the line or byte offset when known).
[[noreturn]] void fail(const std::string& path, const std::string& problem, std::int64_t line = 0,
                       std::int64_t offset = -1);

// The file's bytes in order, gzip-decompressed when the file is gzip (zlib's gzread passes other
// files through).
class Input {
 public:
  explicit Input(const std::string& path);
  ~Input();
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  // Up to n bytes; fewer only at the end of the data.
  std::size_t read(void* to, std::size_t n);
  // Skips n bytes; false when the data ends first.
  bool skip(std::uint64_t n);
  // A line of text (without its newline), at most `limit` bytes; false at the end of the data.
  bool line(std::string& out, std::size_t limit = 1 << 16);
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

std::string dims_text(const std::array<std::int64_t, 3>& d);
// Checks the declared size against kMaxVoxels before anything is allocated.
void check_dims(const std::string& path, const std::array<std::int64_t, 3>& dims, std::int64_t frames = 1);
void check_spacing(const std::string& path, const std::array<double, 3>& s);

// Reads the voxels that follow in `in`: exactly voxel_count * width bytes; the store grows as the
// data arrives, so a header that claims more than the file holds costs no more memory than the
// file's data.
void read_voxels(Input& in, Volume& v, bool big_endian);
// Inflates zlib or gzip data (`compressed`) into exactly the volume's bytes.
void inflate_voxels(const std::string& path, const std::string& compressed, Volume& v, bool big_endian);
// The rest of `in` as bytes (compressed data), at most `limit`.
std::string rest_of(Input& in, std::uint64_t limit);

// Header values: the words of a value, N numbers, a whole number.
std::vector<std::string> words(const std::string& s);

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
                          double lo, double hi);

// The readers, one file each: volume_inr.cpp, volume_nifti.cpp, volume_metaimage.cpp, volume_nrrd.cpp;
// volume_slices.cpp reads a folder of 2D slices and the pages of a multi-page TIFF.
Volume read_inr(Input& in, const VolumeReadOptions& options);
Volume read_nifti(Input& in, const VolumeReadOptions& options);
Volume read_metaimage(Input& in, const VolumeReadOptions& options);
Volume read_nrrd(Input& in, const VolumeReadOptions& options);
Volume read_slices(const std::string& folder, const VolumeReadOptions& options);
Volume read_pages(const std::string& path, const VolumeReadOptions& options);

}  // namespace amesh::io::detail
