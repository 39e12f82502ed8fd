// Bounds-checked reader of binary data (STL, PLY, legacy VTK): every read names the byte offset
// when the data ends early.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/errors.h"

namespace amesh::io {

class ByteReader {
 public:
  ByteReader(const std::string& path, const std::string& data, std::size_t start)
      : path_(path), data_(data), pos_(start) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - std::min(pos_, data_.size()); }

  template <class T>
  T read(bool big_endian, const char* what) {
    if (remaining() < sizeof(T)) fail(std::string("unexpected end of data, expected ") + what);
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, data_.data() + pos_, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }

  void skip(std::size_t n, const char* what) {
    if (remaining() < n) fail(std::string("unexpected end of data in ") + what);
    pos_ += n;
  }

  // Fails when `count` items of `item_bytes` bytes do not fit in the remaining data.
  void check_count(std::uint64_t count, std::uint64_t item_bytes, const char* what) const {
    if (item_bytes > 0 && count > remaining() / item_bytes) {
      fail("the header claims " + std::to_string(count) + " " + what + " (" + std::to_string(item_bytes) +
           " bytes each), but only " + std::to_string(remaining()) + " bytes follow");
    }
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw ParseError(path_, 0, static_cast<std::int64_t>(pos_), problem);
  }

 private:
  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
};

}  // namespace amesh::io
