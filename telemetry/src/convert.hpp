#pragma once
// Internal: records to DDS samples (to_dds.cpp) and back (from_dds.cpp). A round trip gives the
// same record, except that the publisher's daemon id replaces `daemon`, names and texts longer
// than the IDL's bounds come back cut, and unused CycleRecord entries come back as 0.
//
// A sample's sequences and unbounded strings point into an Outgoing* buffer that the publisher
// keeps per topic, so a publish does not allocate once the buffers have grown (the fixed-size
// ones never do). A to_dds() fails (returns false, fills nothing usable) when the record has
// more entries than the IDL allows.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mpos/telemetry/records.hpp"
#include "mpos_telemetry.h"

namespace mpos::telemetry::detail {

struct OutgoingCycle {
  mpos_telemetry_Cycle sample{};
  std::array<double, kMaxSignals> delta_s{};
  std::array<std::uint8_t, kMaxSignals> validity{};
};

struct OutgoingStatus {
  mpos_telemetry_Status sample{};
  std::array<mpos_telemetry_SignalHealth, kMaxSignals> signals{};
  std::array<mpos_telemetry_Name, kMaxSignals> invalid_signals{};
  std::array<mpos_telemetry_SourceCounters, kMaxSources> sources{};
};

struct OutgoingTraining {
  mpos_telemetry_TrainingResult sample{};
  std::array<char[kMaxDofNameLength + 1], kMaxDofs> dofs{};
  std::array<mpos_telemetry_Name, kMaxSignals> signals{};
  std::vector<double> j;
  std::array<double, kMaxDofs> r2{};
  std::array<double, kMaxSignals> singular_values{};
  std::string trace_file;
  std::string model_file;
  std::unique_ptr<mpos_telemetry_Text[]> warnings;
  std::size_t warnings_capacity = 0;
};

struct OutgoingLatency {
  mpos_telemetry_Latency sample{};
  std::array<mpos_telemetry_LatencySeries, kMaxLatencySeries> series{};
};

struct OutgoingFault {
  mpos_telemetry_FaultEvent sample{};
};

// to_dds.cpp
// The IDL's Counters and StatusCounters hold the same counters under the same names; this
// copies them either way. Every field, in order: one left out here is a missing-initializer
// error, and one missing in either struct does not compile.
static_assert(sizeof(mpos_telemetry_Counters) == sizeof(StatusCounters));
template <typename To, typename From>
To convert_counters(const From& c) noexcept {
  return To{c.packets,
            c.answers,
            c.late,
            c.lost,
            c.foreign,
            c.malformed,
            c.send_errors,
            c.restarts,
            c.silences,
            c.ring_drops,
            c.compute_overruns,
            c.acquisition_overruns,
            c.telemetry_drops,
            c.stale,
            c.duplicates,
            c.out_of_sequence,
            c.opening,
            c.bad_values,
            c.resumed,
            c.training_drops,
            c.telemetry_cycles};
}

bool to_dds(const CycleRecord& in, const std::string& daemon, OutgoingCycle& out) noexcept;
bool to_dds(const StatusRecord& in, const std::string& daemon, OutgoingStatus& out) noexcept;
bool to_dds(const TrainingRecord& in, const std::string& daemon, OutgoingTraining& out);
bool to_dds(const LatencyRecord& in, const std::string& daemon, OutgoingLatency& out) noexcept;
bool to_dds(const FaultRecord& in, const std::string& daemon, OutgoingFault& out) noexcept;

// from_dds.cpp
void from_dds(const mpos_telemetry_Cycle& in, CycleRecord& out) noexcept;
void from_dds(const mpos_telemetry_Status& in, StatusRecord& out);
void from_dds(const mpos_telemetry_TrainingResult& in, TrainingRecord& out);
void from_dds(const mpos_telemetry_Latency& in, LatencyRecord& out);
void from_dds(const mpos_telemetry_FaultEvent& in, FaultRecord& out);

}  // namespace mpos::telemetry::detail
