#include "core/numbers.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/errors.h"

namespace amesh {

namespace {

std::string quoted(std::string_view text) {
  std::string shown;
  for (const char c : text.substr(0, 40))
    shown += static_cast<unsigned char>(c) >= 0x20 && c != 0x7f ? c : '?';  // (no control bytes echoed)
  return "'" + shown + (text.size() > 40 ? "...'" : "'");
}

}  // namespace

double parse_real(std::string_view text, const std::string& what) {
  double x = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // (from_chars takes no plus sign)
  const auto [stop, ec] = std::from_chars(begin, end, x, std::chars_format::general);
  if (text.empty() || ec != std::errc() || stop != end || !std::isfinite(x))
    throw InvalidArgumentError(what + " needs a number, not " + quoted(text));
  return x;
}

std::int64_t parse_whole(std::string_view text, const std::string& what) {
  double x = 0;
  try {
    x = parse_real(text, what);
  } catch (const InvalidArgumentError&) {
    throw InvalidArgumentError(what + " needs a whole number, not " + quoted(text));
  }
  if (x != std::floor(x) || std::fabs(x) > 9.0e15)
    throw InvalidArgumentError(what + " needs a whole number, not " + quoted(text));
  return static_cast<std::int64_t>(x);
}

void check_range(double x, double min, double max, const std::string& what) {
  if (!(x >= min && x <= max))
    throw InvalidArgumentError(what + " must be between " + number_text(min) + " and " + number_text(max) + ", not " +
                               number_text(x));
}

void check_above(double x, double min, double max, const std::string& what) {
  if (!(x > min && x <= max))
    throw InvalidArgumentError(what + " must be above " + number_text(min) +
                               (std::isfinite(max) ? " and at most " + number_text(max) : std::string()) + ", not " +
                               number_text(x));
}

std::string number_text(double x) {
  if (std::isnan(x)) return "nan";
  char buffer[64];
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", x);
    return buffer;
  }
  // Up to 6 significant digits where they read back as the same number, else the shortest form.
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x) return buffer;
  }
  return buffer;
}

}  // namespace amesh
