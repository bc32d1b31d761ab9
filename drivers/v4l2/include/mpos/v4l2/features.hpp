#pragma once
// The measurements on one 8-bit image, each inside its ROI, to sub-pixel precision:
//   blob  threshold, then the intensity-weighted centroid of what passes it;
//   edge  the extremum of the central-difference gradient of the ROI's averaged profile,
//         refined by a parabola through the extremum and its two neighbours (through their
//         logarithms, a Gaussian peak fit: features.cpp says why);
//   gap   the strongest edge of one sense and the strongest opposite edge after it.
// No call allocates: the image is read through ROI headers and the one scratch profile is
// sized at construction (FeatureScratch), so they run per frame on the processing thread.
// Pixel coordinates: 0 is the centre of the first column (row), as OpenCV counts them.

#include <cstdint>
#include <opencv2/core.hpp>

#include "mpos/v4l2/camera_config.hpp"

namespace mpos::v4l2 {

// Why a feature has no value: its signals are invalid with this reason, never a number.
enum class FeatureStatus : std::uint8_t {
  kFound,
  kNoFrame,         // nothing captured yet
  kNoBlob,          // fewer than min_pixels passed the threshold
  kLowContrast,     // no gradient of the asked sense reached min_contrast
  kNoOppositeEdge,  // gap: the first edge was found, the closing one not
  kAtRoiBorder      // the strongest gradient lies on the ROI's first or last pixel: no
                    // neighbour to refine it with, and the edge may lie outside the ROI
};
const char* to_string(FeatureStatus status) noexcept;

struct FeatureValue {
  FeatureStatus status = FeatureStatus::kNoFrame;
  double a = 0.0;  // blob x, edge position, gap width (px)
  double b = 0.0;  // blob y, gap centre (px)
};

// The one profile buffer the edge and gap searches share: as long as the image's larger side.
class FeatureScratch {
 public:
  FeatureScratch(int width, int height);
  cv::Mat& profile() noexcept { return profile_; }

 private:
  cv::Mat profile_;  // 1 x max(width, height), CV_64F
};

// `image` is CV_8UC1; the feature's ROI lies inside it (validate_camera_config checks).
FeatureValue find_blob(const cv::Mat& image, const FeatureConfig& feature) noexcept;
FeatureValue find_edge(const cv::Mat& image, const FeatureConfig& feature,
                       FeatureScratch& scratch) noexcept;
FeatureValue find_gap(const cv::Mat& image, const FeatureConfig& feature,
                      FeatureScratch& scratch) noexcept;

// Dispatches on feature.kind.
FeatureValue measure(const cv::Mat& image, const FeatureConfig& feature,
                     FeatureScratch& scratch) noexcept;

}  // namespace mpos::v4l2
