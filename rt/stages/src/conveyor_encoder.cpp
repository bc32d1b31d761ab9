#include "mpos/rt/conveyor_encoder.hpp"

namespace mpos::rt {

void ConveyorEncoder::observe(const SignalFrame& frame, std::uint32_t slot,
                              const PoseVector& direction) noexcept {
  if (slot >= frame.count || !frame.valid(slot)) {
    window_.reset();
    return;
  }
  const std::int64_t at = frame.sample_ns[slot];
  if (window_.count() == 0) {
    first_ns_ = at;
  }
  const double t = static_cast<double>(at - first_ns_) * 1e-9;
  if (window_.count() == 0 || t > window_.newest_time()) {
    window_.push(t, frame.values[static_cast<Eigen::Index>(slot)] * direction);
  }
}

const PoseVector* ConveyorEncoder::velocity() noexcept {
  if (!window_.full()) {
    return nullptr;
  }
  PoseVector slope_se;
  window_.fit(velocity_, slope_se);
  return &velocity_;
}

}  // namespace mpos::rt
