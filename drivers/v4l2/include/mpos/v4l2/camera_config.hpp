#pragma once
// What a camera signal source is told: the device and its format, and the features measured on
// each image, each feeding one or two signals. The daemon fills this from its config file and
// hands it to CameraSignalSource; validate_camera_config() says what is wrong before any device
// is opened, naming the entry ("camera '/dev/video0': features[1] 'gap': ...").

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mpos::v4l2 {

// A camera config that cannot work; the message names the entry and the value.
class CameraConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The pixel formats read. Features use the 8-bit luma (Y) plane: GREY is all Y; YUYV (4:2:2,
// Y0 U Y1 V) carries Y in every second byte.
enum class PixelFormat : std::uint8_t { kGrey, kYuyv };

// "GREY" or "YUYV" (the V4L2 fourcc names, as v4l2-ctl lists them); throws CameraConfigError
// naming `where` for anything else.
PixelFormat parse_pixel_format(std::string_view text, std::string_view where);
const char* to_string(PixelFormat format) noexcept;

// A rectangle of the image in pixels: columns x..x+width-1, rows y..y+height-1.
struct Roi {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

enum class FeatureKind : std::uint8_t {
  kBlob,  // centre of a bright (or dark) spot: signals x, y
  kEdge,  // an edge along the scan axis: signal position
  kGap,   // a dark (or bright) band between two opposite edges: signals width, centre
};
const char* to_string(FeatureKind kind) noexcept;

// Which way the scan runs through the ROI: along x (the ROI's rows are averaged into one
// profile across columns) or along y (its columns are averaged into one profile across rows).
enum class ScanAxis : std::uint8_t { kX, kY };

// Edge: kRising = dark to bright in the scan direction, kFalling = bright to dark.
// Blob and gap: kRising = a bright blob / a bright band on dark, kFalling = dark on bright.
enum class Polarity : std::uint8_t { kRising, kFalling };

// One signal a feature feeds: value = scale * pixels + offset (px with scale 1, offset 0; mm
// with the camera's mm per pixel and the position of pixel 0 in mm).
struct SignalOutput {
  bool used = false;
  std::size_t frame_index = 0;  // slot in the SignalFrame
  double scale = 1.0;
  double offset = 0.0;
};

struct FeatureConfig {
  std::string name;
  FeatureKind kind = FeatureKind::kBlob;
  Roi roi;
  Polarity polarity = Polarity::kRising;
  ScanAxis axis = ScanAxis::kX;  // edge and gap
  // Blob: grey level a pixel must pass to belong to the blob (0..255); the centroid weighs each
  // pixel by how far it passes.
  double threshold = 128.0;
  // Blob: pixels past the threshold needed for a blob at all.
  int min_pixels = 4;
  // Edge and gap: the smallest gradient (grey levels per pixel, of the ROI-averaged profile)
  // that counts as an edge.
  double min_contrast = 10.0;
  // Blob: {x, y}; edge: {position}; gap: {width, centre}. Positions are image pixels, 0 at the
  // centre of the first column or row.
  std::array<SignalOutput, 2> outputs{};
};

// Features per camera and signals per feature at most (so the result travels in a fixed-size
// value through the triple buffer).
inline constexpr std::size_t kMaxFeatures = 8;
inline constexpr std::size_t kMaxCameraSignals = 2 * kMaxFeatures;

struct CaptureConfig {
  std::string device = "/dev/video0";
  PixelFormat format = PixelFormat::kGrey;
  int width = 640;
  int height = 480;
  double fps = 30.0;  // asked through VIDIOC_S_PARM; 0 keeps the device's rate
  int buffers = 4;    // mmap buffers requested (2..32)
  // No frame for this long counts a timeout (and reports it); the device stays open.
  int frame_timeout_ms = 500;
};

struct CameraConfig {
  std::string name = "camera";  // as the config and status call it
  CaptureConfig capture;
  std::vector<FeatureConfig> features;
};

// Throws CameraConfigError for the first problem: an ROI outside the image or too small, a
// scale of 0 or not finite, a threshold out of 0..255, no features or too many, a frame index
// beyond the frame, a frame index used twice.
void validate_camera_config(const CameraConfig& config);

}  // namespace mpos::v4l2
