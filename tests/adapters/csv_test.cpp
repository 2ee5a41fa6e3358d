#include "monorail/adapters/csv.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace monorail::adapters {
namespace {

TEST(SplitFields, CountsEveryFieldAndTrimsBlanks) {
  std::array<std::string_view, 3> fields;
  EXPECT_EQ(splitFields(" 1, 2 ,3", fields), 3u);
  EXPECT_EQ(fields[0], "1");
  EXPECT_EQ(fields[1], "2");
  EXPECT_EQ(fields[2], "3");
  EXPECT_EQ(splitFields("1,2,3,4,5", fields), 5u);  // more than room: counted, not stored
  EXPECT_EQ(splitFields("", fields), 1u);
  EXPECT_EQ(splitFields("1,,3", fields), 3u);
  EXPECT_EQ(fields[1], "");
}

TEST(ParseFiniteDouble, TakesNumbersAndRejectsEverythingElse) {
  EXPECT_EQ(parseFiniteDouble("1.5"), 1.5);
  EXPECT_EQ(parseFiniteDouble("-2e-3"), -2e-3);
  EXPECT_EQ(parseFiniteDouble("+7"), 7.0);
  for (const char* bad :
       {"", "abc", "1.5x", "nan", "NaN", "inf", "-inf", "1e999", "0x10", "1,5", "--1"}) {
    EXPECT_FALSE(parseFiniteDouble(bad)) << bad;
  }
}

TEST(AppendDouble, RoundTripsExactly) {
  for (const double value : {0.1, 1.0 / 3.0, -6.02214076e23, 5e-324, 9.80665, -0.0}) {
    std::string text;
    appendDouble(text, value);
    const auto back = parseFiniteDouble(text);
    ASSERT_TRUE(back) << text;
    EXPECT_EQ(std::signbit(*back), std::signbit(value));
    EXPECT_EQ(*back, value) << text;
  }
}

TEST(AppendSeconds, WritesNanosecondsAsExactDecimalSeconds) {
  const auto text = [](long long t_ns) {
    std::string out;
    appendSecondsFromNanoseconds(out, t_ns);
    return out;
  };
  EXPECT_EQ(text(0), "0");
  EXPECT_EQ(text(3'000'000'000), "3");
  EXPECT_EQ(text(12'340'000'000), "12.34");
  EXPECT_EQ(text(1), "0.000000001");
  EXPECT_EQ(text(-10'000'000), "-0.01");
  EXPECT_EQ(text(std::numeric_limits<long long>::min()), "-9223372036.854775808");
}

TEST(QuoteField, ShortensLongFields) {
  EXPECT_EQ(quoteField("abc"), "'abc'");
  EXPECT_EQ(quoteField(std::string(100, 'x')), "'" + std::string(40, 'x') + "...'");
}

TEST(IsBlankOrComment, SkipsBlankAndHashLines) {
  EXPECT_TRUE(isBlankOrComment(""));
  EXPECT_TRUE(isBlankOrComment("  \t"));
  EXPECT_TRUE(isBlankOrComment("  # note"));
  EXPECT_FALSE(isBlankOrComment("1,2"));
}

}  // namespace
}  // namespace monorail::adapters
