// Typed errors of the core and I/O libraries. Every message names what a user can act on:
// the file and line (or byte offset) for input errors, the offending cell for mesh errors.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace amesh {

// What a user can do about an error, named without a front end's words: the core's message says
// what is wrong, and each front end (CLI flags, studio dialogs, Python arguments) turns the remedy
// into advice in its own terms (see remedy_advice in cli/, app/ and python/).
enum class Remedy : std::uint8_t {
  None,
  RaiseCellBudget,  // the result would pass the cell budget: loosen the bounds or raise it
  PlainDelaunay,    // a PLC without facets can only be triangulated as plain Delaunay
  ColourByQuality,  // the mesh has no colours to draw: colour by quality instead
  TetrahedraliseB,  // the collision's mesh B must fill its space: tetrahedralise it first
};

// Base of every error the libraries throw on purpose.
// Its message is printable whatever a file held: control bytes (a NUL that would cut the text
// short in C strings, escape sequences, carriage returns) become \xNN; newlines and tabs stay.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, Remedy remedy = Remedy::None);
  explicit Error(const char* what, Remedy remedy = Remedy::None) : Error(std::string(what), remedy) {}
  Remedy remedy() const { return remedy_; }

 private:
  Remedy remedy_ = Remedy::None;
};

// A file could not be read or parsed. line is 1-based (0: unknown); byte_offset is used for
// binary formats (-1: unknown).
class ParseError : public Error {
 public:
  ParseError(std::string file, std::int64_t line, std::int64_t byte_offset, const std::string& problem);
  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  std::int64_t byte_offset() const { return byte_offset_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::int64_t byte_offset_;
  std::string problem_;
};

// A file could not be opened or written.
class FileError : public Error {
 public:
  using Error::Error;
};

// A mesh violates an invariant an algorithm needs (index out of range, wrong cell dimension, ...).
class InvalidMeshError : public Error {
 public:
  using Error::Error;
};

// A caller asked for something that is not offered (unknown measure, unknown format, ...).
class InvalidArgumentError : public Error {
 public:
  using Error::Error;
};

}  // namespace amesh
