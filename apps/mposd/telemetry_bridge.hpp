#pragma once
// mposd's telemetry, on the non-RT main loop: drains the RT side's ring of answered packets
// into Cycle samples, and publishes the status, latency statistics, faults and training results
// it is given. DDS writes never block (telemetry/README.md), and if DDS cannot start the daemon
// runs on without telemetry: the RT side only ever pushes into its ring.

#include <cstdint>
#include <memory>
#include <string>

#include "daemon_config.hpp"
#include "mpos/rt/pipeline.hpp"
#include "mpos/telemetry/publisher.hpp"

namespace mpos::daemon {

class TelemetryBridge {
 public:
  // Logs and carries on without DDS when it cannot start.
  explicit TelemetryBridge(const config::TelemetrySettings& settings);

  bool active() const { return publisher_ != nullptr; }
  const std::string& problem() const { return problem_; }

  // Drains the cycle ring (always, so it never fills needlessly) and publishes what it took.
  void drain_cycles(rt::Pipeline& pipeline);
  // Whether the periodic status is due (and takes the slot).
  bool status_due(std::int64_t now_ns);

  void publish(const telemetry::StatusRecord& status);
  void publish(const telemetry::LatencyRecord& latency);
  void publish(const telemetry::FaultRecord& fault);
  void publish(const telemetry::TrainingRecord& training);

  // Records that did not reach DDS, plus cycles the RT ring dropped.
  std::uint64_t drops(const rt::Pipeline& pipeline) const;
  std::uint64_t cycles_published() const { return cycles_; }

 private:
  std::unique_ptr<telemetry::Publisher> publisher_;
  std::string problem_;
  std::int64_t period_ns_;
  std::int64_t next_status_ns_ = 0;
  std::uint64_t cycles_ = 0;
};

// The RT side's cycle sample as the Cycle topic carries it.
telemetry::CycleRecord to_cycle_record(const rt::CycleSample& s);

}  // namespace mpos::daemon
