// Records to DDS samples: the publisher's direction.

#include <algorithm>
#include <cstring>

#include "convert.hpp"
#include "dds_common.hpp"

namespace mpos::telemetry::detail {

namespace {

template <typename Seq, typename T>
void point(Seq& seq, T* buffer, std::size_t length) noexcept {
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(length);
  seq._maximum = static_cast<std::uint32_t>(length);
  seq._release = false;
}

template <std::size_t N>
void copy_name(char (&dst)[N], const std::string& text) noexcept {
  copy_bounded(dst, N, text);
}

}  // namespace

bool to_dds(const CycleRecord& in, const std::string& daemon, OutgoingCycle& out) noexcept {
  if (in.signals > kMaxSignals) {
    return false;
  }
  mpos_telemetry_Cycle& s = out.sample;
  copy_name(s.daemon, daemon);
  s.ipoc = in.ipoc;
  s.t_ns = in.t_ns;
  s.packet_received_ns = in.packet_received_ns;
  s.answer_sent_ns = in.answer_sent_ns;
  std::copy_n(in.delta_s.begin(), in.signals, out.delta_s.begin());
  std::copy_n(in.validity.begin(), in.signals, out.validity.begin());
  point(s.delta_s, out.delta_s.data(), in.signals);
  point(s.validity, out.validity.data(), in.signals);
  std::copy(in.delta_r.begin(), in.delta_r.end(), std::begin(s.delta_r));
  std::copy(in.correction_sent.begin(), in.correction_sent.end(), std::begin(s.correction_sent));
  std::copy(in.offset.begin(), in.offset.end(), std::begin(s.offset));
  s.state = in.state;
  s.fault = in.fault;
  s.model_variant = in.model_variant;
  return true;
}

bool to_dds(const StatusRecord& in, const std::string& daemon, OutgoingStatus& out) noexcept {
  if (in.signals.size() > kMaxSignals || in.invalid_signals.size() > kMaxSignals ||
      in.sources.size() > kMaxSources) {
    return false;
  }
  mpos_telemetry_Status& s = out.sample;
  copy_name(s.daemon, daemon);
  s.t_ns = in.t_ns;
  s.state = in.state;
  copy_name(s.state_name, in.state_name);
  s.fault = in.fault;
  copy_name(s.fault_name, in.fault_name);
  s.fault_detail = in.fault_detail;
  copy_name(s.fault_text, in.fault_text);
  copy_name(s.fault_dof, in.fault_dof);
  copy_name(s.model_id, in.model_id);
  s.model_version = in.model_version;
  s.model_variant = in.model_variant;
  copy_name(s.model_variant_name, in.model_variant_name);
  s.ipoc = in.ipoc;
  for (std::size_t i = 0; i < in.invalid_signals.size(); ++i) {
    copy_name(out.invalid_signals[i], in.invalid_signals[i]);
  }
  point(s.invalid_signals, out.invalid_signals.data(), in.invalid_signals.size());
  s.signal_mask = in.signal_mask;
  for (std::size_t i = 0; i < in.signals.size(); ++i) {
    mpos_telemetry_SignalHealth& h = out.signals[i];
    copy_name(h.name, in.signals[i].name);
    h.value = in.signals[i].value;
    h.state = in.signals[i].state;
  }
  point(s.signals, out.signals.data(), in.signals.size());
  std::copy(in.delta_r.begin(), in.delta_r.end(), std::begin(s.delta_r));
  std::copy(in.offset.begin(), in.offset.end(), std::begin(s.offset));
  std::copy(in.robot.applied.begin(), in.robot.applied.end(), std::begin(s.robot.applied));
  s.robot.at_ipoc = in.robot.at_ipoc;
  copy_name(s.robot.link_fault, in.robot.link_fault);
  s.robot.period_ms = in.robot.period_ms;
  s.robot.delay = in.robot.delay;
  s.counters = convert_counters<mpos_telemetry_Counters>(in.counters);
  for (std::size_t i = 0; i < in.sources.size(); ++i) {
    const SourceStatus& from = in.sources[i];
    mpos_telemetry_SourceCounters& to = out.sources[i];
    copy_name(to.kind, from.kind);
    to.received = from.counters.received;
    to.malformed = from.counters.malformed;
    to.lost = from.counters.lost;
    to.stale = from.counters.stale;
    to.foreign = from.counters.foreign;
    copy_name(to.device, from.device);
    copy_name(to.state, from.state);
    to.errors = from.errors;
    to.reopens = from.reopens;
    copy_name(to.last_error, from.last_error);
  }
  point(s.sources, out.sources.data(), in.sources.size());
  s.robot_connected = in.robot_connected;
  return true;
}

bool to_dds(const TrainingRecord& in, const std::string& daemon, OutgoingTraining& out) {
  if (in.dofs.size() > kMaxDofs || in.signals.size() > kMaxSignals || in.r2.size() > kMaxDofs ||
      in.singular_values.size() > kMaxSignals || in.n > kMaxSignals || in.m > kMaxDofs ||
      in.j.size() != static_cast<std::size_t>(in.n) * in.m) {
    return false;
  }
  mpos_telemetry_TrainingResult& s = out.sample;
  copy_name(s.daemon, daemon);
  s.t_ns = in.t_ns;
  for (std::size_t i = 0; i < in.dofs.size(); ++i) {
    copy_name(out.dofs[i], in.dofs[i]);
  }
  point(s.dofs, out.dofs.data(), in.dofs.size());
  for (std::size_t i = 0; i < in.signals.size(); ++i) {
    copy_name(out.signals[i], in.signals[i]);
  }
  point(s.signals, out.signals.data(), in.signals.size());
  s.n = in.n;
  s.m = in.m;
  out.j.assign(in.j.begin(), in.j.end());
  point(s.J, out.j.data(), out.j.size());
  std::copy(in.r2.begin(), in.r2.end(), out.r2.begin());
  point(s.r2, out.r2.data(), in.r2.size());
  s.r2_total = in.r2_total;
  std::copy(in.singular_values.begin(), in.singular_values.end(), out.singular_values.begin());
  point(s.singular_values, out.singular_values.data(), in.singular_values.size());
  out.trace_file = in.trace_file;
  out.model_file = in.model_file;
  s.trace_file = out.trace_file.data();
  s.model_file = out.model_file.data();
  s.accepted = in.accepted;
  if (out.warnings_capacity < in.warnings.size()) {
    out.warnings = std::make_unique<mpos_telemetry_Text[]>(in.warnings.size());
    out.warnings_capacity = in.warnings.size();
  }
  for (std::size_t i = 0; i < in.warnings.size(); ++i) {
    copy_name(out.warnings[i], in.warnings[i]);
  }
  point(s.warnings, out.warnings.get(), in.warnings.size());
  return true;
}

bool to_dds(const LatencyRecord& in, const std::string& daemon, OutgoingLatency& out) noexcept {
  if (in.series.size() > kMaxLatencySeries) {
    return false;
  }
  mpos_telemetry_Latency& s = out.sample;
  copy_name(s.daemon, daemon);
  s.t_ns = in.t_ns;
  s.period_ns = in.period_ns;
  for (std::size_t i = 0; i < in.series.size(); ++i) {
    const LatencySeries& from = in.series[i];
    mpos_telemetry_LatencySeries& to = out.series[i];
    copy_name(to.name, from.name);
    to.count = from.count;
    to.p50_ns = from.p50_ns;
    to.p99_ns = from.p99_ns;
    to.max_ns = from.max_ns;
  }
  point(s.series, out.series.data(), in.series.size());
  return true;
}

bool to_dds(const FaultRecord& in, const std::string& daemon, OutgoingFault& out) noexcept {
  mpos_telemetry_FaultEvent& s = out.sample;
  copy_name(s.daemon, daemon);
  s.t_ns = in.t_ns;
  s.ipoc = in.ipoc;
  s.code = in.code;
  s.detail = in.detail;
  copy_name(s.text, in.text);
  return true;
}

}  // namespace mpos::telemetry::detail
