#include "core/io/text_reader.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace amesh::io {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string printable(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 40)) s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (t.size() > 40) s += "...";
  return s;
}

}  // namespace

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::size_t split_blanks(std::string_view line, std::string_view* out, std::size_t max) {
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < line.size() && n < max) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) out[n++] = line.substr(start, i - start);
  }
  return n;
}

void require_regular_file(const std::string& path, const char* kind) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw FileError(path + ": no such file");
  if (ec) throw FileError(path + ": cannot read the file's status: " + ec.message());
  if (status.type() == std::filesystem::file_type::directory) throw FileError(path + ": is a directory, not " + kind);
  if (status.type() != std::filesystem::file_type::regular)
    throw FileError(path + ": is not a regular file (a device, pipe or socket), not " + kind);
}

TextReader::TextReader(const std::string& path) : path_(path) {
  require_regular_file(path, "a readable file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  data_ = std::move(buffer).str();
  if (data_.empty()) throw ParseError(path_, 0, -1, "the file is empty");
}

TextReader::TextReader(std::string name, std::string contents) : path_(std::move(name)), data_(std::move(contents)) {
  if (data_.empty()) throw ParseError(path_, 0, -1, "the file is empty");
}

void TextReader::set_position(std::size_t pos, std::int64_t line) {
  pos_ = pos;
  line_ = line;
  token_line_ = line;
}

void TextReader::skip_blanks() {
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (is_blank(c)) {
      ++pos_;
    } else if (comment_ != 0 && c == comment_) {
      while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

bool TextReader::at_end() {
  skip_blanks();
  return pos_ >= data_.size();
}

std::string_view TextReader::peek() {
  skip_blanks();
  std::size_t end = pos_;
  while (end < data_.size() && !is_blank(data_[end])) ++end;
  return std::string_view(data_).substr(pos_, end - pos_);
}

std::string_view TextReader::token(const char* what) {
  skip_blanks();
  // At the end of the file the error names the line of the last token read.
  if (pos_ >= data_.size()) fail(std::string("unexpected end of file, expected ") + what);
  token_line_ = line_;
  const std::size_t start = pos_;
  while (pos_ < data_.size() && !is_blank(data_[pos_])) ++pos_;
  return std::string_view(data_).substr(start, pos_ - start);
}

std::int64_t TextReader::integer(const char* what, std::int64_t min, std::int64_t max) {
  const std::string_view t = token(what);
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " '" + printable(t) + "' is out of range");
  if (ec != std::errc() || end != t.data() + t.size()) {
    fail(std::string("expected an integer ") + what + ", found '" + printable(t) + "'");
  }
  if (value < min || value > max) {
    fail(std::string(what) + " " + std::to_string(value) + " is out of range [" + std::to_string(min) + ", " +
         std::to_string(max) + "]");
  }
  return value;
}

double TextReader::real(const char* what) {
  const std::string_view t = token(what);
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range)
    fail(std::string(what) + " '" + printable(t) + "' is out of the range of double");
  if (ec != std::errc() || end != s.data() + s.size()) {
    fail(std::string("expected a number for ") + what + ", found '" + printable(t) + "'");
  }
  if (!std::isfinite(value)) fail(std::string(what) + " is not finite ('" + printable(t) + "')");
  return value;
}

void TextReader::expect(std::string_view word) {
  const std::string w(word);
  const std::string_view t = token(w.c_str());
  if (!iequals(t, word)) fail("expected '" + w + "', found '" + printable(t) + "'");
}

bool TextReader::next_line(std::string_view& line) {
  if (pos_ >= data_.size()) return false;
  token_line_ = line_;
  const std::size_t start = pos_;
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  if (pos_ < data_.size()) {
    ++pos_;
    ++line_;
  }
  if (end > start && data_[end - 1] == '\r') --end;
  line = std::string_view(data_).substr(start, end - start);
  return true;
}

bool TextReader::more_on_line() const {
  std::size_t i = pos_;
  while (i < data_.size() && (data_[i] == ' ' || data_[i] == '\t' || data_[i] == '\r')) ++i;
  return i < data_.size() && data_[i] != '\n' && !(comment_ != 0 && data_[i] == comment_);
}

void TextReader::skip_line() {
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  if (pos_ < data_.size()) {
    ++pos_;
    ++line_;
  }
}

void TextReader::fail(const std::string& problem) const { fail_at_line(token_line_, problem); }

void TextReader::fail_at_line(std::int64_t line, const std::string& problem) const {
  throw ParseError(path_, line, -1, problem);
}

void TextReader::check_count(std::int64_t count, std::int64_t min_bytes, const char* what) const {
  if (count < 0) fail(std::string("negative number of ") + what + ": " + std::to_string(count));
  const auto remaining = static_cast<std::int64_t>(data_.size() - std::min(pos_, data_.size()));
  if (min_bytes > 0 && count > remaining / min_bytes + 1) {
    fail("the header claims " + std::to_string(count) + " " + what + ", but only " + std::to_string(remaining) +
         " bytes follow (the file is truncated or the count is wrong)");
  }
}

}  // namespace amesh::io
