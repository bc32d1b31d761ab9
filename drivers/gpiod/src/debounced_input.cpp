#include "mpos/gpiod/debounced_input.hpp"

namespace mpos::gpiod {

void DebouncedInput::reset(bool high, std::int64_t now_ns) noexcept {
  raw_ = high;
  raw_since_ns_ = now_ns;
  if (!known_ || stable_.high != high) {
    stable_ = {high, now_ns};
  }
  known_ = true;
}

void DebouncedInput::edge(bool high, std::int64_t at_ns) noexcept {
  // The level before this edge may have held long enough to count, even if it ends now.
  settle(at_ns);
  if (known_ && high == raw_) {
    return;
  }
  raw_ = high;
  raw_since_ns_ = at_ns;
  known_ = true;
  settle(at_ns);
}

void DebouncedInput::settle(std::int64_t now_ns) noexcept {
  if (known_ && raw_ != stable_.high && now_ns - raw_since_ns_ >= debounce_ns_) {
    stable_ = {raw_, raw_since_ns_};
  }
}

}  // namespace mpos::gpiod
