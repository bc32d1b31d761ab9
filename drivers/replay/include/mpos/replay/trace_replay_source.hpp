#pragma once
// Signals played back from an mpos-trace v1 file, for tests and debugging: each configured
// signal takes one of the trace's signal columns, and the rows are played at their recorded
// times (optionally looping). The trace is loaded at start-up; poll only indexes into it.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "mpos/hal/signal_source.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::replay {

struct ReplayChannel {
  std::string column;       // the trace's signal name
  std::size_t frame_index;  // slot in the SignalFrame
};

class TraceReplaySource final : public SignalSource {
 public:
  // Throws std::invalid_argument naming a column the trace does not have, or an empty trace.
  TraceReplaySource(Trace trace, const std::vector<ReplayChannel>& channels, bool loop);

  std::string_view kind() const noexcept override { return "replay"; }

  // The first poll starts the clock; row i is played from t[i] − t[0] after it.
  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override;

  // received: rows played (a row skipped because polls came slower than the trace is not lost:
  // the source plays what is due now).
  SourceCounters source_counters() const noexcept override {
    return {played_.load(std::memory_order_relaxed), 0, 0, 0, 0};
  }

  std::size_t row() const noexcept { return row_; }
  bool finished() const noexcept { return finished_; }

 private:
  Trace trace_;
  std::vector<std::pair<Eigen::Index, std::size_t>> columns_;  // trace column → frame slot
  bool loop_;
  std::int64_t start_ns_ = -1;
  std::size_t row_ = 0;
  std::size_t delivered_row_ = static_cast<std::size_t>(-1);
  bool finished_ = false;
  std::atomic<std::uint64_t> played_{0};
};

}  // namespace mpos::replay
