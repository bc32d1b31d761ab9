#include "camera_config_reader.hpp"

#include <algorithm>
#include <array>
#include <unordered_map>

#include "can_signal_config.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::config {

namespace {

constexpr std::initializer_list<const char*> kCameraKeys = {
    "name", "device",  "format",           "width",   "height",
    "fps",  "buffers", "frame_timeout_ms", "features"};

constexpr std::initializer_list<const char*> kFeatureKeys = {
    "name", "kind", "roi", "polarity", "axis", "threshold", "min_pixels", "min_contrast"};

// The largest image side accepted: beyond any industrial camera, so a larger one is a typo.
constexpr int kMaxImageSide = 16384;

std::string camera_path(std::size_t i) { return "cameras[" + std::to_string(i) + "]"; }

std::string feature_path(std::size_t camera, std::size_t feature) {
  return camera_path(camera) + ".features[" + std::to_string(feature) + "]";
}

// A name as status and the signals refer to it: a signal name's characters, once per list.
void read_unique_name(const MapReader& r, std::string& out,
                      std::unordered_map<std::string, YAML::Node>& seen, const char* what) {
  r.required("name", out);
  if (!is_valid_signal_name(out)) {
    r.fail_key("name", shown(out) + " is not made of [A-Za-z0-9_.-]+");
  }
  const auto [first, inserted] = seen.emplace(out, r.child("name"));
  if (!inserted) {
    r.fail_key("name", std::string(what) + " '" + out + "' is defined twice (first at " +
                           r.where(first->second) + ")");
  }
}

// roi: [x, y, width, height] in whole pixels. Whether it lies inside the image the driver checks
// (check_cameras).
v4l2::Roi read_roi(const MapReader& r) {
  const YAML::Node n = r.child("roi");
  if (!n) {
    r.fail_key("roi", "missing (required): [x, y, width, height] in px");
  }
  std::array<int, 4> v{};
  bool ok = n.IsSequence() && n.size() == v.size();
  for (std::size_t i = 0; ok && i < v.size(); ++i) {
    ok = n[i].IsScalar() && YAML::convert<int>::decode(n[i], v[i]);
  }
  if (!ok) {
    r.fail_key("roi", "expected [x, y, width, height] in whole px, e.g. [100, 80, 40, 40]");
  }
  return {v[0], v[1], v[2], v[3]};
}

v4l2::FeatureConfig read_feature(const MapReader& r,
                                 std::unordered_map<std::string, YAML::Node>& names) {
  v4l2::FeatureConfig f;
  read_unique_name(r, f.name, names, "feature");
  if (!r.has("kind")) {
    r.fail_key("kind", "missing (required: blob, edge or gap)");
  }
  static constexpr std::array<v4l2::FeatureKind, 3> kKinds = {
      v4l2::FeatureKind::kBlob, v4l2::FeatureKind::kEdge, v4l2::FeatureKind::kGap};
  f.kind = kKinds[r.choice("kind", {"blob", "edge", "gap"}, 0)];
  f.roi = read_roi(r);
  f.polarity = r.choice("polarity", {"rising", "falling"}, 0) == 0 ? v4l2::Polarity::kRising
                                                                   : v4l2::Polarity::kFalling;
  if (f.kind == v4l2::FeatureKind::kBlob) {
    r.refuse({"axis", "min_contrast"}, "only for kind: edge or gap");
    r.optional("threshold", f.threshold, 0.0, 255.0);
    r.optional("min_pixels", f.min_pixels, 1, kMaxImageSide * kMaxImageSide / 4);
  } else {
    r.refuse({"threshold", "min_pixels"}, "only for kind: blob");
    f.axis = r.choice("axis", {"x", "y"}, 0) == 0 ? v4l2::ScanAxis::kX : v4l2::ScanAxis::kY;
    r.optional("min_contrast", f.min_contrast, 1e-3, 255.0);
  }
  return f;
}

CameraSetup read_camera(const MapReader& r, std::size_t index,
                        std::unordered_map<std::string, YAML::Node>& names,
                        std::unordered_map<std::string, YAML::Node>& devices) {
  CameraSetup cam;
  v4l2::CameraConfig& c = cam.config;
  read_unique_name(r, c.name, names, "camera");
  cam.where = r.where(r.child("name")) + ": " + camera_path(index) + " '" + c.name + "'";
  r.required("device", c.capture.device);
  const auto [first, inserted] = devices.emplace(c.capture.device, r.child("device"));
  if (!inserted) {
    r.fail_key("device", shown(c.capture.device) + " is another camera's device too (at " +
                             r.where(first->second) + ")");
  }
  c.capture.format = r.choice("format", {"GREY", "YUYV"}, 0) == 0 ? v4l2::PixelFormat::kGrey
                                                                  : v4l2::PixelFormat::kYuyv;
  r.optional("width", c.capture.width, 1, kMaxImageSide);
  r.optional("height", c.capture.height, 1, kMaxImageSide);
  r.optional("fps", c.capture.fps, 0.0, 1000.0);
  r.optional("buffers", c.capture.buffers, 2, 32);
  r.optional("frame_timeout_ms", c.capture.frame_timeout_ms, 1, 60000);
  const YAML::Node list = r.child("features");
  if (!list || !list.IsSequence() || list.size() == 0 || list.size() > v4l2::kMaxFeatures) {
    r.fail_key("features", "expected a list of 1.." + std::to_string(v4l2::kMaxFeatures) +
                               " features (blob, edge or gap)");
  }
  std::unordered_map<std::string, YAML::Node> feature_names;
  for (std::size_t j = 0; j < list.size(); ++j) {
    c.features.push_back(read_feature(
        MapReader(list[j], r.file(), feature_path(index, j), kFeatureKeys), feature_names));
  }
  return cam;
}

// The value of a feature the signal takes: blob x | y, edge position, gap width | centre.
std::size_t read_output(const MapReader& r, v4l2::FeatureKind kind) {
  switch (kind) {
    case v4l2::FeatureKind::kBlob:
      if (!r.has("output")) {
        r.fail_key("output", "missing (required for a blob: x or y)");
      }
      return r.choice("output", {"x", "y"}, 0);
    case v4l2::FeatureKind::kEdge:
      return r.choice("output", {"position"}, 0);
    case v4l2::FeatureKind::kGap:
      if (!r.has("output")) {
        r.fail_key("output", "missing (required for a gap: width or centre)");
      }
      return r.choice("output", {"width", "centre"}, 0);
  }
  return 0;
}

bool feeds_a_signal(const v4l2::CameraConfig& c) {
  for (const v4l2::FeatureConfig& f : c.features) {
    for (const v4l2::SignalOutput& o : f.outputs) {
      if (o.used) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

void read_cameras(const MapReader& top, DaemonConfig& cfg) {
  const YAML::Node list = top.child("cameras");
  if (!list) {
    return;
  }
  if (!list.IsSequence()) {
    top.fail_key("cameras", "expected a list of cameras");
  }
  std::unordered_map<std::string, YAML::Node> names;
  std::unordered_map<std::string, YAML::Node> devices;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader r(list[i], top.file(), camera_path(i), kCameraKeys);
    cfg.cameras.push_back(read_camera(r, i, names, devices));
  }
}

void read_camera_signal(const MapReader& r, std::size_t index, DaemonConfig& cfg, SignalConfig& s) {
  std::string camera;
  std::string feature;
  if (!r.has("camera")) {
    r.fail_key("camera", "missing (required for source: camera): the name of one of cameras");
  }
  r.required("camera", camera);
  const auto cam = std::find_if(cfg.cameras.begin(), cfg.cameras.end(),
                                [&](const CameraSetup& c) { return c.config.name == camera; });
  if (cam == cfg.cameras.end()) {
    r.fail_key("camera", shown(camera) + " is not the name of one of cameras");
  }
  s.camera.camera = static_cast<std::size_t>(cam - cfg.cameras.begin());
  v4l2::CameraConfig& c = cam->config;
  if (!r.has("feature")) {
    r.fail_key("feature",
               "missing (required for source: camera): a feature of camera '" + camera + "'");
  }
  r.required("feature", feature);
  const auto feat = std::find_if(c.features.begin(), c.features.end(),
                                 [&](const v4l2::FeatureConfig& f) { return f.name == feature; });
  if (feat == c.features.end()) {
    r.fail_key("feature", shown(feature) + " is not a feature of camera '" + camera + "'");
  }
  s.camera.feature = static_cast<std::size_t>(feat - c.features.begin());
  v4l2::FeatureConfig& f = *feat;
  s.camera.output = read_output(r, f.kind);
  v4l2::SignalOutput& out = f.outputs[s.camera.output];
  if (out.used) {
    r.fail_key("output", "camera '" + camera + "' feature '" + feature + "' " +
                             (r.has("output") ? "output " + shown(r.child("output").Scalar()) + " "
                                              : std::string()) +
                             "already feeds " + cfg.signals[out.frame_index].where);
  }
  out.used = true;
  out.frame_index = index;
  read_scaling(r, out.scale, out.offset, s.camera.unit);
}

void check_cameras(const MapReader& top, const DaemonConfig& cfg) {
  const YAML::Node list = top.child("cameras");
  for (std::size_t i = 0; i < cfg.cameras.size(); ++i) {
    const v4l2::CameraConfig& c = cfg.cameras[i].config;
    const MapReader r(list[i], top.file(), camera_path(i), kCameraKeys);
    if (!feeds_a_signal(c)) {
      r.fail_key("name", "camera '" + c.name +
                             "' feeds no signal: add a signal with source: camera, camera: " +
                             c.name + ", or remove the camera");
    }
    // The capture settings alone, with a feature that cannot fail (one pixel, one signal).
    v4l2::CameraConfig probe{c.name, c.capture, {v4l2::FeatureConfig{}}};
    probe.features[0].roi = {0, 0, 1, 1};
    probe.features[0].outputs[0].used = true;
    try {
      v4l2::validate_camera_config(probe);
    } catch (const v4l2::CameraConfigError& e) {
      r.fail(list[i], "'" + camera_path(i) + "': " + e.what());
    }
    // Then the features one by one: the first prefix the driver refuses ends at the culprit.
    v4l2::CameraConfig prefix{c.name, c.capture, {}};
    for (std::size_t j = 0; j < c.features.size(); ++j) {
      prefix.features.push_back(c.features[j]);
      try {
        v4l2::validate_camera_config(prefix);
      } catch (const v4l2::CameraConfigError& e) {
        r.fail(list[i]["features"][j], "'" + feature_path(i, j) + "': " + e.what());
      }
    }
  }
}

}  // namespace mpos::config
