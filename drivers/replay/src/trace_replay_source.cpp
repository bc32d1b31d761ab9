#include "mpos/replay/trace_replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpos::replay {

TraceReplaySource::TraceReplaySource(Trace trace, const std::vector<ReplayChannel>& channels,
                                     bool loop)
    : trace_(std::move(trace)), loop_(loop) {
  if (trace_.samples() == 0) {
    throw std::invalid_argument("the replay trace has no samples");
  }
  for (const ReplayChannel& c : channels) {
    const auto it = std::find(trace_.signals.begin(), trace_.signals.end(), c.column);
    if (it == trace_.signals.end()) {
      throw std::invalid_argument("the replay trace has no signal '" + c.column + "'");
    }
    columns_.emplace_back(static_cast<Eigen::Index>(it - trace_.signals.begin()), c.frame_index);
  }
}

void TraceReplaySource::poll(std::int64_t now_ns, SignalFrame& frame) noexcept {
  if (start_ns_ < 0) {
    start_ns_ = now_ns;
  }
  const std::size_t k = trace_.samples();
  const double t0 = trace_.t[0];
  const double span = trace_.t[static_cast<Eigen::Index>(k - 1)] - t0;
  double elapsed = static_cast<double>(now_ns - start_ns_) * 1e-9;
  if (loop_ && span > 0.0 && elapsed > span) {
    const double laps = std::floor(elapsed / span);
    elapsed -= laps * span;
    if (elapsed < trace_.t[static_cast<Eigen::Index>(row_)] - t0) {
      row_ = 0;  // a new lap
    }
  }
  while (row_ + 1 < k && trace_.t[static_cast<Eigen::Index>(row_ + 1)] - t0 <= elapsed) {
    ++row_;
  }
  finished_ = !loop_ && row_ + 1 == k;
  if (row_ == delivered_row_) {
    return;  // no new sample: let it age
  }
  delivered_row_ = row_;
  played_.store(played_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  for (const auto& [column, slot] : columns_) {
    frame.values[static_cast<Eigen::Index>(slot)] =
        trace_.s(static_cast<Eigen::Index>(row_), column);
    frame.sample_ns[slot] = now_ns;
    frame.state[slot] = SignalState::kValid;  // NaN rows are judged not finite downstream
  }
}

}  // namespace mpos::replay
