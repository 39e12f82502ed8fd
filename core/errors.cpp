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

}  // namespace

ParseError::ParseError(std::string file, std::int64_t line, std::int64_t byte_offset, const std::string& problem)
    : Error(compose(file, line, byte_offset, problem)),
      file_(std::move(file)),
      line_(line),
      byte_offset_(byte_offset),
      problem_(problem) {}

}  // namespace amesh
