#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpos/rsi/robot_packet.hpp"
#include "rob_packet.hpp"

namespace mpos::cellsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kAk{"AK.A1", "AK.A2", "AK.A3", "AK.A4"};

PoseVector pose(double x, double y, double z, double a, double b, double c) {
  PoseVector p;
  p << x, y, z, a, b, c;
  return p;
}

std::string format(const RobPacketWriter& w, const RobValues& v) {
  std::array<char, 4096> buf{};
  const std::size_t n = w.format(v, buf.data(), buf.size());
  return {buf.data(), n};
}

TEST(RobPacket, LooksLikeTheCaptureAndParsesWithMposdsParser) {
  const RobPacketWriter w(kAk, "In.i1");
  const std::array<double, 4> s{61.25, 80.0, 70.12345, 55.5};
  RobValues v;
  v.ipoc = 5490270;
  v.rist = pose(1000.5, -0.25, 800.0, 0.001, 0.0, -0.00004);
  v.rsol = pose(1000.0, 0.0, 800.0, 0.0, 0.0, 0.0);
  v.delay = 3;
  v.sensors = s;
  v.request = 1;
  const std::string text = format(w, v);
  EXPECT_EQ(text,
            "<Rob Type=\"KUKA\"><RIst X=\"1000.5000\" Y=\"-0.2500\" Z=\"800.0000\" A=\"0.0010\" "
            "B=\"0.0000\" C=\"0.0000\"/><RSol X=\"1000.0000\" Y=\"0.0000\" Z=\"800.0000\" "
            "A=\"0.0000\" B=\"0.0000\" C=\"0.0000\"/><Delay D=\"3\"/><AK A1=\"61.2500\" "
            "A2=\"80.0000\" A3=\"70.1235\" A4=\"55.5000\"/><In i1=\"1\"/>"
            "<IPOC>5490270</IPOC></Rob>\n");

  rsi::RobotPacket p;
  ASSERT_EQ(rsi::parse_robot_packet(text, w.tags(), p), rsi::ParseResult::ok);
  EXPECT_EQ(p.ipoc, 5490270U);
  EXPECT_TRUE(p.has_rist);
  EXPECT_TRUE(p.has_rsol);
  EXPECT_DOUBLE_EQ(p.rist[0], 1000.5);
  EXPECT_DOUBLE_EQ(p.rsol[2], 800.0);
  EXPECT_EQ(p.delay, 3);
  EXPECT_EQ(p.type.view(), "KUKA");
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_TRUE(p.has_tag(i)) << i;
  }
  EXPECT_DOUBLE_EQ(p.tag_values[2], 70.1235);
  EXPECT_DOUBLE_EQ(p.tag_values[4], 1.0);
}

TEST(RobPacket, ANaNReadingLeavesItsTagOut) {
  const RobPacketWriter w(kAk, "In.i1");
  std::array<double, 4> s{61.25, kNaN, 70.0, 55.5};
  RobValues v;
  v.ipoc = 8;
  v.sensors = s;
  std::string text = format(w, v);
  EXPECT_NE(text.find("<AK A1=\"61.2500\" A3=\"70.0000\" A4=\"55.5000\"/>"), std::string::npos)
      << text;
  rsi::RobotPacket p;
  ASSERT_EQ(rsi::parse_robot_packet(text, w.tags(), p), rsi::ParseResult::ok);
  EXPECT_TRUE(p.has_tag(0));
  EXPECT_FALSE(p.has_tag(1));
  EXPECT_TRUE(p.has_tag(3));

  s.fill(kNaN);  // no attribute left: no element either
  text = format(w, v);
  EXPECT_EQ(text.find("<AK"), std::string::npos) << text;
  ASSERT_EQ(rsi::parse_robot_packet(text, w.tags(), p), rsi::ParseResult::ok);
  EXPECT_FALSE(p.has_tag(0));
  EXPECT_TRUE(p.has_tag(4));  // the request is always there
}

TEST(RobPacket, TextTagsAndSharedGroupsAreWrittenAsTheConfigMapsThem) {
  const std::vector<std::string> tags{"AK.A1", "DiL", "AK.A2"};
  const RobPacketWriter w(tags, "AK.A5");
  const std::array<double, 3> s{1.0, 2.5, -3.0};
  RobValues v;
  v.ipoc = 4;
  v.sensors = s;
  const std::string text = format(w, v);
  EXPECT_NE(text.find("<AK A1=\"1.0000\" A2=\"-3.0000\" A5=\"0\"/><DiL>2.5000</DiL><IPOC>"),
            std::string::npos)
      << text;
  rsi::RobotPacket p;
  ASSERT_EQ(rsi::parse_robot_packet(text, w.tags(), p), rsi::ParseResult::ok);
  EXPECT_DOUBLE_EQ(p.tag_values[1], 2.5);
  EXPECT_EQ(w.sensor_tag_count(), 3U);
  EXPECT_TRUE(w.has_request());
}

TEST(RobPacket, WithoutSensorValuesOnlyTheRequestIsSent) {
  const RobPacketWriter w(std::vector<std::string>{}, "In.i1");
  RobValues v;
  v.ipoc = 12;
  v.request = 0;
  const std::string text = format(w, v);
  EXPECT_NE(text.find("<In i1=\"0\"/><IPOC>12</IPOC>"), std::string::npos) << text;
  const RobPacketWriter none(std::vector<std::string>{}, "");
  EXPECT_EQ(format(none, v).find("<In"), std::string::npos);
}

TEST(RobPacket, RefusesBadTagsSmallBuffersAndWrongCounts) {
  EXPECT_THROW(RobPacketWriter(std::vector<std::string>{"AK.A1", "AK.A1"}, ""),
               std::invalid_argument);
  EXPECT_THROW(RobPacketWriter(std::vector<std::string>{"1bad"}, ""), std::invalid_argument);
  EXPECT_THROW(RobPacketWriter(kAk, "AK"), std::invalid_argument);  // text and group
  const RobPacketWriter w(kAk, "In.i1");
  const std::array<double, 4> s{1, 2, 3, 4};
  RobValues v;
  v.sensors = s;
  std::array<char, 64> small{};
  EXPECT_EQ(w.format(v, small.data(), small.size()), 0U);
  const std::array<double, 3> three{1, 2, 3};
  v.sensors = three;
  std::array<char, 4096> buf{};
  EXPECT_EQ(w.format(v, buf.data(), buf.size()), 0U);
}

}  // namespace
}  // namespace mpos::cellsim
