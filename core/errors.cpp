#include "core/errors.h"

namespace amesh {
namespace {

std::string compose(const std::string& file, std::int64_t line, std::int64_t byte_offset, const std::string& problem) {
  std::string where = file;
  if (line > 0) {
    where += ":" + std::to_string(line);
  } else if (byte_offset >= 0) {
    where += ": byte " + std::to_string(byte_offset);
  }
  return where + ": " + problem;
}

std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\n' && c != '\t') || byte == 0x7f) {
      static const char digits[] = "0123456789abcdef";
      out += "\\x";
      out += digits[byte >> 4];
      out += digits[byte & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

Error::Error(const std::string& what, Remedy remedy) : std::runtime_error(printable(what)), remedy_(remedy) {}

ParseError::ParseError(std::string file, std::int64_t line, std::int64_t byte_offset, const std::string& problem)
    : Error(compose(file, line, byte_offset, problem)),
      file_(std::move(file)),
      line_(line),
      byte_offset_(byte_offset),
      problem_(problem) {}

}  // namespace amesh
