// Bad camera configs are refused before any device opens, naming the entry and the value.

#include <gtest/gtest.h>

#include <string>

#include "camera_fixtures.hpp"
#include "mpos/v4l2/camera_config.hpp"

namespace mpos::v4l2 {
namespace {

// The message of the CameraConfigError `config` raises ("" when it is accepted).
std::string refusal(const CameraConfig& config) {
  try {
    validate_camera_config(config);
  } catch (const CameraConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraConfig, TheFixtureIsAccepted) { EXPECT_EQ(refusal(test::three_feature_config()), ""); }

TEST(CameraConfig, RoiOutsideTheImageNamesFeatureAndSizes) {
  CameraConfig c = test::three_feature_config();
  c.features[1].roi = {100, 0, 80, 60};  // reaches column 179 of 160
  const std::string m = refusal(c);
  EXPECT_NE(m.find("features[1] 'edge'"), std::string::npos) << m;
  EXPECT_NE(m.find("80x60+100+0"), std::string::npos) << m;
  EXPECT_NE(m.find("160x120"), std::string::npos) << m;
  c.features[1].roi = {-1, 0, 10, 10};
  EXPECT_NE(refusal(c).find("outside"), std::string::npos);
}

TEST(CameraConfig, ScaleZeroIsRefused) {
  CameraConfig c = test::three_feature_config();
  c.features[0].outputs[1].scale = 0.0;
  const std::string m = refusal(c);
  EXPECT_NE(m.find("features[0] 'spot' output 1"), std::string::npos) << m;
  EXPECT_NE(m.find("scale"), std::string::npos) << m;
}

TEST(CameraConfig, UnknownPixelFormatIsRefusedByName) {
  EXPECT_EQ(parse_pixel_format("GREY", "x"), PixelFormat::kGrey);
  EXPECT_EQ(parse_pixel_format("YUYV", "x"), PixelFormat::kYuyv);
  try {
    parse_pixel_format("MJPG", "camera 'cam': pixel_format");
    FAIL() << "MJPG accepted";
  } catch (const CameraConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera 'cam': pixel_format"), std::string::npos) << m;
    EXPECT_NE(m.find("'MJPG'"), std::string::npos) << m;
  }
}

TEST(CameraConfig, OtherMistakes) {
  CameraConfig c = test::three_feature_config();
  c.features[2].outputs[0].frame_index = 0;  // the blob's slot
  EXPECT_NE(refusal(c).find("already used"), std::string::npos);

  c = test::three_feature_config();
  c.features[1].outputs[1] = {true, 9, 1.0, 0.0};  // an edge has one value
  EXPECT_NE(refusal(c).find("only 1 output"), std::string::npos);

  c = test::three_feature_config();
  c.features[0].threshold = 300;
  EXPECT_NE(refusal(c).find("threshold"), std::string::npos);

  c = test::three_feature_config();
  c.features.clear();
  EXPECT_NE(refusal(c).find("features"), std::string::npos);

  c = test::three_feature_config();
  c.capture.buffers = 1;
  EXPECT_NE(refusal(c).find("buffers 1"), std::string::npos);

  c = test::three_feature_config();
  c.features[1].roi = {80, 0, 3, 60};  // 3 px along the scan axis
  EXPECT_NE(refusal(c).find("at least 5"), std::string::npos);

  c = test::three_feature_config();
  c.features[0].outputs = {};
  EXPECT_NE(refusal(c).find("feeds no signal"), std::string::npos);
}

}  // namespace
}  // namespace mpos::v4l2
