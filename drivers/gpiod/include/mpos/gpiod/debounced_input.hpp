#pragma once
// One digital input's level from its edges, debounced in software (GPIO uAPI v1 has no
// debounce): a new level counts once it has held for the debounce time, and then it counts from
// the edge that began it, so `changed_ns` is when the wire changed, not when we believed it.
// A pulse shorter than the debounce time is never seen. RT-safe: no heap, no clock of its own
// (the caller passes times on the edges' clock).

#include <cstdint>

#include "mpos/hal/digital_io.hpp"

namespace mpos::gpiod {

class DebouncedInput {
 public:
  DebouncedInput() noexcept = default;
  explicit DebouncedInput(std::int64_t debounce_ns) noexcept : debounce_ns_(debounce_ns) {}

  // A level read directly (at start, after a reopen): taken at once, no debounce. The change
  // time stays as it was when the level is the one already known.
  void reset(bool high, std::int64_t now_ns) noexcept;

  // An edge, in time order: the level after it and its timestamp. A repeat of the current
  // level is ignored (uAPI v1 can report two edges with the same level).
  void edge(bool high, std::int64_t at_ns) noexcept;

  // Accept a pending level that has held for the debounce time by `now_ns`.
  void settle(std::int64_t now_ns) noexcept;

  LineLevel level() const noexcept { return stable_; }

 private:
  std::int64_t debounce_ns_ = 0;
  bool raw_ = false;               // the level after the last edge
  std::int64_t raw_since_ns_ = 0;  // when that edge came
  bool known_ = false;             // a level was ever set
  LineLevel stable_;
};

}  // namespace mpos::gpiod
