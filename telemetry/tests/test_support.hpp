#pragma once
// Shared by the telemetry tests: configurations (each test its own DDS domain, leased free at
// run time by tests/support/test_lease.hpp, the loopback interface, and a partition unique to
// the process, so concurrent runs on one machine do not see each other's samples) and example
// records with every field set.

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "mpos/telemetry/config.hpp"
#include "mpos/telemetry/records.hpp"
#include "test_lease.hpp"

namespace mpos::telemetry::testing {

// What each test uses a domain for; test_config() leases a free domain id for each.
enum Domain : std::uint32_t {
  kDomainRoundTripCycle = 40,
  kDomainRoundTripStatus = 41,
  kDomainRoundTripTraining = 42,
  kDomainRoundTripLatency = 43,
  kDomainRoundTripFault = 44,
  kDomainDaemonFilter = 45,
  kDomainBoundsCut = 46,
  kDomainDecimation = 47,
  kDomainCrossProcess = 50,
  kDomainStallKeepLast = 51,
  kDomainStallKeepAll = 52,
  kDomainLateStatus = 55,
  kDomainLateFaults = 56,
  kDomainLateTraining = 57,
  kDomainNoSubscriber = 60,
  kDomainInvalidInput = 61,
  kDomainStallLocal = 62,
  kDomainBadXml = 65,
  kDomainBadInterface = 66,
  kDomainConflict = 67,
  kDomainShared = 68,
};

inline std::string unique_partition() {
  return "mpos-test-" + std::to_string(static_cast<long>(::getpid()));
}

inline TelemetryConfig test_config(Domain purpose) {
  TelemetryConfig c;
  c.domain_id = mpos::test::domain_for(static_cast<int>(purpose));
  c.interface = "lo";
  c.partition = unique_partition();
  c.daemon_id = "test-daemon";
  return c;
}

// Polls `done` until it holds or `timeout` passes; true if it held.
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

inline CycleRecord make_cycle(std::uint64_t i, std::uint32_t signals = 5) {
  CycleRecord r;
  r.ipoc = 1'000'000 + i;
  r.t_ns = 5'000'000'000 + static_cast<std::int64_t>(i) * 4'000'000;
  r.packet_received_ns = r.t_ns - 150'000;
  r.answer_sent_ns = r.t_ns + 20'000;
  r.signals = signals;
  for (std::uint32_t s = 0; s < signals; ++s) {
    r.delta_s[s] = 0.001 * static_cast<double>(i) - 0.1 * s + 1.0 / 3.0;
    r.validity[s] = static_cast<std::uint8_t>((i + s) % 7);
  }
  for (std::size_t j = 0; j < kMaxDofs; ++j) {
    const double k = static_cast<double>(j + 1);
    r.delta_r[j] = 1e-3 * k * static_cast<double>(i % 13) - 0.004;
    r.correction_sent[j] = -2.5e-4 * k;
    r.offset[j] = 0.1 * k + 1e-9 * static_cast<double>(i);
  }
  r.state = static_cast<std::uint8_t>(i % 5);
  r.fault = static_cast<std::uint8_t>(i % 3);
  r.model_variant = static_cast<std::uint8_t>(i % 4);
  return r;
}

inline StatusRecord make_status(std::int64_t t_ns = 123'456'789) {
  StatusRecord s;
  s.daemon = "test-daemon";
  s.t_ns = t_ns;
  s.state = 2;
  s.state_name = "tracking";
  s.fault = 3;
  s.fault_name = "timeout";
  s.fault_detail = 1;
  s.fault_text = "signal s2 invalid: timeout";
  s.fault_dof = "Y";
  s.model_id = "cell4-2024-05-01";
  s.model_version = 7;
  s.model_variant = 3;
  s.model_variant_name = "without cam_x";
  s.ipoc = 4242;
  s.invalid_signals = {"cam_x", "cam_y"};
  s.signal_mask = 0b1011;
  s.signals = {
      {"laser_left", 12.5, 0}, {"laser_right", -3.25, 0}, {"cam_x", 0.0, 2}, {"cam_y", 1e-7, 0}};
  s.delta_r = {0.5, -0.25, 0.125, 0.0, 1e-3, -2.0};
  s.offset = {1.5, 2.5, -3.5, 0.25, 0.0, 0.75};
  s.robot = {{1.0, 2.0, 3.0, 0.1, 0.2, 0.3}, 4240, "none", 4.0, 17};
  s.counters = {1000, 999, 3, 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
  s.sources = {{"udp", {500, 1, 2, 3, 4}, "", "open", 0, 0, ""},
               {"can", {999, 0, 7, 0, 0}, "can0", "lost", 12, 3, "CAN bus-off"}};
  s.robot_connected = true;
  return s;
}

inline TrainingRecord make_training() {
  TrainingRecord t;
  t.daemon = "test-daemon";
  t.t_ns = 42;
  t.dofs = {"X", "Y", "Z"};
  t.signals = {"s1", "s2", "s3", "s4"};
  t.n = 4;
  t.m = 3;
  for (int i = 0; i < 12; ++i) {
    t.j.push_back(0.25 * i - 1.0 / 7.0);
  }
  t.r2 = {0.999, 0.98, 0.5};
  t.r2_total = 0.999 * 0.98 * 0.5;
  t.singular_values = {10.0, 3.0, 0.5, 1e-3};
  t.trace_file = "/var/lib/mpos/traces/train-0001.trace";
  t.model_file = "/var/lib/mpos/models/cell4.json";
  t.accepted = false;
  t.warnings = {"Z poorly observable: R² 0.5 < 0.9", "signal s4 barely varies"};
  return t;
}

inline LatencyRecord make_latency() {
  LatencyRecord l;
  l.daemon = "test-daemon";
  l.t_ns = 99'000'000'000;
  l.period_ns = 1'000'000'000;
  l.series = {{"answer", 250, 12'000, 48'000, 90'123},
              {"compute", 250, 8'000, 20'000, 31'000},
              {"acquisition_jitter", 250, 1'000, 5'000, 7'777}};
  return l;
}

inline FaultRecord make_fault(std::uint64_t i) {
  FaultRecord f;
  f.daemon = "test-daemon";
  f.t_ns = 7'000'000 + static_cast<std::int64_t>(i);
  f.ipoc = 500 + i;
  f.code = static_cast<std::uint32_t>(2 + i % 5);
  f.detail = i * 3;
  f.text = "fault number " + std::to_string(i) + ", with a comma and a \"quote\"";
  return f;
}

}  // namespace mpos::telemetry::testing
