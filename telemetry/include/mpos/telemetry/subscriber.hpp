#pragma once
// Reads mpos telemetry from DDS: what `mpos monitor` and `mpos record` are built on.
//
// With config.daemon_id set, only that daemon's samples are taken (the others are taken from DDS
// and dropped); empty takes every daemon's. Status, TrainingResult and FaultEvent are
// transient-local: a subscriber that starts after the daemon still gets the last Status and
// TrainingResult and the recent faults (up to 64 per daemon).
//
// One thread at a time (not thread-safe).

#include <chrono>
#include <cstddef>
#include <memory>
#include <vector>

#include "mpos/telemetry/config.hpp"
#include "mpos/telemetry/records.hpp"

namespace mpos::telemetry {

class Subscriber {
 public:
  // Joins DDS and creates the readers. Throws TelemetryError when DDS cannot be started.
  explicit Subscriber(const SubscriberConfig& config);
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;
  Subscriber(Subscriber&&) noexcept;
  Subscriber& operator=(Subscriber&&) noexcept;
  ~Subscriber();

  // Appends the cycles received since the last call, oldest first; returns how many. The reader
  // keeps config.cycle_history cycles per daemon: call at least that often.
  std::size_t take_cycles(std::vector<CycleRecord>& out);
  // Appends the fault events received since the last call, oldest first; returns how many.
  std::size_t take_faults(std::vector<FaultRecord>& out);

  // The newest sample received so far (kept across calls). False while none has arrived. With
  // several daemons (daemon_id empty), the one received last.
  bool latest_status(StatusRecord& out);
  bool latest_training(TrainingRecord& out);
  bool latest_latency(LatencyRecord& out);

  // Waits until any topic has data not yet taken, or the timeout passes; true if there is data.
  bool wait(std::chrono::milliseconds timeout);

  // Publishers currently matched to the Cycle / Status reader (DDS subscription-matched count).
  std::size_t cycle_publishers() const noexcept;
  std::size_t status_publishers() const noexcept;

  const SubscriberConfig& config() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpos::telemetry
