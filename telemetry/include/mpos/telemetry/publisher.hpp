#pragma once
// Publishes mpos telemetry (Cycle, Status, TrainingResult, Latency, FaultEvent) over DDS.
//
// Never blocks its caller: best-effort writes do not wait, and reliable writers have a maximum
// blocking time of 0, so a write that would have to wait for a slow or stalled subscriber fails
// at once. A failed publish returns false and is counted (counters()); nothing is retried.
// The library's own conversion allocates nothing once each topic's buffers have grown to the
// largest record (Cycle, Status, Latency and FaultEvent buffers are fixed; TrainingResult's
// grow); Cyclone itself allocates a serialization buffer per write.
//
// Not an RT component: DDS serializes and sends in the calling thread. Call it from a non-RT
// thread. Calls for different topics may come from different threads; calls for one topic must
// not overlap. counters() may be called from any thread.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "mpos/telemetry/config.hpp"
#include "mpos/telemetry/records.hpp"

namespace mpos::telemetry {

struct TopicCounters {
  std::uint64_t written = 0;  // handed to DDS
  std::uint64_t failed = 0;   // DDS refused (e.g. a full reliable history: DDS_RETCODE_TIMEOUT)
  std::uint64_t invalid = 0;  // more entries than the IDL allows; not sent

  bool operator==(const TopicCounters&) const = default;
};

struct PublisherCounters {
  TopicCounters cycle;
  TopicCounters status;
  TopicCounters training;
  TopicCounters latency;
  TopicCounters fault;
  std::uint64_t cycles_decimated = 0;  // publish_cycle calls skipped by cycle_decimation
  std::int32_t last_error = 0;         // DDS return code of the last failed write (0: none)

  // Every record that did not reach DDS (the daemon's Status counter `telemetry_drops`).
  std::uint64_t drops() const noexcept {
    return cycle.failed + cycle.invalid + status.failed + status.invalid + training.failed +
           training.invalid + latency.failed + latency.invalid + fault.failed + fault.invalid;
  }
};

class Publisher {
 public:
  // Joins DDS and creates the topics and writers. Throws TelemetryError, naming the cause
  // (Cyclone's own message where it gave one), when DDS cannot be started.
  explicit Publisher(const PublisherConfig& config);
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;
  Publisher(Publisher&&) noexcept;
  Publisher& operator=(Publisher&&) noexcept;
  ~Publisher();

  // True when the record was handed to DDS, or skipped by decimation (only every
  // cycle_decimation-th call publishes, starting with the first).
  bool publish_cycle(const CycleRecord& record) noexcept;
  bool publish_status(const StatusRecord& record) noexcept;
  bool publish_training(const TrainingRecord& record) noexcept;
  bool publish_latency(const LatencyRecord& record) noexcept;
  bool publish_fault(const FaultRecord& record) noexcept;

  PublisherCounters counters() const noexcept;

  // Subscribers currently matched to the Cycle / Status writer (DDS publication-matched count).
  std::size_t cycle_subscribers() const noexcept;
  std::size_t status_subscribers() const noexcept;

  const PublisherConfig& config() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpos::telemetry
