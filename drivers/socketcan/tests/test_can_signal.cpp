#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "mpos/socketcan/can_signal.hpp"

namespace mpos::socketcan {
namespace {

TEST(CanSignal, LittleEndianUnsignedWithScaleAndOffset) {
  CanSignalLayout l;
  l.byte_offset = 1;
  l.length = 2;
  l.scale = 0.01;
  l.offset = -5.0;
  const std::array<std::uint8_t, 8> data{0xAA, 0x34, 0x12, 0, 0, 0, 0, 0};
  double v = 0;
  ASSERT_TRUE(decode(l, data, v));
  EXPECT_DOUBLE_EQ(v, 0x1234 * 0.01 - 5.0);
}

TEST(CanSignal, BigEndianSignedIsSignExtended) {
  CanSignalLayout l;
  l.byte_offset = 0;
  l.length = 3;
  l.order = ByteOrder::kBig;
  l.is_signed = true;
  const std::array<std::uint8_t, 3> data{0xFF, 0xFF, 0xFE};  // −2 in 24 bits
  double v = 0;
  ASSERT_TRUE(decode(l, data, v));
  EXPECT_DOUBLE_EQ(v, -2.0);
}

TEST(CanSignal, EightByteFieldsDecodeWholly) {
  CanSignalLayout l;
  l.length = 8;
  l.is_signed = true;
  const std::array<std::uint8_t, 8> data{0, 0, 0, 0, 0, 0, 0, 0x80};
  double v = 0;
  ASSERT_TRUE(decode(l, data, v));
  EXPECT_DOUBLE_EQ(v, -9223372036854775808.0);
}

TEST(CanSignal, AFrameTooShortIsRefused) {
  CanSignalLayout l;
  l.byte_offset = 6;
  l.length = 4;
  const std::array<std::uint8_t, 8> data{};
  double v = 7.0;
  EXPECT_FALSE(decode(l, data, v));
  EXPECT_EQ(v, 7.0);
}

TEST(CanSignal, EncodeThenDecodeRoundTripsToTheResolution) {
  for (ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
    for (bool is_signed : {false, true}) {
      CanSignalLayout l;
      l.byte_offset = 2;
      l.length = 4;
      l.order = order;
      l.is_signed = is_signed;
      l.scale = 0.0001;
      l.offset = is_signed ? 0.0 : 10.0;
      std::array<std::uint8_t, 8> data{};
      for (double value : {12.3456, 99.99994, 10.0}) {
        ASSERT_TRUE(encode(l, value, data));
        double back = 0;
        ASSERT_TRUE(decode(l, data, back));
        EXPECT_NEAR(back, value, 0.5e-4)
            << "order " << static_cast<int>(order) << " signed " << is_signed;
      }
    }
  }
}

TEST(CanSignal, EncodeSaturatesAtTheFieldsRange) {
  CanSignalLayout l;
  l.length = 1;
  l.is_signed = true;
  std::array<std::uint8_t, 1> data{};
  ASSERT_TRUE(encode(l, 1000.0, data));
  EXPECT_EQ(data[0], 0x7F);
  ASSERT_TRUE(encode(l, -1000.0, data));
  EXPECT_EQ(data[0], 0x80);
  l.is_signed = false;
  ASSERT_TRUE(encode(l, -3.0, data));
  EXPECT_EQ(data[0], 0x00);
}

TEST(CanSignal, CheckNamesWhatIsWrong) {
  CanSignalLayout l;
  EXPECT_EQ(check(l), "");
  l.id.value = 0x800;
  EXPECT_NE(check(l).find("11 bits"), std::string::npos);
  l.id.extended = true;
  EXPECT_EQ(check(l), "");
  l.length = 9;
  EXPECT_NE(check(l).find("outside 1..8"), std::string::npos);
  l.length = 8;
  l.byte_offset = 60;
  EXPECT_NE(check(l).find("64-byte"), std::string::npos);
  l.byte_offset = 0;
  l.scale = 0.0;
  EXPECT_NE(check(l).find("scale"), std::string::npos);
}

}  // namespace
}  // namespace mpos::socketcan
