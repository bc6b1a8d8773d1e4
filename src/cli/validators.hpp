#pragma once
// Number checks of command-line options with one-line messages (CLI11's PositiveNumber quotes
// DBL_MAX in 309 digits and lets "nan" through to a cast).
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "lvsim/io/number.hpp"

namespace lvsim {

inline CLI::Validator numberCheck(const char* name, bool (*ok)(double), const char* what) {
  return CLI::Validator(
      [ok, what](std::string& s) -> std::string {
        std::string why;
        const auto v = parseDecimal(s, &why);
        if (!v) return why;
        return ok(*v) ? std::string() : std::string("must be ") + what + ", got " + s;
      },
      name);
}

// > 0 and finite.
inline const CLI::Validator kPositive =
    numberCheck("POSITIVE", [](double v) { return v > 0 && withinMagnitude(v); }, "a positive number");
// >= 0 and finite.
inline const CLI::Validator kNonNegative =
    numberCheck("NONNEGATIVE", [](double v) { return v >= 0 && withinMagnitude(v); }, "a number >= 0");
// Finite.
inline const CLI::Validator kFinite =
    numberCheck("NUMBER", [](double v) { return withinMagnitude(v); }, "a finite number");

}  // namespace lvsim
