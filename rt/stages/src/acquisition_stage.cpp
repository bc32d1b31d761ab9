#include "mpos/rt/acquisition_stage.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mpos::rt {

void AcquisitionStage::configure(std::uint32_t count,
                                 const std::array<SignalLimits, kMaxSignals>& limits) {
  if (count > kMaxSignals) {
    throw std::invalid_argument("more signals than the frame holds");
  }
  frame_ = SignalFrame{};
  frame_.count = count;
  frame_.state.fill(SignalState::kNoData);
  limits_ = limits;
  has_last_good_.fill(false);
  last_judged_ns_.fill(std::numeric_limits<std::int64_t>::min());
  jump_samples_.fill(0);
}

void AcquisitionStage::add_source(SignalSource* source) {
  if (source_count_ >= kMaxSources) {
    throw std::invalid_argument("too many signal sources");
  }
  sources_[source_count_++] = source;
}

// Sources set kValid when they deliver a value (or kNoData / kSourceError); the verdict here
// replaces kValid with what the value deserves, and is made again every cycle.
SignalState AcquisitionStage::judge(std::uint32_t i, std::int64_t now_ns, bool fresh) noexcept {
  const SignalState from_source = frame_.state[i];
  if (from_source == SignalState::kNoData || from_source == SignalState::kSourceError ||
      from_source == SignalState::kNotFinite) {
    return from_source;
  }
  const SignalLimits& lim = limits_[i];
  const double v = frame_.values[static_cast<Eigen::Index>(i)];
  if (now_ns - frame_.sample_ns[i] > lim.timeout_ns) {
    return SignalState::kTimeout;
  }
  if (!std::isfinite(v)) {
    return SignalState::kNotFinite;
  }
  if (v < lim.min || v > lim.max) {
    return SignalState::kOutOfRange;
  }
  if (!fresh) {
    return from_source;  // the verdict on this sample stands
  }
  if (!has_last_good_[i] || std::abs(v - last_good_[i]) <= lim.max_jump) {
    jump_samples_[i] = 0;
    last_good_[i] = v;
    has_last_good_[i] = true;
    return SignalState::kValid;
  }
  if (jump_samples_[i] > 0 && std::abs(v - jump_level_[i]) <= lim.max_jump) {
    ++jump_samples_[i];
  } else {
    jump_level_[i] = v;
    jump_samples_[i] = 1;
  }
  if (jump_samples_[i] >= kSettleSamples) {
    jump_samples_[i] = 0;
    last_good_[i] = v;
    return SignalState::kValid;
  }
  return SignalState::kImplausible;
}

const SignalFrame& AcquisitionStage::step(std::int64_t now_ns) noexcept {
  for (std::size_t s = 0; s < source_count_; ++s) {
    sources_[s]->poll(now_ns, frame_);
  }
  for (std::uint32_t i = 0; i < frame_.count; ++i) {
    const bool fresh = frame_.sample_ns[i] != last_judged_ns_[i];
    const SignalState verdict = judge(i, now_ns, fresh);
    if (fresh && verdict != SignalState::kValid) {
      ++invalid_[static_cast<std::size_t>(verdict)];
    }
    frame_.state[i] = verdict;
    last_judged_ns_[i] = frame_.sample_ns[i];
  }
  ++frame_.sequence;
  frame_.timestamp_ns = now_ns;
  return frame_;
}

}  // namespace mpos::rt
