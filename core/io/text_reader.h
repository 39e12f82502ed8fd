// Tokenising reader over a whole file in memory, for the ASCII mesh formats. Tracks the line of
// every token so that every error names file and line; numbers are checked (finite, in range);
// header counts are checked against the bytes left so that an absurd count never allocates.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace amesh::io {

// Throws FileError unless `path` names an existing regular file (symlinks followed): "no such
// file", "is a directory", or "is not a regular file" for a device, pipe or socket, which a
// reader would otherwise read until memory runs out (/dev/zero) or wait on forever (a FIFO).
// `kind` names what the file should be ("a mesh file", "an image").
void require_regular_file(const std::string& path, const char* kind);

class TextReader {
 public:
  // Reads the whole file; throws FileError when it cannot be opened, ParseError when empty.
  explicit TextReader(const std::string& path);
  // Parses `contents` as if it were the file `name`.
  TextReader(std::string name, std::string contents);

  const std::string& path() const { return path_; }
  const std::string& contents() const { return data_; }
  std::size_t size() const { return data_.size(); }
  std::size_t position() const { return pos_; }
  void set_position(std::size_t pos, std::int64_t line);

  // Lines starting (after blanks) with this character are comments; 0 disables.
  void set_comment(char c) { comment_ = c; }

  // True when only blanks and comments remain.
  bool at_end();
  // Next whitespace-separated token; fails with "unexpected end of file, expected <what>".
  std::string_view token(const char* what);
  // Next token without consuming it ("" at the end).
  std::string_view peek();
  std::int64_t integer(const char* what, std::int64_t min = INT64_MIN, std::int64_t max = INT64_MAX);
  // A finite floating-point number.
  double real(const char* what);
  // The token must equal `word` (case-insensitive).
  void expect(std::string_view word);

  // Line-oriented access: the next line without its end-of-line characters; false at the end.
  bool next_line(std::string_view& line);
  // True when another token follows on the current line (before its end or a comment).
  bool more_on_line() const;
  // Skips the rest of the current line (after the last token).
  void skip_line();

  // Line of the last token (1-based).
  std::int64_t line() const { return token_line_; }
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void fail_at_line(std::int64_t line, const std::string& problem) const;

  // Fails when `count` items of at least `min_bytes` bytes each cannot fit in the rest of the
  // file (or count is negative): the guard against absurd header counts.
  void check_count(std::int64_t count, std::int64_t min_bytes, const char* what) const;

 private:
  void skip_blanks();
  std::string path_;
  std::string data_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;        // line at pos_
  std::int64_t token_line_ = 1;  // line of the last token
  char comment_ = 0;
};

// Case-insensitive equality of ASCII words.
bool iequals(std::string_view a, std::string_view b);
// Lower-case copy.
std::string lower(std::string_view s);
// Splits a line at blanks.
std::size_t split_blanks(std::string_view line, std::string_view* out, std::size_t max);

}  // namespace amesh::io
