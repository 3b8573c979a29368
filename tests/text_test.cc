#include "io/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tdoa::io {
namespace {

TEST(Utf8, AcceptsValidAndFindsInvalid) {
  EXPECT_FALSE(find_invalid_utf8("plain ascii"));
  EXPECT_FALSE(find_invalid_utf8("Mikrofon Süd, 東"));
  EXPECT_EQ(find_invalid_utf8("ab\xff"), 2u);
  EXPECT_EQ(find_invalid_utf8("ab\xc3"), 2u);           // truncated
  EXPECT_EQ(find_invalid_utf8("\xc0\xaf"), 0u);         // overlong
  EXPECT_EQ(find_invalid_utf8("x\xed\xa0\x80"), 1u);    // surrogate
}

TEST(Columns, CountCodePoints) {
  EXPECT_EQ(column_of("abc", 0), 1);
  EXPECT_EQ(column_of("äbc", 2), 2);  // 'ä' is two bytes, one column
  EXPECT_EQ(line_and_column("a\nbc\nd", 3), (std::pair<int, int>{2, 2}));
}

TEST(Numbers, ParseFiniteDecimals) {
  std::string reason;
  EXPECT_EQ(*parse_finite_number(" 1.5 ", &reason), 1.5);
  EXPECT_EQ(*parse_finite_number("+2e-3", &reason), 2e-3);
  EXPECT_EQ(*parse_finite_number("-0.25", &reason), -0.25);
  EXPECT_FALSE(parse_finite_number("abc", &reason));
  EXPECT_NE(reason.find("not a number"), std::string::npos);
  EXPECT_FALSE(parse_finite_number("1.5x", &reason));
  EXPECT_FALSE(parse_finite_number("", &reason));
  EXPECT_FALSE(parse_finite_number("inf", &reason));
  EXPECT_NE(reason.find("not finite"), std::string::npos);
  EXPECT_FALSE(parse_finite_number("1e999", &reason));
  EXPECT_NE(reason.find("range"), std::string::npos);
  EXPECT_FALSE(parse_finite_number("0,125", &reason));
  EXPECT_NE(reason.find("'.'"), std::string::npos);
}

TEST(Numbers, FormatRoundTripsExactly) {
  for (const double v : {0.1, 1.0 / 3, 1e-300, 123456789.123456789, -2.5e17, 0.0}) {
    std::string reason;
    EXPECT_EQ(*parse_finite_number(format_number(v), &reason), v);
  }
  EXPECT_EQ(format_number(0.25), "0.25");
}

TEST(Suggestions, FindTyposOnly) {
  const std::vector<std::string> keys = {"speed", "unit", "sample_rate", "extent"};
  EXPECT_EQ(closest_match("sped", keys), "speed");
  EXPECT_EQ(closest_match("SPEED", keys), "speed");
  EXPECT_EQ(closest_match("samplerate", keys), "sample_rate");
  EXPECT_EQ(closest_match("extend", keys), "extent");
  EXPECT_FALSE(closest_match("temperature", keys));
}

}  // namespace
}  // namespace tdoa::io
