#include "status_json.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace mpos::cellsim {

namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : nullptr; }

Json pose(const PoseVector& p) {
  Json j = Json::object();
  for (std::size_t d = 0; d < kMaxDofs; ++d) {
    j[std::string(kDofNames[d])] = number(p[static_cast<Eigen::Index>(d)]);
  }
  return j;
}

Json micros(std::int64_t ns) {
  return ns < 0 ? Json(nullptr) : Json(static_cast<double>(ns) / 1000.0);
}

double max_translation(const PoseVector& p) { return p.head<3>().cwiseAbs().maxCoeff(); }

// The controller's own limit checks: per kind the violations, the largest value seen and the
// limit (0: not checked), for X/Y/Z (mm) and A/B/C (deg).
Json monitor_json(const MonitorReport& r, const MonitorLimits& l) {
  const std::array<std::pair<double, double>, 4> limits{{{l.step_mm, l.step_deg},
                                                         {l.speed_mm_s, l.speed_deg_s},
                                                         {l.rate_mm_s, l.rate_deg_s},
                                                         {l.offset_mm, l.offset_deg}}};
  Json j;
  j["violations"] = r.total();
  for (std::size_t k = 0; k < limits.size(); ++k) {
    j[to_string(static_cast<Violation>(k))] = {{"violations", r.count[k]},
                                               {"worst_mm", r.worst_mm[k]},
                                               {"worst_deg", r.worst_deg[k]},
                                               {"limit_mm", limits[k].first},
                                               {"limit_deg", limits[k].second}};
  }
  j["first"] =
      r.total() == 0 ? Json(nullptr) : Json({{"kind", to_string(r.first)}, {"ipoc", r.first_ipoc}});
  return j;
}

}  // namespace

nlohmann::ordered_json status_json(const Snapshot& s, const std::vector<std::string>& sensor_names,
                                   const CellSimConfig& config) {
  Json j;
  j["ipoc"] = s.ipoc;
  j["cycles"] = s.cycles;
  j["t"] = s.t;
  j["cycle_ms"] = config.cycle_ms;
  j["mode"] = config.relative ? "relative" : "absolute";
  j["holdon"] = config.holdon;
  j["sensors_via"] = std::string(to_string(config.sensors));
  j["session"] = s.session;
  j["rsi"] = s.sending ? "on" : (s.stopped ? "stopped" : "paused");
  j["pause_left"] = s.pause_left;
  j["stopped"] = s.stopped;
  j["why"] = s.why;
  j["delay"] = s.delay;
  j["reported_pose"] = pose(s.reported);
  j["program_pose"] = pose(s.program);
  j["tool_pose"] = pose(s.tool);
  j["target_pose"] = pose(s.target);
  j["part_offset"] = pose(s.part_offset);
  j["conveyor_mm_s"] = {s.conveyor[0], s.conveyor[1], s.conveyor[2]};
  j["true_error"] = pose(s.true_error);
  j["true_error_max_mm"] = max_translation(s.true_error);
  j["correction"] = pose(s.correction);
  j["max_step"] = pose(s.max_step);
  j["max_total"] = pose(s.max_total);
  Json sensors = Json::array();
  for (std::size_t i = 0; i < s.sensor_count && i < sensor_names.size(); ++i) {
    sensors.push_back({{"name", sensor_names[i]},
                       {"value", number(s.sensor_values[i])},
                       {"fault", std::string(sim::to_string(s.faults[i]))},
                       {"fault_since_ipoc",
                        s.fault_since_ipoc[i] == 0 ? Json(nullptr) : Json(s.fault_since_ipoc[i])}});
  }
  j["sensors"] = sensors;
  const auto flag = [&s](double v) { return s.flags.received ? number(v) : Json(nullptr); };
  j["flags"] = {{"request", s.request},
                {"status", flag(s.flags.status)},
                {"done", flag(s.flags.done)},
                {"fault", flag(s.flags.fault)}};
  const Counters& c = s.counters;
  j["counters"] = {{"packets", c.packets},
                   {"answers", c.answers},
                   {"late", c.late},
                   {"consecutive_late", c.consecutive_late},
                   {"missing", c.missing},
                   {"late_arrived", c.late_arrived},
                   {"wrong_ipoc", c.wrong_ipoc},
                   {"duplicate", c.duplicate},
                   {"wrong_type", c.wrong_type},
                   {"malformed", c.malformed},
                   {"lost", c.lost},
                   {"delayed", c.delayed},
                   {"duplicated", c.duplicated},
                   {"strays", c.strays},
                   {"flood", c.flood},
                   {"udp_datagrams", c.udp_datagrams},
                   {"can_frames", c.can_frames},
                   {"can_error_frames", c.can_error_frames},
                   {"can_unencodable", c.can_unencodable},
                   {"overruns", c.overruns},
                   {"send_errors", c.send_errors}};
  j["latency_us"] = {{"last", micros(s.last_latency_ns)}, {"max", micros(s.max_latency_ns)}};
  j["net"] = {{"lose_left", s.lose_left},       {"delay_left", s.delay_left},
              {"delay_ms", s.delay_ms},         {"duplicate_left", s.duplicate_left},
              {"reorder_left", s.reorder_left}, {"flood_left", s.flood_left}};
  if (config.sensors == SensorTransport::kCan) {
    j["can"] = {{"interface", config.can_interface},
                {"base_id", config.can_base_id},
                {"fd", config.can_fd},
                {"error_periods_left", s.can_errors_left},
                {"bus_off", s.can_bus_off}};
  }
  j["monitor"] = monitor_json(s.monitor, config.limits);
  const ProgramInfo& p = s.program_info;
  Json program = {{"state", std::string(to_string(p.state))},
                  {"reason", p.reason},
                  {"timeout_s", p.timeout_s},
                  {"started_ipoc", p.started_ipoc == 0 ? Json(nullptr) : Json(p.started_ipoc)}};
  if (p.finished) {
    program["finished_ipoc"] = p.finished_ipoc;
    program["cycles"] = p.cycles;
    program["seconds"] = p.seconds;
    program["true_error"] = pose(p.true_error);
    program["true_error_max_mm"] = max_translation(p.true_error);
    program["loaded_error"] = p.loaded ? pose(p.loaded_error) : Json(nullptr);
    program["loaded_error_max_mm"] =
        p.loaded ? Json(max_translation(p.loaded_error)) : Json(nullptr);
  } else {
    program["finished_ipoc"] = nullptr;
    program["cycles"] = nullptr;
    program["seconds"] = nullptr;
    program["true_error"] = nullptr;
    program["true_error_max_mm"] = nullptr;
    program["loaded_error"] = nullptr;
    program["loaded_error_max_mm"] = nullptr;
  }
  j["program"] = program;
  return j;
}

}  // namespace mpos::cellsim
