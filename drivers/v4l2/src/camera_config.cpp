#include "mpos/v4l2/camera_config.hpp"

#include <cmath>

#include "mpos/hal/signal_frame.hpp"

namespace mpos::v4l2 {

PixelFormat parse_pixel_format(std::string_view text, std::string_view where) {
  if (text == "GREY") {
    return PixelFormat::kGrey;
  }
  if (text == "YUYV") {
    return PixelFormat::kYuyv;
  }
  throw CameraConfigError(std::string(where) + ": unknown pixel format '" + std::string(text) +
                          "' (GREY or YUYV)");
}

const char* to_string(PixelFormat format) noexcept {
  return format == PixelFormat::kGrey ? "GREY" : "YUYV";
}

const char* to_string(FeatureKind kind) noexcept {
  switch (kind) {
    case FeatureKind::kBlob:
      return "blob";
    case FeatureKind::kEdge:
      return "edge";
    case FeatureKind::kGap:
      return "gap";
  }
  return "?";
}

namespace {

std::string roi_text(const Roi& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height) + "+" + std::to_string(r.x) +
         "+" + std::to_string(r.y);
}

// The smallest ROI along the scan axis that has an edge with a neighbour on each side.
constexpr int kMinScanLength = 5;

void check_feature(const FeatureConfig& f, const CaptureConfig& c, const std::string& where,
                   std::array<bool, kMaxSignals>& used_slots) {
  const Roi& r = f.roi;
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x + r.width > c.width ||
      r.y + r.height > c.height) {
    throw CameraConfigError(where + ": roi " + roi_text(r) + " lies outside the " +
                            std::to_string(c.width) + "x" + std::to_string(c.height) + " image");
  }
  if (f.kind != FeatureKind::kBlob) {
    const int length = f.axis == ScanAxis::kX ? r.width : r.height;
    if (length < kMinScanLength) {
      throw CameraConfigError(where + ": roi " + roi_text(r) + " is " + std::to_string(length) +
                              " px along the scan axis; an edge needs at least " +
                              std::to_string(kMinScanLength));
    }
    if (!(f.min_contrast > 0.0) || !std::isfinite(f.min_contrast)) {
      throw CameraConfigError(where + ": min_contrast must be > 0 grey levels per px");
    }
  } else {
    if (!(f.threshold >= 0.0 && f.threshold <= 255.0)) {
      throw CameraConfigError(where + ": threshold " + std::to_string(f.threshold) +
                              " is outside 0..255");
    }
    if (f.min_pixels < 1) {
      throw CameraConfigError(where + ": min_pixels must be at least 1");
    }
  }
  const std::size_t wanted = f.kind == FeatureKind::kEdge ? 1 : 2;
  std::size_t outputs = 0;
  for (std::size_t i = 0; i < f.outputs.size(); ++i) {
    const SignalOutput& o = f.outputs[i];
    if (!o.used) {
      continue;
    }
    ++outputs;
    const std::string out = where + " output " + std::to_string(i);
    if (i >= wanted) {
      throw CameraConfigError(out + ": a " + std::string(to_string(f.kind)) + " has only " +
                              std::to_string(wanted) + " output(s)");
    }
    if (o.scale == 0.0 || !std::isfinite(o.scale) || !std::isfinite(o.offset)) {
      throw CameraConfigError(out + ": scale must be finite and not 0 (mm per px, or 1 for px)" +
                              ", offset finite");
    }
    if (o.frame_index >= used_slots.size()) {
      throw CameraConfigError(out + ": frame index " + std::to_string(o.frame_index) +
                              " is beyond the frame's " + std::to_string(kMaxSignals) + " signals");
    }
    if (used_slots[o.frame_index]) {
      throw CameraConfigError(out + ": frame index " + std::to_string(o.frame_index) +
                              " is already used by another camera signal");
    }
    used_slots[o.frame_index] = true;
  }
  if (outputs == 0) {
    throw CameraConfigError(where + ": feeds no signal");
  }
}

}  // namespace

void validate_camera_config(const CameraConfig& config) {
  const CaptureConfig& c = config.capture;
  const std::string where = "camera '" + config.name + "' (" + c.device + ")";
  if (c.width <= 0 || c.height <= 0 || (c.format == PixelFormat::kYuyv && c.width % 2 != 0)) {
    throw CameraConfigError(where + ": image size " + std::to_string(c.width) + "x" +
                            std::to_string(c.height) + " is not usable for " + to_string(c.format));
  }
  if (!(c.fps >= 0.0) || !std::isfinite(c.fps)) {
    throw CameraConfigError(where + ": fps must be >= 0 (0 keeps the device's rate)");
  }
  if (c.buffers < 2 || c.buffers > 32) {
    throw CameraConfigError(where + ": buffers " + std::to_string(c.buffers) + " is outside 2..32");
  }
  if (c.frame_timeout_ms <= 0) {
    throw CameraConfigError(where + ": frame_timeout_ms must be > 0");
  }
  if (config.features.empty() || config.features.size() > kMaxFeatures) {
    throw CameraConfigError(where + ": needs 1.." + std::to_string(kMaxFeatures) +
                            " features, has " + std::to_string(config.features.size()));
  }
  std::array<bool, kMaxSignals> used_slots{};
  for (std::size_t i = 0; i < config.features.size(); ++i) {
    const FeatureConfig& f = config.features[i];
    check_feature(f, c, where + ": features[" + std::to_string(i) + "] '" + f.name + "'",
                  used_slots);
  }
}

}  // namespace mpos::v4l2
