#include "mpos/v4l2/features.hpp"

#include <algorithm>
#include <cmath>

namespace mpos::v4l2 {

const char* to_string(FeatureStatus status) noexcept {
  switch (status) {
    case FeatureStatus::kFound:
      return "found";
    case FeatureStatus::kNoFrame:
      return "no frame yet";
    case FeatureStatus::kNoBlob:
      return "no blob above the threshold";
    case FeatureStatus::kLowContrast:
      return "no edge above the contrast threshold";
    case FeatureStatus::kNoOppositeEdge:
      return "no closing edge of the gap";
    case FeatureStatus::kAtRoiBorder:
      return "edge on the ROI border";
  }
  return "?";
}

FeatureScratch::FeatureScratch(int width, int height)
    : profile_(1, std::max(width, height), CV_64F, cv::Scalar(0)) {}

namespace {

cv::Rect rect_of(const Roi& roi) noexcept { return {roi.x, roi.y, roi.width, roi.height}; }

// The ROI averaged across the scan axis into `profile` (first n entries); returns n.
int fill_profile(const cv::Mat& image, const FeatureConfig& f, cv::Mat& profile) noexcept {
  const cv::Mat roi = image(rect_of(f.roi));  // a header: no copy, no allocation
  auto* p = profile.ptr<double>(0);
  if (f.axis == ScanAxis::kX) {
    const int n = roi.cols;
    std::fill(p, p + n, 0.0);
    for (int r = 0; r < roi.rows; ++r) {
      const auto* row = roi.ptr<std::uint8_t>(r);
      for (int c = 0; c < n; ++c) {
        p[c] += row[c];
      }
    }
    const double scale = 1.0 / roi.rows;
    for (int c = 0; c < n; ++c) {
      p[c] *= scale;
    }
    return n;
  }
  const int n = roi.rows;
  for (int r = 0; r < n; ++r) {
    const auto* row = roi.ptr<std::uint8_t>(r);
    double sum = 0.0;
    for (int c = 0; c < roi.cols; ++c) {
      sum += row[c];
    }
    p[r] = sum / roi.cols;
  }
  return n;
}

// The central-difference gradient at i (1 <= i <= n-2), signed so that the asked sense is
// positive.
double gradient(const double* p, int i, double sense) noexcept {
  return sense * 0.5 * (p[i + 1] - p[i - 1]);
}

// Where the peak of three samples (left, centre >= both, right) lies, from the centre, in
// -0.5..0.5. The parabola goes through their logarithms: the gradient of a lens-blurred edge is
// near a Gaussian, whose log is a parabola, so this is close to exact (worst 0.03 px on 8-bit
// edges blurred by 0.7..1.5 px), where the parabola through the values themselves is biased
// towards the nearest pixel by up to 0.04 px. With a neighbour not above 0 (a one-pixel edge)
// the log is undefined and the parabola through the values is used.
double peak_shift(double left, double centre, double right) noexcept {
  if (left > 0.0 && right > 0.0) {
    left = std::log(left);
    right = std::log(right);
    centre = std::log(centre);
  }
  const double curvature = left - 2.0 * centre + right;
  if (!(curvature < 0.0)) {
    return 0.0;  // flat top: the centre is as good as any
  }
  return std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
}

struct EdgeHit {
  FeatureStatus status = FeatureStatus::kLowContrast;
  double position = 0.0;  // along the profile, px from its first entry
};

// The strongest edge of `sense` (+1 rising, -1 falling) among profile entries first..n-2.
EdgeHit strongest_edge(const double* p, int n, int first, double sense,
                       double min_contrast) noexcept {
  int best = -1;
  double best_g = min_contrast;
  for (int i = std::max(first, 1); i <= n - 2; ++i) {
    const double g = gradient(p, i, sense);
    if (g >= best_g) {
      best_g = g;
      best = i;
    }
  }
  if (best < 0) {
    return {};
  }
  // The parabola needs the gradient on both sides of the extremum.
  if (best - 1 < 1 || best + 1 > n - 2) {
    return {FeatureStatus::kAtRoiBorder, static_cast<double>(best)};
  }
  return {FeatureStatus::kFound,
          best + peak_shift(gradient(p, best - 1, sense), best_g, gradient(p, best + 1, sense))};
}

double roi_origin(const FeatureConfig& f) noexcept {
  return f.axis == ScanAxis::kX ? f.roi.x : f.roi.y;
}

double sense_of(Polarity p) noexcept { return p == Polarity::kRising ? 1.0 : -1.0; }

}  // namespace

FeatureValue find_blob(const cv::Mat& image, const FeatureConfig& f) noexcept {
  const cv::Mat roi = image(rect_of(f.roi));
  const double sense = sense_of(f.polarity);
  double sum_w = 0.0;
  double sum_wx = 0.0;
  double sum_wy = 0.0;
  int passed = 0;
  for (int r = 0; r < roi.rows; ++r) {
    const auto* row = roi.ptr<std::uint8_t>(r);
    double row_w = 0.0;
    double row_wx = 0.0;
    for (int c = 0; c < roi.cols; ++c) {
      // How far the pixel passes the threshold: 0 for the background, so it weighs nothing.
      const double w = sense * (row[c] - f.threshold);
      if (w > 0.0) {
        row_w += w;
        row_wx += w * c;
        ++passed;
      }
    }
    sum_w += row_w;
    sum_wx += row_wx;
    sum_wy += row_w * r;
  }
  if (passed < f.min_pixels || sum_w <= 0.0) {
    return {FeatureStatus::kNoBlob, 0.0, 0.0};
  }
  return {FeatureStatus::kFound, f.roi.x + sum_wx / sum_w, f.roi.y + sum_wy / sum_w};
}

FeatureValue find_edge(const cv::Mat& image, const FeatureConfig& f,
                       FeatureScratch& scratch) noexcept {
  const int n = fill_profile(image, f, scratch.profile());
  const EdgeHit hit =
      strongest_edge(scratch.profile().ptr<double>(0), n, 1, sense_of(f.polarity), f.min_contrast);
  if (hit.status != FeatureStatus::kFound) {
    return {hit.status, 0.0, 0.0};
  }
  return {FeatureStatus::kFound, roi_origin(f) + hit.position, 0.0};
}

FeatureValue find_gap(const cv::Mat& image, const FeatureConfig& f,
                      FeatureScratch& scratch) noexcept {
  const int n = fill_profile(image, f, scratch.profile());
  const double* p = scratch.profile().ptr<double>(0);
  // A dark gap (kFalling) opens with a falling edge and closes with a rising one.
  const double opening = sense_of(f.polarity);
  const EdgeHit open = strongest_edge(p, n, 1, opening, f.min_contrast);
  if (open.status != FeatureStatus::kFound) {
    return {open.status, 0.0, 0.0};
  }
  const int after = static_cast<int>(std::ceil(open.position)) + 1;
  const EdgeHit close = strongest_edge(p, n, after, -opening, f.min_contrast);
  if (close.status == FeatureStatus::kLowContrast) {
    return {FeatureStatus::kNoOppositeEdge, 0.0, 0.0};
  }
  if (close.status != FeatureStatus::kFound) {
    return {close.status, 0.0, 0.0};
  }
  return {FeatureStatus::kFound, close.position - open.position,
          roi_origin(f) + 0.5 * (open.position + close.position)};
}

FeatureValue measure(const cv::Mat& image, const FeatureConfig& f,
                     FeatureScratch& scratch) noexcept {
  switch (f.kind) {
    case FeatureKind::kBlob:
      return find_blob(image, f);
    case FeatureKind::kEdge:
      return find_edge(image, f, scratch);
    case FeatureKind::kGap:
      return find_gap(image, f, scratch);
  }
  return {};
}

}  // namespace mpos::v4l2
