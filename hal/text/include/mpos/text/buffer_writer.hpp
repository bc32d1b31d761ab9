#pragma once
// Text appended to a caller's fixed buffer, for the packets that are formatted on the RT path
// (the RSI <Sen> reply, the simulated controller's <Rob>): no heap, no locale, no exceptions.
// Once something does not fit, nothing more is written and size() is 0, so a caller checks once
// at the end.

#include <concepts>
#include <cstddef>
#include <cstring>
#include <string_view>

#include "mpos/text/number_text.hpp"

namespace mpos::text {

class BufferWriter {
 public:
  BufferWriter(char* buffer, std::size_t capacity) noexcept
      : buffer_(buffer), capacity_(capacity) {}

  void put(std::string_view text) noexcept {
    if (overflow_ || text.size() > capacity_ - size_) {
      overflow_ = true;
      return;
    }
    if (!text.empty()) {
      std::memcpy(buffer_ + size_, text.data(), text.size());
    }
    size_ += text.size();
  }

  // format_fixed (number_text.hpp): `decimals` after the point, zero without a sign.
  void put_fixed(double value, int decimals, TrailingZeros zeros = TrailingZeros::keep) noexcept {
    if (!overflow_) {
      advance(format_fixed(value, decimals, buffer_ + size_, capacity_ - size_, zeros));
    }
  }

  void put_shortest(double value) noexcept {
    if (!overflow_) {
      advance(format_shortest(value, buffer_ + size_, capacity_ - size_));
    }
  }

  template <std::integral Integer>
  void put_integer(Integer value) noexcept {
    if (!overflow_) {
      advance(format_integer(value, buffer_ + size_, capacity_ - size_));
    }
  }

  // The length written; 0 once something did not fit.
  std::size_t size() const noexcept { return overflow_ ? 0 : size_; }

 private:
  // Every number has at least one character: 0 means it did not fit.
  void advance(std::size_t written) noexcept {
    if (written == 0) {
      overflow_ = true;
    }
    size_ += written;
  }

  char* buffer_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool overflow_ = false;
};

}  // namespace mpos::text
