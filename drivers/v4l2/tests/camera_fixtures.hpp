#pragma once
// For tests: a small camera config with one feature of each kind, and the scene it measures.

#include "mpos/v4l2/camera_config.hpp"
#include "synthetic_images.hpp"

namespace mpos::v4l2::test {

inline constexpr int kCamWidth = 160;
inline constexpr int kCamHeight = 120;

// Blob → slots 0, 1 (mm: 0.1 mm/px, offset 5 mm); edge → slot 2 (px); gap → slots 3, 4 (px).
inline CameraConfig three_feature_config(PixelFormat format = PixelFormat::kGrey) {
  CameraConfig c;
  c.name = "cam";
  c.capture.device = "fake";
  c.capture.format = format;
  c.capture.width = kCamWidth;
  c.capture.height = kCamHeight;
  FeatureConfig blob;
  blob.name = "spot";
  blob.kind = FeatureKind::kBlob;
  blob.roi = {0, 0, 80, 60};
  blob.threshold = 60;
  blob.outputs[0] = {true, 0, 0.1, 5.0};
  blob.outputs[1] = {true, 1, 0.1, 5.0};
  FeatureConfig edge;
  edge.name = "edge";
  edge.kind = FeatureKind::kEdge;
  edge.roi = {80, 0, 80, 60};
  edge.min_contrast = 20;
  edge.outputs[0] = {true, 2, 1.0, 0.0};
  FeatureConfig gap;
  gap.name = "gap";
  gap.kind = FeatureKind::kGap;
  gap.roi = {0, 70, 160, 40};
  gap.polarity = Polarity::kFalling;
  gap.min_contrast = 20;
  gap.outputs[0] = {true, 3, 1.0, 0.0};
  gap.outputs[1] = {true, 4, 1.0, 0.0};
  c.features = {blob, edge, gap};
  return c;
}

// The scene three_feature_config measures: a blob at (bx, by), a rising edge at ex (x > 80),
// a dark gap from g1 to g2 in rows 70..109.
inline cv::Mat three_feature_scene(double bx, double by, double ex, double g1, double g2) {
  cv::Mat m = fill(kCamWidth, kCamHeight, 0);
  const cv::Mat blob = blob_image(kCamWidth, kCamHeight, bx, by, 3.0, 20.0, 200.0);
  const cv::Mat edge = edge_image(kCamWidth, kCamHeight, ex, 30, 210);
  const cv::Mat gap = gap_image(kCamWidth, kCamHeight, g1, g2, 220, 25);
  blob(cv::Rect(0, 0, 80, 60)).copyTo(m(cv::Rect(0, 0, 80, 60)));
  edge(cv::Rect(80, 0, 80, 60)).copyTo(m(cv::Rect(80, 0, 80, 60)));
  gap(cv::Rect(0, 60, 160, 60)).copyTo(m(cv::Rect(0, 60, 160, 60)));
  return m;
}

}  // namespace mpos::v4l2::test
