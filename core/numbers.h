// Numbers as the front ends read them (the CLI's options, Python's arguments, the studio's
// fields), one parser and one range check for all: plain decimal or exponent notation only (no
// hex, no inf or nan, no trailing text), whole numbers where a count is meant ("3.5" and "1e-320"
// are refused, not truncated), and bounds printed short ("at most 1e+308", not 309 digits).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace amesh {

// A finite number; InvalidArgumentError "`what` needs a number, not 'TEXT'" otherwise.
double parse_real(std::string_view text, const std::string& what);
// A whole number ("12", "1e6"); InvalidArgumentError for fractions, overflow and non-numbers.
std::int64_t parse_whole(std::string_view text, const std::string& what);

// min <= x <= max (a NaN is out of every range); InvalidArgumentError "`what` must be between MIN
// and MAX, not X" otherwise.
void check_range(double x, double min, double max, const std::string& what);
// min < x <= max.
void check_above(double x, double min, double max, const std::string& what);

// A number in the shortest text that reads back as it: 0.1, 50000000, 1e+308.
std::string number_text(double x);

}  // namespace amesh
