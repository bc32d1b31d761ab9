#include <gtest/gtest.h>

#include "config_test_fixture.hpp"
#include "mpos/hal/device_lifecycle.hpp"
#include "mpos/rt/acquisition_stage.hpp"
#include "signal_sources.hpp"

namespace mpos::config {
namespace {

// A robot input tag and one 160x120 camera with a blob, an edge and a gap; `signals` follows.
std::string camera_head(const std::string& control) {
  return control +
         "robot: {input_tags: [AK.A1]}\n"
         "cameras:\n"
         "  - name: cam\n"  // line 4
         "    device: /dev/video7\n"
         "    format: YUYV\n"
         "    width: 160\n"
         "    height: 120\n"
         "    fps: 15\n"
         "    buffers: 6\n"
         "    frame_timeout_ms: 250\n"
         "    features:\n"
         "      - {name: spot, kind: blob, roi: [10, 20, 30, 40], polarity: falling,\n"  // 13
         "         threshold: 90, min_pixels: 7}\n"
         "      - {name: rim, kind: edge, roi: [0, 0, 160, 10], axis: y, min_contrast: 4}\n"  // 15
         "      - {name: slot, kind: gap, roi: [50, 50, 60, 20]}\n"                           // 16
         "signals:\n";  // the first signal is on line 18
}

// The signals using every output of camera_head's features, after an RSI signal.
const std::string kAllOutputs =
    "  - {name: r0, source: rsi, tag: AK.A1}\n"
    "  - {name: gap_c, source: camera, camera: cam, feature: slot, output: centre}\n"
    "  - {name: spot_x, source: camera, camera: cam, feature: spot, output: x, scale: 0.05,\n"
    "     offset: -4, unit: mm}\n"
    "  - {name: spot_y, source: camera, camera: cam, feature: spot, output: y}\n"
    "  - {name: rim_p, source: camera, camera: cam, feature: rim}\n";

class CameraConfigTest : public DaemonConfigTest {
 protected:
  std::string head() const { return camera_head(control()); }
};

TEST_F(CameraConfigTest, ACameraAndItsSignalsMakeTheDriversConfig) {
  const DaemonConfig c = load(head() + kAllOutputs);
  ASSERT_EQ(c.cameras.size(), 1U);
  const v4l2::CameraConfig& cam = c.cameras[0].config;
  EXPECT_EQ(cam.name, "cam");
  EXPECT_EQ(cam.capture.device, "/dev/video7");
  EXPECT_EQ(cam.capture.format, v4l2::PixelFormat::kYuyv);
  EXPECT_EQ(cam.capture.width, 160);
  EXPECT_EQ(cam.capture.height, 120);
  EXPECT_DOUBLE_EQ(cam.capture.fps, 15.0);
  EXPECT_EQ(cam.capture.buffers, 6);
  EXPECT_EQ(cam.capture.frame_timeout_ms, 250);
  EXPECT_NE(c.cameras[0].where.find(":4:"), std::string::npos) << c.cameras[0].where;
  EXPECT_NE(c.cameras[0].where.find("cameras[0] 'cam'"), std::string::npos) << c.cameras[0].where;

  ASSERT_EQ(cam.features.size(), 3U);
  const v4l2::FeatureConfig& spot = cam.features[0];
  EXPECT_EQ(spot.name, "spot");
  EXPECT_EQ(spot.kind, v4l2::FeatureKind::kBlob);
  EXPECT_EQ(spot.roi.x, 10);
  EXPECT_EQ(spot.roi.y, 20);
  EXPECT_EQ(spot.roi.width, 30);
  EXPECT_EQ(spot.roi.height, 40);
  EXPECT_EQ(spot.polarity, v4l2::Polarity::kFalling);
  EXPECT_DOUBLE_EQ(spot.threshold, 90.0);
  EXPECT_EQ(spot.min_pixels, 7);
  const v4l2::FeatureConfig& rim = cam.features[1];
  EXPECT_EQ(rim.kind, v4l2::FeatureKind::kEdge);
  EXPECT_EQ(rim.axis, v4l2::ScanAxis::kY);
  EXPECT_DOUBLE_EQ(rim.min_contrast, 4.0);
  EXPECT_EQ(cam.features[2].kind, v4l2::FeatureKind::kGap);

  // Each output goes to its signal's position in `signals`, scaled as that signal says.
  EXPECT_TRUE(spot.outputs[0].used);
  EXPECT_EQ(spot.outputs[0].frame_index, 2U);
  EXPECT_DOUBLE_EQ(spot.outputs[0].scale, 0.05);
  EXPECT_DOUBLE_EQ(spot.outputs[0].offset, -4.0);
  EXPECT_EQ(spot.outputs[1].frame_index, 3U);
  EXPECT_DOUBLE_EQ(spot.outputs[1].scale, 1.0);
  EXPECT_EQ(rim.outputs[0].frame_index, 4U);
  EXPECT_FALSE(rim.outputs[1].used);
  EXPECT_FALSE(cam.features[2].outputs[0].used);  // the gap's width: no signal takes it
  EXPECT_EQ(cam.features[2].outputs[1].frame_index, 1U);

  ASSERT_EQ(c.signals.size(), 5U);
  EXPECT_EQ(c.signals[2].source, SourceKind::kCamera);
  EXPECT_EQ(c.signals[2].camera.camera, 0U);
  EXPECT_EQ(c.signals[2].camera.feature, 0U);
  EXPECT_EQ(c.signals[2].camera.output, 0U);
  EXPECT_EQ(c.signals[2].camera.unit, "mm");
  EXPECT_EQ(c.signals[4].camera.feature, 1U);
  EXPECT_EQ(c.signals[1].camera.output, 1U);
}

TEST_F(CameraConfigTest, LeftOutCameraKeysTakeTheDriversDefaults) {
  const DaemonConfig c =
      load(control() +
           "cameras:\n"
           "  - {name: c1, device: /dev/video0, features: [{name: b, kind: blob, roi: [0, 0, 8, "
           "8]},\n"
           "     {name: e, kind: edge, roi: [0, 0, 8, 8]}]}\n"
           "signals:\n"
           "  - {name: bx, source: camera, camera: c1, feature: b, output: x}\n"
           "  - {name: ep, source: camera, camera: c1, feature: e}\n");
  const v4l2::CameraConfig defaults;
  const v4l2::FeatureConfig feature_defaults;
  const v4l2::CameraConfig& cam = c.cameras[0].config;
  EXPECT_EQ(cam.capture.format, defaults.capture.format);
  EXPECT_EQ(cam.capture.width, defaults.capture.width);
  EXPECT_EQ(cam.capture.height, defaults.capture.height);
  EXPECT_DOUBLE_EQ(cam.capture.fps, defaults.capture.fps);
  EXPECT_EQ(cam.capture.buffers, defaults.capture.buffers);
  EXPECT_EQ(cam.capture.frame_timeout_ms, defaults.capture.frame_timeout_ms);
  EXPECT_EQ(cam.features[0].polarity, feature_defaults.polarity);
  EXPECT_DOUBLE_EQ(cam.features[0].threshold, feature_defaults.threshold);
  EXPECT_EQ(cam.features[0].min_pixels, feature_defaults.min_pixels);
  EXPECT_EQ(cam.features[1].axis, feature_defaults.axis);
  EXPECT_DOUBLE_EQ(cam.features[1].min_contrast, feature_defaults.min_contrast);
  EXPECT_TRUE(c.signals[1].camera.unit.empty());
}

TEST_F(CameraConfigTest, BadCameraKeysAreRefusedNamingTheKeyAndLine) {
  const std::string one = control() + "cameras:\n  - ";
  const std::string feature = "features: [{name: b, kind: blob, roi: [0, 0, 8, 8]}]";
  // Camera c on /dev/video0 with one blob, and `keys`.
  const auto with = [&](const std::string& keys) {
    return one + "{name: c, device: /dev/video0, " + keys + feature + "}\n";
  };
  expect_error(control() + "cameras: {name: c}\n", 2, "'cameras': expected a list");
  expect_error(with("lens: 8, "), 3, "unknown key 'cameras[0].lens'");
  expect_error(one + "{name: c, " + feature + "}\n", 3, "'cameras[0].device': missing");
  expect_error(one + "{name: 'c d', device: /dev/video0, " + feature + "}\n", 3,
               "is not made of [A-Za-z0-9_.-]+");
  expect_error(with("format: MJPG, "), 3, "expected one of GREY, YUYV, found 'MJPG'");
  expect_error(with("width: 0, "), 3, "'cameras[0].width': 0 is outside [1, 16384]");
  expect_error(with("buffers: 1, "), 3, "'cameras[0].buffers'");
  expect_error(with("fps: -1, "), 3, "'cameras[0].fps'");
  expect_error(with("frame_timeout_ms: 0, "), 3, "'cameras[0].frame_timeout_ms'");
  expect_error(one + "{name: c, device: /dev/video0}\n", 3,
               "'cameras[0].features': expected a list");
  expect_error(one + "{name: c, device: /dev/video0, features: []}\n", 3, "1..8 features");
  expect_error(with("") + "  - {name: c, device: /dev/video1, " + feature + "}\n", 4,
               "camera 'c' is defined twice (first at ");
  expect_error(with("") + "  - {name: d, device: /dev/video0, " + feature + "}\n", 4,
               "is another camera's device too (at ");
}

TEST_F(CameraConfigTest, BadFeatureKeysAreRefusedNamingTheKeyAndLine) {
  const std::string cam = control() +
                          "cameras:\n"
                          "  - name: c\n"
                          "    device: /dev/video0\n"
                          "    features:\n";
  const std::string f = "      - {name: f, ";
  // Feature f (line 6) of `kind` on the ROI [0, 0, 8, 8], with `more` keys.
  const auto feature = [&](const std::string& kind, const std::string& more) {
    return cam + f + "kind: " + kind + ", roi: [0, 0, 8, 8]" + more + "}\n";
  };
  expect_error(cam + f + "roi: [0, 0, 8, 8]}\n", 6, "'cameras[0].features[0].kind': missing");
  expect_error(cam + f + "kind: line, roi: [0, 0, 8, 8]}\n", 6, "expected one of blob, edge, gap");
  expect_error(cam + f + "kind: blob}\n", 6, "'cameras[0].features[0].roi': missing");
  expect_error(cam + f + "kind: blob, roi: [0, 0, 8]}\n", 6, "expected [x, y, width, height]");
  expect_error(cam + f + "kind: blob, roi: [0, 0, 8, 1.5]}\n", 6, "in whole px");
  expect_error(feature("blob", ", axis: y"), 6,
               "'cameras[0].features[0].axis': only for kind: edge or gap");
  expect_error(feature("edge", ", threshold: 9"), 6,
               "'cameras[0].features[0].threshold': only for kind: blob");
  expect_error(feature("blob", ", threshold: 300"), 6, "300 is outside [0, 255]");
  expect_error(feature("blob", ", min_pixels: 0"), 6, "'cameras[0].features[0].min_pixels'");
  expect_error(feature("gap", ", min_contrast: 0"), 6, "'cameras[0].features[0].min_contrast'");
  expect_error(feature("gap", ", polarity: up"), 6, "expected one of rising, falling");
  expect_error(feature("gap", ", axis: z"), 6, "expected one of x, y");
  expect_error(feature("blob", ", colour: red"), 6, "unknown key 'cameras[0].features[0].colour'");
  expect_error(
      cam + f + "kind: blob, roi: [0, 0, 8, 8]}\n" + f + "kind: edge, roi: [0, 0, 8, 8]}\n", 7,
      "feature 'f' is defined twice (first at ");
}

TEST_F(CameraConfigTest, BadCameraSignalsAreRefusedNamingTheKeyAndLine) {
  const std::string sig = head() + "  - {name: s, source: camera, ";  // line 18
  expect_error(sig + "feature: spot, output: x}\n", 18, "'signals[0].camera': missing");
  expect_error(sig + "camera: cam2, feature: spot, output: x}\n", 18,
               "'cam2' is not the name of one of cameras");
  expect_error(sig + "camera: cam, output: x}\n", 18, "'signals[0].feature': missing");
  expect_error(sig + "camera: cam, feature: hole, output: x}\n", 18,
               "'hole' is not a feature of camera 'cam'");
  expect_error(sig + "camera: cam, feature: spot}\n", 18,
               "'signals[0].output': missing (required for a blob: x or y)");
  expect_error(sig + "camera: cam, feature: slot}\n", 18, "required for a gap: width or centre");
  expect_error(sig + "camera: cam, feature: rim, output: x}\n", 18,
               "expected one of position, found 'x'");
  expect_error(sig + "camera: cam, feature: spot, output: width}\n", 18,
               "expected one of x, y, found 'width'");
  expect_error(sig + "camera: cam, feature: spot, output: x, scale: 0}\n", 18, "must not be 0");
  expect_error(sig + "camera: cam, feature: spot, output: x, id: 0x181}\n", 18,
               "'signals[0].id': only for source: can");
  const std::string twice = head() +
                            "  - {name: a, source: camera, camera: cam, feature: rim}\n"
                            "  - {name: b, source: camera, camera: cam, feature: rim}\n";
  const std::string e = expect_error(twice, 19, "camera 'cam' feature 'rim' already feeds ");
  EXPECT_NE(e.find(":18:5: signals[0] 'a'"), std::string::npos) << e;
  expect_error(control() + "signals:\n  - {name: r, source: udp, channel: 0, feature: spot}\n", 3,
               "'signals[0].feature': only for source: camera");
  expect_error(control() + "signals:\n  - {name: r, source: udp, channel: 0, scale: 2}\n", 3,
               "'signals[0].scale': only for source: can or camera");
}

// What only the driver knows (validate_camera_config) is placed at the camera or the feature.
TEST_F(CameraConfigTest, TheDriversChecksRunAtLoadWithTheLine) {
  const std::string roi_outside = replace_all(head(), "[50, 50, 60, 20]", "[150, 50, 60, 20]");
  const std::string e =
      expect_error(roi_outside + kAllOutputs, 16, "lies outside the 160x120 image");
  EXPECT_NE(e.find("'cameras[0].features[2]'"), std::string::npos) << e;
  expect_error(
      replace_all(head(), "[0, 0, 160, 10], axis: y", "[0, 0, 160, 4], axis: y") + kAllOutputs, 15,
      "an edge needs at least 5");
  expect_error(replace_all(head(), "width: 160", "width: 161") + kAllOutputs, 4,
               "image size 161x120 is not usable for YUYV");
  // A feature no signal takes: the driver refuses it.
  expect_error(head() + "  - {name: rim_p, source: camera, camera: cam, feature: rim}\n", 13,
               "features[0] 'spot': feeds no signal");
}

TEST_F(CameraConfigTest, ACameraNoSignalUsesIsAnError) {
  expect_error(replace_all(head(), "signals:\n", ""), 4,
               "'cameras[0].name': camera 'cam' feeds no signal");
}

// A camera whose device is missing stops start-up, naming the device and the config line.
TEST_F(CameraConfigTest, ACameraThatCannotStartNamesItsConfigLine) {
  const fs::path missing = dir_ / "video-missing";
  const DaemonConfig c = load(replace_all(head(), "/dev/video7", missing.string()) + kAllOutputs);
  rt::AcquisitionStage acquisition;
  daemon::SignalSources sources(c, acquisition);
  ASSERT_EQ(acquisition.source_count(), 1U);  // the daemon adds the RSI tags' source itself
  EXPECT_EQ(acquisition.source(0).kind(), "camera");
  try {
    sources.start();
    ADD_FAILURE() << "started a camera on " << missing;
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(":4:"), std::string::npos) << what;
    EXPECT_NE(what.find("cameras[0] 'cam'"), std::string::npos) << what;
    EXPECT_NE(what.find(missing.string()), std::string::npos) << what;
  }
  sources.stop();
}

}  // namespace
}  // namespace mpos::config
