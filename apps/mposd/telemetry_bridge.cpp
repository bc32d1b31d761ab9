#include "telemetry_bridge.hpp"

#include <iostream>

namespace mpos::daemon {

telemetry::CycleRecord to_cycle_record(const rt::CycleSample& s) {
  telemetry::CycleRecord r;
  const rt::CorrectionCommand& c = s.command;
  r.ipoc = s.ipoc;
  r.t_ns = c.made_ns;
  r.packet_received_ns = s.received_ns;
  r.answer_sent_ns = s.answered_ns;
  r.signals = c.signals;
  for (std::uint32_t i = 0; i < c.signals && i < kMaxSignals; ++i) {
    r.delta_s[i] = c.delta_s[static_cast<Eigen::Index>(i)];
    r.validity[i] = static_cast<std::uint8_t>(c.signal_state[i]);
  }
  for (std::size_t d = 0; d < kMaxDofs; ++d) {
    const auto k = static_cast<Eigen::Index>(d);
    r.delta_r[d] = c.delta_r[k];
    r.correction_sent[d] = s.correction_sent[k];
    r.offset[d] = c.offset[k];
  }
  r.state = static_cast<std::uint8_t>(c.state);
  r.fault = static_cast<std::uint8_t>(c.fault);
  r.model_variant = c.model_variant;
  return r;
}

TelemetryBridge::TelemetryBridge(const config::TelemetrySettings& s)
    : period_ns_(std::int64_t{s.status_period_ms} * 1'000'000) {
  if (!s.enabled) {
    problem_ = "disabled in the configuration";
    return;
  }
  telemetry::PublisherConfig pc;
  pc.domain_id = static_cast<std::uint32_t>(s.domain_id);
  pc.interface = s.interface;
  pc.dds_config_xml = s.dds_config;
  pc.cycle_decimation = s.cycle_decimation;
  pc.daemon_id = s.daemon_id;
  pc.partition = s.partition;
  // A reliable writer serves best-effort and reliable (recording) subscribers alike; with a
  // maximum blocking time of 0 it never waits for either.
  pc.reliable_cycles = true;
  try {
    publisher_ = std::make_unique<telemetry::Publisher>(pc);
    std::cerr << "mposd: telemetry on DDS domain " << s.domain_id << " over '"
              << s.interface << "' as '" << s.daemon_id << "'\n";
  } catch (const telemetry::TelemetryError& e) {
    problem_ = e.what();
    std::cerr << "mposd: telemetry off: " << e.what() << "\n";
  }
}

void TelemetryBridge::drain_cycles(rt::Pipeline& pipeline) {
  rt::CycleSample s;
  while (pipeline.pop_cycle(s)) {
    if (publisher_) {
      publisher_->publish_cycle(to_cycle_record(s));
      ++cycles_;
    }
  }
}

bool TelemetryBridge::status_due(std::int64_t now_ns) {
  if (now_ns < next_status_ns_) {
    return false;
  }
  next_status_ns_ = now_ns + period_ns_;
  return true;
}

void TelemetryBridge::publish(const telemetry::StatusRecord& status) {
  if (publisher_) {
    publisher_->publish_status(status);
  }
}

void TelemetryBridge::publish(const telemetry::LatencyRecord& latency) {
  if (publisher_) {
    publisher_->publish_latency(latency);
  }
}

void TelemetryBridge::publish(const telemetry::FaultRecord& fault) {
  if (publisher_) {
    publisher_->publish_fault(fault);
  }
}

void TelemetryBridge::publish(const telemetry::TrainingRecord& training) {
  if (publisher_) {
    publisher_->publish_training(training);
  }
}

std::uint64_t TelemetryBridge::drops(const rt::Pipeline& pipeline) const {
  return pipeline.cycle_drops() + (publisher_ ? publisher_->counters().drops() : 0);
}

}  // namespace mpos::daemon
