#include <cstring>

#include "mpos/v4l2/frame_source.hpp"

namespace mpos::v4l2 {

bool copy_luma(const std::uint8_t* data, std::size_t bytes, std::size_t bytes_per_line,
               PixelFormat format, cv::Mat& gray) noexcept {
  const auto width = static_cast<std::size_t>(gray.cols);
  const auto rows = static_cast<std::size_t>(gray.rows);
  const std::size_t row_bytes = format == PixelFormat::kGrey ? width : 2 * width;
  if (bytes_per_line < row_bytes || bytes < bytes_per_line * (rows - 1) + row_bytes) {
    return false;
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint8_t* src = data + r * bytes_per_line;
    auto* dst = gray.ptr<std::uint8_t>(static_cast<int>(r));
    if (format == PixelFormat::kGrey) {
      std::memcpy(dst, src, width);
    } else {
      // YUYV: Y0 U Y1 V — the luma is every even byte.
      for (std::size_t c = 0; c < width; ++c) {
        dst[c] = src[2 * c];
      }
    }
  }
  return true;
}

}  // namespace mpos::v4l2
