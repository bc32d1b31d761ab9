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
#include "mpos/hal/model_variant.hpp"
#include "mpos/hal/signal_frame.hpp"
#include "mpos/hal/signal_source.hpp"

namespace mpos::telemetry {

inline constexpr std::size_t kMaxNameLength = 32;
inline constexpr std::size_t kMaxTextLength = 256;
inline constexpr std::size_t kMaxDofNameLength = 4;
inline constexpr std::size_t kMaxLatencySeries = 16;

inline constexpr std::size_t kMaxSources = 8;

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
  std::uint8_t state = 0;                          // the loop state (mpos::rt::LoopState)
  std::uint8_t fault = 0;                          // the fault code (mpos::rt::FaultCode), 0 = none
  std::uint8_t model_variant = kFullModelVariant;  // mpos/hal/model_variant.hpp

  bool operator==(const CycleRecord&) const = default;
};

struct SignalHealth {
  std::string name;
  double value = 0.0;
  std::uint8_t state = 0;  // mpos::SignalState

  bool operator==(const SignalHealth&) const = default;
};

// The daemon's counters since start: the RSI link's (rt::LinkCounters), the pipeline's and
// telemetry's. A counter added here must be added to kStatusCounterNames (the status reply and
// mpos monitor show it by that name) and to the IDL's Counters; the build fails until both are.
struct StatusCounters {
  std::uint64_t packets = 0;      // from the robot's address, parsed
  std::uint64_t answers = 0;      // replies sent
  std::uint64_t late = 0;         // replies sent more than a cycle after their packet
  std::uint64_t lost = 0;         // packets of the session missing by IPOC
  std::uint64_t foreign = 0;      // datagrams from other addresses or ports
  std::uint64_t malformed = 0;    // datagrams from the robot that did not parse
  std::uint64_t send_errors = 0;  // replies that could not be sent
  std::uint64_t restarts = 0;     // the robot began a new IPOC sequence
  std::uint64_t silences = 0;     // no packet of the session for silence_cycles
  std::uint64_t ring_drops = 0;   // values a consumer never got (rt::Pipeline::ring_drops)
  std::uint64_t compute_overruns = 0;
  std::uint64_t acquisition_overruns = 0;
  std::uint64_t telemetry_drops = 0;   // records that did not reach DDS, cycles the ring dropped
  std::uint64_t stale = 0;             // packets overtaken on the way: late, not lost
  std::uint64_t duplicates = 0;        // an IPOC that came before
  std::uint64_t out_of_sequence = 0;   // in no sequence of the session
  std::uint64_t opening = 0;           // answered while a session opened
  std::uint64_t bad_values = 0;        // packets with a value that was not a number
  std::uint64_t resumed = 0;           // the robot came back after a silence, same session
  std::uint64_t training_drops = 0;    // training trace rows the ring dropped
  std::uint64_t telemetry_cycles = 0;  // Cycle samples published

  bool operator==(const StatusCounters&) const = default;
};

// One name per counter, in StatusCounters' order.
struct CounterName {
  const char* name;
  std::uint64_t StatusCounters::*value;
};
inline constexpr std::array<CounterName, 21> kStatusCounterNames{{
    {"packets", &StatusCounters::packets},
    {"answers", &StatusCounters::answers},
    {"late_answers", &StatusCounters::late},
    {"lost_packets", &StatusCounters::lost},
    {"foreign_packets", &StatusCounters::foreign},
    {"malformed_packets", &StatusCounters::malformed},
    {"send_errors", &StatusCounters::send_errors},
    {"restarts", &StatusCounters::restarts},
    {"silences", &StatusCounters::silences},
    {"ring_drops", &StatusCounters::ring_drops},
    {"compute_overruns", &StatusCounters::compute_overruns},
    {"acquisition_overruns", &StatusCounters::acquisition_overruns},
    {"telemetry_drops", &StatusCounters::telemetry_drops},
    {"stale_packets", &StatusCounters::stale},
    {"duplicate_packets", &StatusCounters::duplicates},
    {"out_of_sequence_packets", &StatusCounters::out_of_sequence},
    {"opening_packets", &StatusCounters::opening},
    {"bad_value_packets", &StatusCounters::bad_values},
    {"resumed", &StatusCounters::resumed},
    {"training_drops", &StatusCounters::training_drops},
    {"telemetry_cycles", &StatusCounters::telemetry_cycles},
}};
static_assert(sizeof(StatusCounters) == kStatusCounterNames.size() * sizeof(std::uint64_t),
              "every status counter has its name in kStatusCounterNames");

// The robot's side of the RSI link, as the books of the answers it took show it.
struct RobotStatus {
  // What the robot holds, as its own Delay.D confirms, before the answer to packet at_ipoc: its
  // sum of the answers it took is exactly this (in 0.0001 steps). X Y Z mm, A B C deg.
  std::array<double, kMaxDofs> applied{};
  std::uint64_t at_ipoc = 0;
  std::string link_fault;  // why the robot must not move (rt::LinkFault's name), "none"
  double period_ms = 0.0;  // its measured packet period
  std::int64_t delay = 0;  // its Delay.D, as last read

  bool operator==(const RobotStatus&) const = default;
};

// One signal source's counts (hal/signal_source.hpp), by its kind: "udp", "rsi", "replay",
// "can", …, and how its device is doing (hal/device_lifecycle.hpp).
struct SourceStatus {
  std::string kind;
  SourceCounters counters;
  std::string device;          // "can0", "/dev/video0"; "" for a source with none
  std::string state = "open";  // open, lost (retried), closed (a reopen failed; retried)
  std::uint64_t errors = 0;    // device problems noted (error frames, timeouts, failed reads)
  std::uint64_t reopens = 0;
  std::string last_error;  // the last problem, "" none

  bool operator==(const SourceStatus&) const = default;
};

// The daemon's status: mposd builds it once, and both its `status` reply (JSON) and the DDS
// Status topic are made from it.
struct StatusRecord {
  std::string daemon;  // set on receipt; the publisher always sends its own daemon_id
  std::int64_t t_ns = 0;
  std::uint8_t state = 0;
  std::string state_name;  // e.g. "tracking", for displays that do not know the codes
  std::uint8_t fault = 0;
  std::string fault_name;          // e.g. "timeout", "none"
  std::uint64_t fault_detail = 0;  // the signal or DOF index (or value) the fault names
  std::string fault_text;          // empty without a fault
  std::string fault_dof;           // the DOF an unobservable fault names, else empty
  std::string model_id;
  std::uint32_t model_version = 0;
  std::uint8_t model_variant = kFullModelVariant;
  std::string model_variant_name;            // model_variant_name(): "full", "without cam_x", …
  std::uint64_t ipoc = 0;                    // of the newest robot packet the loop has seen
  std::vector<std::string> invalid_signals;  // model signals invalid in the newest cycle
  std::uint64_t signal_mask = 0;             // bit i: signal i is used by the active model
  std::vector<SignalHealth> signals;
  std::array<double, kMaxDofs> delta_r{};  // the newest cycle's Jᵀ·Δs
  std::array<double, kMaxDofs> offset{};   // the total correction so far
  RobotStatus robot;
  StatusCounters counters;
  std::vector<SourceStatus> sources;  // one per signal source, at most kMaxSources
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
