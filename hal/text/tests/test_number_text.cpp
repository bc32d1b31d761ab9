// The one number parser and formatter: what is a number, the exact shortest form, fixed
// decimals as the RSI packets carry them, and the fixed-buffer writer.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <string_view>

#include "mpos/text/buffer_writer.hpp"
#include "mpos/text/number_text.hpp"

namespace mpos::text {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

NumberStatus real(std::string_view text, double& v) { return parse_real(text, v); }

std::string shortest(double v) {
  char buf[kShortestChars];
  return {buf, format_shortest(v, buf, sizeof buf)};
}

std::string fixed(double v, int decimals, TrailingZeros z = TrailingZeros::keep) {
  char buf[400];
  return {buf, format_fixed(v, decimals, buf, sizeof buf, z)};
}

std::string significant(double v, int digits) {
  char buf[64];
  return {buf, format_significant(v, digits, buf, sizeof buf)};
}

TEST(ParseReal, TakesTheWholeTrimmedTextAndOneLeadingPlus) {
  double v = 0.0;
  EXPECT_EQ(real("1.5", v), NumberStatus::ok);
  EXPECT_EQ(v, 1.5);
  EXPECT_EQ(real(" \t-2.25e1\r\n", v), NumberStatus::ok);
  EXPECT_EQ(v, -22.5);
  EXPECT_EQ(real("+3", v), NumberStatus::ok);
  EXPECT_EQ(v, 3.0);
  EXPECT_EQ(real(".5", v), NumberStatus::ok);
  EXPECT_EQ(v, 0.5);
  for (const char* bad : {"", " ", "+", "-", "+-1", "++1", "1.5 mm", "1,5", "0x10", "1e", "--1",
                          "1 2", "abc", "\v1"}) {
    v = 7.0;
    EXPECT_EQ(real(bad, v), NumberStatus::not_numeric) << "'" << bad << "'";
    EXPECT_EQ(v, 7.0) << "written on failure: '" << bad << "'";
  }
}

TEST(ParseReal, ReadsNanAndInfinityAsSuchAndRangeErrorsApart) {
  double v = 0.0;
  EXPECT_EQ(real("nan", v), NumberStatus::ok);
  EXPECT_TRUE(std::isnan(v));
  EXPECT_EQ(real("NaN", v), NumberStatus::ok);
  EXPECT_EQ(real("-inf", v), NumberStatus::ok);
  EXPECT_EQ(v, -kInf);
  EXPECT_EQ(real("Infinity", v), NumberStatus::ok);
  EXPECT_EQ(v, kInf);
  EXPECT_EQ(real("1e400", v), NumberStatus::out_of_range);
  EXPECT_EQ(real("-1e400", v), NumberStatus::out_of_range);
  EXPECT_EQ(real("1e-400", v), NumberStatus::out_of_range);  // would read as 0
  EXPECT_EQ(real("1e400x", v), NumberStatus::not_numeric);
  EXPECT_EQ(real("5e-324", v), NumberStatus::ok);  // the smallest denormal
  EXPECT_EQ(v, std::numeric_limits<double>::denorm_min());
}

TEST(ParseInteger, SignedAndUnsigned) {
  std::int64_t s = 0;
  std::uint64_t u = 0;
  EXPECT_EQ(parse_integer(" -42 ", s), NumberStatus::ok);
  EXPECT_EQ(s, -42);
  EXPECT_EQ(parse_integer("+42", u), NumberStatus::ok);
  EXPECT_EQ(u, 42U);
  EXPECT_EQ(parse_integer("18446744073709551615", u), NumberStatus::ok);
  EXPECT_EQ(u, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parse_integer("18446744073709551616", u), NumberStatus::out_of_range);
  EXPECT_EQ(parse_integer("9223372036854775808", s), NumberStatus::out_of_range);
  EXPECT_EQ(parse_integer("-1", u), NumberStatus::not_numeric);
  EXPECT_EQ(parse_integer("1.0", s), NumberStatus::not_numeric);
  EXPECT_EQ(parse_integer("1e3", s), NumberStatus::not_numeric);
  EXPECT_EQ(parse_integer("", s), NumberStatus::not_numeric);
  EXPECT_EQ(parse_integer("+-1", s), NumberStatus::not_numeric);
}

TEST(FormatShortest, IsTheShortestTextThatReadsBackExactly) {
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(1e-7), "1e-07");
  EXPECT_EQ(shortest(1000.0), "1000");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(shortest(-0.0), "-0");
  EXPECT_EQ(shortest(kNan), "nan");
  EXPECT_EQ(shortest(-kNan), "nan");
  EXPECT_EQ(shortest(kInf), "inf");
  EXPECT_EQ(shortest(-kInf), "-inf");
  EXPECT_EQ(shortest(-std::numeric_limits<double>::min()).size(), 24U);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    double v = 0.0;
    const std::uint64_t bits = rng();
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) {
      continue;
    }
    const std::string text = shortest(v);
    ASSERT_FALSE(text.empty());
    ASSERT_LE(text.size(), kShortestChars);
    double back = 0.0;
    ASSERT_EQ(parse_real(text, back), NumberStatus::ok) << text;
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
  }
}

