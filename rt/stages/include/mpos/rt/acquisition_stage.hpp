#pragma once
// The acquisition stage's logic, one call per cycle: poll every signal source, then judge each
// sample — timeout, not finite, out of its range, an implausible jump — so the compute stage
// sees one frame with a state per signal. No heap, no locks, no I/O of its own (the sources'
// polls are non-blocking).

#include <array>
#include <cstdint>
#include <limits>

#include "mpos/hal/signal_frame.hpp"
#include "mpos/hal/signal_source.hpp"

namespace mpos::rt {

struct SignalLimits {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::int64_t timeout_ns = 100'000'000;
  double max_jump = std::numeric_limits<double>::infinity();
};

inline constexpr std::size_t kMaxSources = 8;

// After a jump, a signal that stays at its new level for this many fresh samples is believed
// again (a new part really is somewhere else); a single spike is not.
inline constexpr int kSettleSamples = 3;

class AcquisitionStage {
 public:
  // `count` signals; the sources must outlive the stage. Set up before the thread starts.
  void configure(std::uint32_t count, const std::array<SignalLimits, kMaxSignals>& limits);
  void add_source(SignalSource* source);  // at most kMaxSources
  std::uint32_t count() const noexcept { return frame_.count; }
  const std::array<SignalLimits, kMaxSignals>& limits() const noexcept { return limits_; }
  // The sources, in the order they were added (for status: each reports its own counts).
  std::size_t source_count() const noexcept { return source_count_; }
  const SignalSource& source(std::size_t i) const noexcept { return *sources_[i]; }

  // Polls the sources and judges the samples; returns the frame to push.
  const SignalFrame& step(std::int64_t now_ns) noexcept;

 private:
  SignalState judge(std::uint32_t i, std::int64_t now_ns, bool fresh) noexcept;

 public:
  // Samples judged invalid so far, per state (index = SignalState), for status.
  std::uint64_t invalid_count(SignalState s) const noexcept {
    return invalid_[static_cast<std::size_t>(s)];
  }

 private:
  SignalFrame frame_;
  std::array<SignalLimits, kMaxSignals> limits_{};
  std::array<double, kMaxSignals> last_good_{};
  std::array<bool, kMaxSignals> has_last_good_{};
  std::array<std::int64_t, kMaxSignals> last_judged_ns_{};
  std::array<double, kMaxSignals> jump_level_{};  // where a jumped signal went
  std::array<int, kMaxSignals> jump_samples_{};   // fresh samples seen near that level
  std::array<SignalSource*, kMaxSources> sources_{};
  std::size_t source_count_ = 0;
  std::array<std::uint64_t, 8> invalid_{};
};

}  // namespace mpos::rt
