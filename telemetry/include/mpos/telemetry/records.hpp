#pragma once
// What mpos publishes as telemetry, as plain C++ values: the publisher takes these, the
// subscriber gives them back (no DDS type appears here). One record per topic of
// telemetry/idl/mpos_telemetry.idl; field meanings are documented there and in README.md.
//
// CycleRecord is a fixed-size value (no heap), so the RT side can hand it through a ring; the
// others own strings and vectors and are built on the non-RT side.
//
// Bounds (the IDL's): at most kMaxSignals signals, kMaxDofs DOFs, kMaxLatencySeries latency
// series; names at most kMaxNameLength bytes, texts kMaxTextLength bytes, DOF names 4 bytes.
// Longer names and texts are cut (at a UTF-8 character boundary); more entries than a bound
// make the publish call fail (counted as `invalid`), nothing is sent.

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos::telemetry {

inline constexpr std::size_t kMaxNameLength = 32;
inline constexpr std::size_t kMaxTextLength = 256;
inline constexpr std::size_t kMaxDofNameLength = 4;
inline constexpr std::size_t kMaxLatencySeries = 16;

// model_variant values besides 1 + i ("without signal i").
inline constexpr std::uint8_t kModelFull = 0;
inline constexpr std::uint8_t kModelOtherMask = 255;

// DDS could not be started (bad configuration, missing interface, no free participant index).
class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One RT cycle. Entries of delta_s/validity at and beyond `signals` are not sent and come back
// as 0.
struct CycleRecord {
  std::uint64_t ipoc = 0;
  std::int64_t t_ns = 0;  // mposd's CLOCK_MONOTONIC when the cycle's command was made
  std::int64_t packet_received_ns = 0;
  std::int64_t answer_sent_ns = 0;
  std::uint32_t signals = 0;  // entries of delta_s and validity in use, ≤ kMaxSignals
  std::array<double, kMaxSignals> delta_s{};
  std::array<std::uint8_t, kMaxSignals> validity{};  // mpos::SignalState per signal
  std::array<double, kMaxDofs> delta_r{};            // X Y Z mm, A B C deg
  std::array<double, kMaxDofs> correction_sent{};
  std::array<double, kMaxDofs> offset{};
  std::uint8_t state = 0;  // the loop state (mpos::rt::LoopState)
  std::uint8_t fault = 0;  // the fault code (mpos::rt::FaultCode), 0 = none
  std::uint8_t model_variant = kModelFull;

  bool operator==(const CycleRecord&) const = default;
};

struct SignalHealth {
  std::string name;
  double value = 0.0;
  std::uint8_t state = 0;  // mpos::SignalState

  bool operator==(const SignalHealth&) const = default;
};

struct StatusCounters {
  std::uint64_t packets = 0;
  std::uint64_t answers = 0;
  std::uint64_t late = 0;
  std::uint64_t lost = 0;
  std::uint64_t foreign = 0;
  std::uint64_t malformed = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t restarts = 0;
  std::uint64_t silences = 0;
  std::uint64_t ring_drops = 0;
  std::uint64_t compute_overruns = 0;
  std::uint64_t acquisition_overruns = 0;
  std::uint64_t telemetry_drops = 0;

  bool operator==(const StatusCounters&) const = default;
};

struct StatusRecord {
  std::string daemon;  // set on receipt; the publisher always sends its own daemon_id
  std::int64_t t_ns = 0;
  std::uint8_t state = 0;
  std::string state_name;  // e.g. "tracking", for displays that do not know the codes
  std::uint8_t fault = 0;
  std::uint64_t fault_detail = 0;  // the signal or DOF index (or value) the fault names
  std::string fault_text;
  std::string model_id;
  std::uint32_t model_version = 0;
  std::uint64_t signal_mask = 0;  // bit i: signal i is used by the active model
  std::vector<SignalHealth> signals;
  StatusCounters counters;
  bool robot_connected = false;

  bool operator==(const StatusRecord&) const = default;
};

struct TrainingRecord {
  std::string daemon;  // set on receipt
  std::int64_t t_ns = 0;
  std::vector<std::string> dofs;     // column names of J, e.g. "X"
  std::vector<std::string> signals;  // row names of J
  std::uint32_t n = 0;               // rows (signals)
  std::uint32_t m = 0;               // columns (DOFs)
  std::vector<double> j;             // n × m, row-major
  std::vector<double> r2;            // per DOF
  double r2_total = 0.0;
  std::vector<double> singular_values;
  std::string trace_file;
  std::string model_file;
  bool accepted = false;
  std::vector<std::string> warnings;

  bool operator==(const TrainingRecord&) const = default;
};

struct LatencySeries {
  std::string name;  // e.g. "answer", "compute", "acquisition_jitter"
  std::uint64_t count = 0;
  std::uint64_t p50_ns = 0;
  std::uint64_t p99_ns = 0;
  std::uint64_t max_ns = 0;

  bool operator==(const LatencySeries&) const = default;
};

// Statistics over one period only (not cumulative).
struct LatencyRecord {
  std::string daemon;     // set on receipt
  std::int64_t t_ns = 0;  // end of the period
  std::int64_t period_ns = 0;
  std::vector<LatencySeries> series;

  bool operator==(const LatencyRecord&) const = default;
};

struct FaultRecord {
  std::string daemon;  // set on receipt
  std::int64_t t_ns = 0;
  std::uint64_t ipoc = 0;
  std::uint32_t code = 0;
  std::uint64_t detail = 0;
  std::string text;

  bool operator==(const FaultRecord&) const = default;
};

}  // namespace mpos::telemetry