TEST(FormatFixed, RoundsCorrectlyAndWritesZeroWithoutSign) {
  EXPECT_EQ(fixed(1.23456, 4), "1.2346");
  EXPECT_EQ(fixed(-1.5, 4), "-1.5000");
  EXPECT_EQ(fixed(-0.00004, 4), "0.0000");
  EXPECT_EQ(fixed(-0.0, 4), "0.0000");
  EXPECT_EQ(fixed(-0.00005, 4), "-0.0001");  // the double is a little above 5e-5
  EXPECT_EQ(fixed(2.0, 0), "2");
  EXPECT_EQ(fixed(-0.4, 0), "0");
  EXPECT_EQ(fixed(0.125, 6, TrailingZeros::trim), "0.125");
  EXPECT_EQ(fixed(3.0, 6, TrailingZeros::trim), "3");
  EXPECT_EQ(fixed(-1e-9, 6, TrailingZeros::trim), "0");
  EXPECT_EQ(fixed(1e300, 2).size(), 304U);
  EXPECT_EQ(fixed(kNan, 4), "nan");
  EXPECT_EQ(fixed(-kInf, 4), "-inf");
}

TEST(FormatSignificant, IsPrintfG) {
  EXPECT_EQ(significant(123456.0, 3), "1.23e+05");
  EXPECT_EQ(significant(0.000123456, 2), "0.00012");
  EXPECT_EQ(significant(2.5, 5), "2.5");
  EXPECT_EQ(significant(-0.0, 3), "0");
  EXPECT_EQ(significant(kNan, 3), "nan");
}

TEST(Format, ReturnsZeroWhenTheBufferIsTooSmall) {
  char buf[4];
  EXPECT_EQ(format_shortest(12345.0, buf, sizeof buf), 0U);
  EXPECT_EQ(format_shortest(kNan, buf, 2), 0U);
  EXPECT_EQ(format_fixed(1.0, 4, buf, sizeof buf), 0U);
  EXPECT_EQ(format_significant(1.5, 4, buf, 2), 0U);
  EXPECT_EQ(format_shortest(1234.0, buf, sizeof buf), 4U);
}

TEST(BufferWriter, WritesUntilSomethingDoesNotFitThenNothingMore) {
  char buf[16];
  BufferWriter w(buf, sizeof buf);
  w.put("<a x=\"");
  w.put_fixed(-0.00001, 4);
  w.put("\"");
  w.put_integer(std::uint64_t{42});
  EXPECT_EQ(std::string_view(buf, w.size()), "<a x=\"0.0000\"42");
  w.put_integer(-123);  // does not fit
  EXPECT_EQ(w.size(), 0U);
  w.put("");
  EXPECT_EQ(w.size(), 0U);

  BufferWriter exact(buf, 3);
  exact.put_shortest(0.5);
  EXPECT_EQ(std::string_view(buf, exact.size()), "0.5");
}

}  // namespace
}  // namespace mpos::text
