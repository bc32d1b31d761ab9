#pragma once
// For tests: images of a blob, an edge and a gap at known sub-pixel positions, rendered as a
// camera sees them: each pixel is the mean of the scene over its area (pixel c covers
// c-0.5..c+0.5), the scene blurred by a Gaussian of `sigma` px (the lens), then rounded to 8 bits.

#include <cmath>
#include <opencv2/core.hpp>

namespace mpos::v4l2::test {

// The mean over pixel c of a unit step at x0 blurred by sigma: integral of Phi((x - x0)/sigma).
inline double step_coverage(int c, double x0, double sigma) {
  const auto integral = [](double u) {
    const double phi = std::exp(-0.5 * u * u) / std::sqrt(2.0 * M_PI);
    const double cdf = 0.5 * std::erfc(-u / std::sqrt(2.0));
    return u * cdf + phi;
  };
  return sigma * (integral((c + 0.5 - x0) / sigma) - integral((c - 0.5 - x0) / sigma));
}

// The mean over pixel c of exp(-(x - centre)^2 / (2 sigma^2)).
inline double gaussian_coverage(int c, double centre, double sigma) {
  const double k = sigma * std::sqrt(2.0);
  return sigma * std::sqrt(M_PI / 2.0) *
         (std::erf((c + 0.5 - centre) / k) - std::erf((c - 0.5 - centre) / k));
}

inline cv::Mat fill(int width, int height, double level) {
  return {height, width, CV_8UC1, cv::Scalar(level)};
}

// A vertical edge at x0: `before` left of it, `after` right of it.
inline cv::Mat edge_image(int width, int height, double x0, double before, double after,
                          double sigma = 1.0) {
  cv::Mat m = fill(width, height, 0);
  for (int c = 0; c < width; ++c) {
    const double v = before + (after - before) * step_coverage(c, x0, sigma);
    for (int r = 0; r < height; ++r) {
      m.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  return m;
}

// A horizontal edge at y0 (for the y scan axis).
inline cv::Mat horizontal_edge_image(int width, int height, double y0, double before, double after,
                                     double sigma = 1.0) {
  cv::Mat m = fill(width, height, 0);
  for (int r = 0; r < height; ++r) {
    const double v = before + (after - before) * step_coverage(r, y0, sigma);
    m.row(r).setTo(cv::Scalar(cv::saturate_cast<std::uint8_t>(v)));
  }
  return m;
}

// A vertical band of `inside` from x1 to x2 on `outside`.
inline cv::Mat gap_image(int width, int height, double x1, double x2, double outside, double inside,
                         double sigma = 1.0) {
  cv::Mat m = fill(width, height, 0);
  for (int c = 0; c < width; ++c) {
    const double band = step_coverage(c, x1, sigma) - step_coverage(c, x2, sigma);
    const double v = outside + (inside - outside) * band;
    for (int r = 0; r < height; ++r) {
      m.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  return m;
}

// A Gaussian spot of peak `amplitude` above `background` centred at (cx, cy).
inline cv::Mat blob_image(int width, int height, double cx, double cy, double sigma,
                          double background, double amplitude) {
  cv::Mat m = fill(width, height, 0);
  for (int r = 0; r < height; ++r) {
    const double gy = gaussian_coverage(r, cy, sigma);
    for (int c = 0; c < width; ++c) {
      const double v = background + amplitude * gy * gaussian_coverage(c, cx, sigma);
      m.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  return m;
}

}  // namespace mpos::v4l2::test
