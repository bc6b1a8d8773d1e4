#include "lvsim/io/number.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lvsim {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// Length of the run of digits at s[i...].
std::size_t digits(std::string_view s, std::size_t i) {
  std::size_t n = 0;
  while (i + n < s.size() && isDigit(s[i + n])) ++n;
  return n;
}

// Whether s is exactly the decimal grammar of parseDecimal.
bool decimalSyntax(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t whole = digits(s, i);
  i += whole;
  std::size_t frac = 0;
  if (i < s.size() && s[i] == '.') {
    frac = digits(s, ++i);
    i += frac;
  }
  if (whole + frac == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t e = digits(s, i);
    if (e == 0) return false;
    i += e;
  }
  return i == s.size();
}

}  // namespace

std::optional<double> parseDecimal(std::string_view text, std::string* why) {
  if (text.empty()) {
    *why = "empty field (expected a number)";
    return std::nullopt;
  }
  if (!decimalSyntax(text)) {
    *why = "not a number '" + printable(text) + "'";
    return std::nullopt;
  }
  const std::string s(text);  // strtod needs a terminated string
  errno = 0;
  const double v = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(v)) {  // overflow; an underflow (subnormal or 0) is a finite decimal: accepted
    *why = "number out of range '" + printable(text) + "'";
    return std::nullopt;
  }
  return v;
}

std::optional<double> tomlNumber(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) {
    if (std::isfinite(f->get())) return f->get();
  }
  return std::nullopt;
}

std::optional<std::int64_t> tomlInteger(const toml::node& n, std::int64_t lo, std::int64_t hi) {
  const auto* i = n.as_integer();
  if (!i || i->get() < lo || i->get() > hi) return std::nullopt;
  return i->get();
}

std::string printable(std::string_view text, std::size_t max) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= max) return out + "...";
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace lvsim
