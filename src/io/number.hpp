#pragma once
// The one checked number parser of the input readers (TOML values and CSV fields): a value is
// finite, in range, integer-exact where an integer is meant, and the whole field is consumed.
// Subnormal numbers are accepted (they are finite decimals); hexadecimal, "inf", "nan", a trailing
// unit ("50s") or a second exponent ("3.5e4.2") are not.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>

namespace lvsim {

// Every number of an input file (SI or not) lies within +-kMaxMagnitude: the largest physical
// inputs are ~1e12 (EI in N m^2), and a value such as x_cp = 1e300 would overflow the products of
// the Section 2 coefficients to inf (then NaN) without an error.
constexpr double kMaxMagnitude = 1e15;
constexpr const char* kMaxMagnitudeText = "1e15";
inline bool withinMagnitude(double v) { return v >= -kMaxMagnitude && v <= kMaxMagnitude; }

// A decimal number: [+-] digits [. digits] [e|E [+-] digits] (at least one digit before the
// exponent), the whole of `text`, no blanks. On failure returns nullopt and sets *why.
std::optional<double> parseDecimal(std::string_view text, std::string* why);

// A TOML integer or float node as a double (an integer above 2^53 is rounded to the nearest
// double, as a float literal would be); nullopt when the node is no number or not finite.
std::optional<double> tomlNumber(const toml::node& n);

// A TOML integer node in [lo, hi]; nullopt otherwise (no truncation: 4294967300 is not 4).
std::optional<std::int64_t> tomlInteger(const toml::node& n, std::int64_t lo, std::int64_t hi);

// A field text made safe for a one-line message: control and non-ASCII bytes as \xHH, cut to
// `max` characters with "..." (a binary file is never echoed raw).
std::string printable(std::string_view text, std::size_t max = 40);

}  // namespace lvsim
