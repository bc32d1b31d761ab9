#include "status_json.hpp"

#include "mpos/hal/dof.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos::daemon {

namespace {

nlohmann::json dof_json(const std::array<double, kMaxDofs>& values) {
  nlohmann::json j;
  for (std::size_t d = 0; d < kMaxDofs; ++d) {
    j[std::string(kDofNames[d])] = values[d];
  }
  return j;
}

nlohmann::json counters_json(const telemetry::StatusRecord& s) {
  nlohmann::json j;
  for (const telemetry::CounterName& c : telemetry::kStatusCounterNames) {
    j[c.name] = s.counters.*c.value;
  }
  return j;
}

nlohmann::json source_json(const SourceCounters& c) {
  return {{"received", c.received},
          {"malformed", c.malformed},
          {"lost", c.lost},
          {"stale", c.stale},
          {"foreign", c.foreign}};
}

}  // namespace

nlohmann::json status_json(const telemetry::StatusRecord& s) {
  nlohmann::json j;
  j["state"] = s.state_name;
  j["fault"] = s.fault_name;
  j["fault_detail"] = s.fault_detail;
  j["fault_text"] = s.fault_text;
  if (!s.fault_dof.empty()) {
    j["fault_dof"] = s.fault_dof;
  }
  j["robot_connected"] = s.robot_connected;
  j["model"] = s.model_id;
  j["model_version"] = s.model_version;
  j["model_variant"] = s.model_variant_name;
  j["ipoc"] = s.ipoc;
  j["invalid_signals"] = s.invalid_signals;
  j["delta_r"] = dof_json(s.delta_r);
  j["offset"] = dof_json(s.offset);
  j["robot"] = {{"applied", dof_json(s.robot.applied)},
                {"at_ipoc", s.robot.at_ipoc},
                {"link_fault", s.robot.link_fault},
                {"period_ms", s.robot.period_ms},
                {"delay", s.robot.delay}};
  nlohmann::json signals = nlohmann::json::array();
  for (const telemetry::SignalHealth& h : s.signals) {
    signals.push_back({{"name", h.name},
                       {"value", h.value},
                       {"state", to_string(static_cast<SignalState>(h.state))}});
  }
  j["signals"] = signals;
  j["counters"] = counters_json(s);
  nlohmann::json sources = nlohmann::json::array();
  for (const telemetry::SourceStatus& source : s.sources) {
    nlohmann::json one = source_json(source.counters);
    one["kind"] = source.kind;
    one["device"] = source.device;
    one["state"] = source.state;
    one["errors"] = source.errors;
    one["reopens"] = source.reopens;
    one["last_error"] = source.last_error;
    sources.push_back(one);
  }
  j["sources"] = sources;
  return j;
}

}  // namespace mpos::daemon
