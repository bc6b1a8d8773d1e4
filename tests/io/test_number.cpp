// The checked number parser of the input readers (io/number.hpp): the whole field, decimal only,
// finite, subnormals accepted; TOML integers exact and in range; messages printable on one line.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lvsim/io/number.hpp"

namespace lvsim {
namespace {

std::optional<double> parse(const std::string& s, std::string* why = nullptr) {
  std::string w;
  const auto v = parseDecimal(s, &w);
  if (why) *why = w;
  return v;
}

TEST(Number, AcceptsDecimalForms) {
  for (const auto& [text, value] : std::vector<std::pair<std::string, double>>{
           {"0", 0.0}, {"-0.5", -0.5}, {"+3", 3.0}, {".25", 0.25}, {"7.", 7.0}, {"1e3", 1000.0},
           {"2.5E-2", 0.025}, {"35000", 35000.0}})
    EXPECT_EQ(parse(text), value) << text;
}

TEST(Number, AcceptsSubnormalsAndUnderflow) {
  // The smallest subnormal and a mid-range one are finite decimals; strtod's ERANGE is not an error.
  EXPECT_EQ(parse("4.9406564584124654e-324"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parse("1e-310"), 1e-310);
  EXPECT_EQ(parse("1e-400"), 0.0);  // rounds to zero, as a decimal literal does
}

TEST(Number, RejectsEverythingElseWithTheFieldQuoted) {
  for (const std::string text : {"35000xyz", "50s", "0x10", "3.5e4.2", "1e5+3", "nan", "inf", "-inf", " 1", "1 ",
                                 "1,5", "e5", ".", "-", "1e", "1e+", "--1", "1..2", "0b101"}) {
    std::string why;
    EXPECT_FALSE(parse(text, &why)) << text;
    EXPECT_EQ(why, "not a number '" + printable(text) + "'") << text;
  }
  std::string why;
  EXPECT_FALSE(parse("", &why));
  EXPECT_EQ(why, "empty field (expected a number)");
  EXPECT_FALSE(parse("1e400", &why));
  EXPECT_EQ(why, "number out of range '1e400'");
}

TEST(Number, PrintableEscapesControlBytesAndCuts) {
  EXPECT_EQ(printable(std::string("a\nb\0c\x1b\xff", 7)), "a\\x0Ab\\x00c\\x1B\\xFF");
  EXPECT_EQ(printable(std::string(100, 'x'), 10), std::string(10, 'x') + "...");
}

TEST(Number, TomlIntegersAreExactAndInRange) {
  const toml::table t = toml::parse("a = 4294967300\nb = 9007199254740993\nc = 4\nd = 4.0\ne = nan\nf = 1e300\n");
  EXPECT_FALSE(tomlInteger(*t.get("a"), 1, 64));  // not truncated to 4
  EXPECT_EQ(tomlInteger(*t.get("a"), 0, std::numeric_limits<std::int64_t>::max()), 4294967300);
  EXPECT_FALSE(tomlInteger(*t.get("d"), 1, 64));  // a float is not an integer
  EXPECT_EQ(tomlInteger(*t.get("c"), 1, 64), 4);
  // Integers above 2^53 are numbers (rounded to the nearest double), not an empty optional.
  EXPECT_EQ(tomlNumber(*t.get("b")), 9007199254740992.0);
  EXPECT_FALSE(tomlNumber(*t.get("e")));
  EXPECT_EQ(tomlNumber(*t.get("f")), 1e300);  // finite; the readers' magnitude bound rejects it
  EXPECT_FALSE(withinMagnitude(1e300));
  EXPECT_TRUE(withinMagnitude(-kMaxMagnitude));
}

}  // namespace
}  // namespace lvsim
