// DDS samples to records: the subscriber's direction. Samples come from Cyclone's deserializer,
// which enforces the IDL's bounds; lengths are still clamped to the records' capacity.

#include <algorithm>
#include <iterator>

#include "convert.hpp"
#include "dds_common.hpp"

namespace mpos::telemetry::detail {

namespace {

template <std::size_t N>
std::string name_of(const char (&src)[N]) {
  return from_bounded(src, N);
}

template <typename Seq>
std::size_t length(const Seq& seq, std::size_t cap) noexcept {
  return seq._buffer == nullptr ? 0 : std::min<std::size_t>(seq._length, cap);
}

template <typename Seq>
std::vector<double> doubles(const Seq& seq, std::size_t cap) {
  const std::size_t n = length(seq, cap);
  return {seq._buffer, seq._buffer + n};
}

template <typename Seq>
std::vector<std::string> names(const Seq& seq, std::size_t cap) {
  std::vector<std::string> out;
  const std::size_t n = length(seq, cap);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(name_of(seq._buffer[i]));
  }
  return out;
}

std::string unbounded(const char* s) { return s == nullptr ? std::string() : std::string(s); }

}  // namespace

void from_dds(const mpos_telemetry_Cycle& in, CycleRecord& out) noexcept {
  out = CycleRecord{};
  out.ipoc = in.ipoc;
  out.t_ns = in.t_ns;
  out.packet_received_ns = in.packet_received_ns;
  out.answer_sent_ns = in.answer_sent_ns;
  const std::size_t n = std::min(length(in.delta_s, kMaxSignals), length(in.validity, kMaxSignals));
  out.signals = static_cast<std::uint32_t>(n);
  std::copy_n(in.delta_s._buffer, n, out.delta_s.begin());
  std::copy_n(in.validity._buffer, n, out.validity.begin());
  std::copy(std::begin(in.delta_r), std::end(in.delta_r), out.delta_r.begin());
  std::copy(std::begin(in.correction_sent), std::end(in.correction_sent),
            out.correction_sent.begin());
  std::copy(std::begin(in.offset), std::end(in.offset), out.offset.begin());
  out.state = in.state;
  out.fault = in.fault;
  out.model_variant = in.model_variant;
}

void from_dds(const mpos_telemetry_Status& in, StatusRecord& out) {
  out.daemon = name_of(in.daemon);
  out.t_ns = in.t_ns;
  out.state = in.state;
  out.state_name = name_of(in.state_name);
  out.fault = in.fault;
  out.fault_name = name_of(in.fault_name);
  out.fault_detail = in.fault_detail;
  out.fault_text = name_of(in.fault_text);
  out.fault_dof = name_of(in.fault_dof);
  out.model_id = name_of(in.model_id);
  out.model_version = in.model_version;
  out.model_variant = in.model_variant;
  out.model_variant_name = name_of(in.model_variant_name);
  out.ipoc = in.ipoc;
  out.invalid_signals = names(in.invalid_signals, kMaxSignals);
  out.signal_mask = in.signal_mask;
  const std::size_t n = length(in.signals, kMaxSignals);
  out.signals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const mpos_telemetry_SignalHealth& h = in.signals._buffer[i];
    out.signals[i] = SignalHealth{name_of(h.name), h.value, h.state};
  }
  std::copy(std::begin(in.delta_r), std::end(in.delta_r), out.delta_r.begin());
  std::copy(std::begin(in.offset), std::end(in.offset), out.offset.begin());
  std::copy(std::begin(in.robot.applied), std::end(in.robot.applied), out.robot.applied.begin());
  out.robot.at_ipoc = in.robot.at_ipoc;
  out.robot.link_fault = name_of(in.robot.link_fault);
  out.robot.period_ms = in.robot.period_ms;
  out.robot.delay = in.robot.delay;
  out.counters = convert_counters<StatusCounters>(in.counters);
  const std::size_t sources = length(in.sources, kMaxSources);
  out.sources.resize(sources);
  for (std::size_t i = 0; i < sources; ++i) {
    const mpos_telemetry_SourceCounters& from = in.sources._buffer[i];
    SourceStatus& to = out.sources[i];
    to.kind = name_of(from.kind);
    to.counters = {from.received, from.malformed, from.lost, from.stale, from.foreign};
    to.device = name_of(from.device);
    to.state = name_of(from.state);
    to.errors = from.errors;
    to.reopens = from.reopens;
    to.last_error = name_of(from.last_error);
  }
  out.robot_connected = in.robot_connected;
}

void from_dds(const mpos_telemetry_TrainingResult& in, TrainingRecord& out) {
  out.daemon = name_of(in.daemon);
  out.t_ns = in.t_ns;
  out.dofs = names(in.dofs, kMaxDofs);
  out.signals = names(in.signals, kMaxSignals);
  out.n = in.n;
  out.m = in.m;
  out.j = doubles(in.J, kMaxSignals * kMaxDofs);
  out.r2 = doubles(in.r2, kMaxDofs);
  out.r2_total = in.r2_total;
  out.singular_values = doubles(in.singular_values, kMaxSignals);
  out.trace_file = unbounded(in.trace_file);
  out.model_file = unbounded(in.model_file);
  out.accepted = in.accepted;
  out.warnings = names(in.warnings, in.warnings._length);
}

void from_dds(const mpos_telemetry_Latency& in, LatencyRecord& out) {
  out.daemon = name_of(in.daemon);
  out.t_ns = in.t_ns;
  out.period_ns = in.period_ns;
  const std::size_t n = length(in.series, kMaxLatencySeries);
  out.series.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const mpos_telemetry_LatencySeries& s = in.series._buffer[i];
    out.series[i] = LatencySeries{name_of(s.name), s.count, s.p50_ns, s.p99_ns, s.max_ns};
  }
}

void from_dds(const mpos_telemetry_FaultEvent& in, FaultRecord& out) {
  out.daemon = name_of(in.daemon);
  out.t_ns = in.t_ns;
  out.ipoc = in.ipoc;
  out.code = in.code;
  out.detail = in.detail;
  out.text = name_of(in.text);
}

}  // namespace mpos::telemetry::detail
