#include "daemon_config.hpp"

#include <algorithm>
#include <cstdlib>
#include <unordered_map>

#include "mpos/hal/signal_frame.hpp"
#include "mpos/training/trace.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

namespace {

void read_thread(const MapReader& parent, const char* key, ThreadConfig& t) {
  if (!parent.has(key)) {
    return;
  }
  const MapReader r(parent.child(key), parent.file(), parent.path_of(key), {"priority", "cpu"});
  r.optional("priority", t.priority, 0, 99);
  r.optional("cpu", t.cpu, -1, 1023);
}

void read_rt(const MapReader& top, RtConfig& rt) {
  if (!top.has("rt")) {
    return;
  }
  const MapReader r(
      top.child("rt"), top.file(), "rt",
      {"require_rt", "lock_memory", "cpu_dma_latency", "stack_prefault_kib", "threads"});
  r.optional("require_rt", rt.require_rt);
  r.optional("lock_memory", rt.lock_memory);
  r.optional("cpu_dma_latency", rt.cpu_dma_latency);
  r.optional("stack_prefault_kib", rt.stack_prefault_kib, 0, 65536);
  if (r.has("threads")) {
    const MapReader t(r.child("threads"), r.file(), "rt.threads",
                      {"rsi", "compute", "acquisition"});
    read_thread(t, "rsi", rt.rsi);
    read_thread(t, "compute", rt.compute);
    read_thread(t, "acquisition", rt.acquisition);
  }
}

// A list of names, each at most once (hashed: a list of any length is checked in linear time).
std::vector<std::string> read_string_list(const MapReader& r, const char* key) {
  std::vector<std::string> out;
  const YAML::Node n = r.child(key);
  if (!n) {
    return out;
  }
  if (!n.IsSequence()) {
    r.fail_key(key, "expected a list, e.g. [a, b]");
  }
  std::unordered_map<std::string, YAML::Node> seen;
  seen.reserve(n.size());
  for (const auto& item : n) {
    if (!item.IsScalar()) {
      r.fail(item, "'" + r.path_of(key) + "': expected a name");
    }
    const auto [it, inserted] = seen.emplace(item.Scalar(), item);
    if (!inserted) {
      r.fail(item, "'" + r.path_of(key) + "': " + shown(item.Scalar()) +
                       " is listed twice (first at " + r.where(it->second) + ")");
    }
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<Dof> read_dof_list(const MapReader& r, const char* key);

void read_robot(const MapReader& top, RobotConfig& robot) {
  if (!top.has("robot")) {
    return;
  }
  const MapReader r(top.child("robot"), top.file(), "robot",
                    {"listen_address", "listen_port", "robot_address", "cycle_ms", "sensor_type",
                     "correction_mode", "silence_cycles", "dofs", "input_tags", "status_tag",
                     "done_tag", "fault_tag", "request_tag"});
  r.optional("listen_address", robot.listen_address);
  r.optional("listen_port", robot.listen_port, 1, 65535);
  r.optional("robot_address", robot.robot_address);
  r.optional("cycle_ms", robot.cycle_ms, 1, 100);
  if (robot.cycle_ms != 4 && robot.cycle_ms != 12) {
    r.fail_key("cycle_ms", "RSI runs at 4 ms (KRC4 IPO_FAST) or 12 ms (KRC2, IPO)");
  }
  r.optional("sensor_type", robot.sensor_type);
  robot.mode = r.choice("correction_mode", {"relative", "absolute"}, 0) == 0
                   ? CorrectionMode::kRelative
                   : CorrectionMode::kAbsolute;
  r.optional("silence_cycles", robot.silence_cycles, 1, 1000);
  if (r.has("dofs")) {
    robot.dofs = read_dof_list(r, "dofs");
  }
  robot.input_tags = read_string_list(r, "input_tags");
  r.optional("status_tag", robot.status_tag);
  r.optional("done_tag", robot.done_tag);
  r.optional("fault_tag", robot.fault_tag);
  r.optional("request_tag", robot.request_tag);
  if (!robot.request_tag.empty() && std::find(robot.input_tags.begin(), robot.input_tags.end(),
                                              robot.request_tag) == robot.input_tags.end()) {
    r.fail_key("request_tag", "'" + robot.request_tag + "' is not one of robot.input_tags");
  }
}

std::vector<Dof> read_dof_list(const MapReader& r, const char* key) {
  std::vector<Dof> dofs;
  for (const std::string& name : read_string_list(r, key)) {
    const auto d = dof_from_name(name);
    if (!d) {
      r.fail_key(key, "unknown DOF '" + name + "' (X, Y, Z, A, B or C)");
    }
    dofs.push_back(*d);
  }
  if (dofs.empty()) {
    r.fail_key(key, "at least one DOF");
  }
  return dofs;
}

void read_signals(const MapReader& top, DaemonConfig& cfg) {
  const YAML::Node list = top.child("signals");
  if (!list) {
    return;
  }
  if (!list.IsSequence()) {
    top.fail_key("signals", "expected a list of signals");
  }
  if (list.size() > kMaxSignals) {
    top.fail_key("signals",
                 std::to_string(list.size()) + " signals; at most " + std::to_string(kMaxSignals));
  }
  std::unordered_map<std::string, YAML::Node> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "signals[" + std::to_string(i) + "]";
    const MapReader r(
        list[i], top.file(), path,
        {"name", "source", "tag", "channel", "column", "min", "max", "timeout_ms", "max_jump"});
    SignalConfig s;
    r.required("name", s.name);
    if (!is_valid_signal_name(s.name)) {
      r.fail_key("name", "'" + s.name + "' is not made of [A-Za-z0-9_.-]+");
    }
    const auto [first, inserted] = names.emplace(s.name, r.child("name"));
    if (!inserted) {
      r.fail_key("name", "signal '" + s.name + "' is defined twice (first at " +
                             r.where(first->second) + ")");
    }
    if (!r.has("source")) {
      r.fail_key("source", "missing (required: rsi, udp or replay)");
    }
    const std::size_t kind = r.choice("source", {"rsi", "udp", "replay"}, 0);
    s.source = kind == 0   ? SourceKind::kRsiTag
               : kind == 1 ? SourceKind::kUdpStream
                           : SourceKind::kReplay;
    if (s.source == SourceKind::kRsiTag) {
      r.required("tag", s.tag);
      const auto& tags = cfg.robot.input_tags;
      if (std::find(tags.begin(), tags.end(), s.tag) == tags.end()) {
        r.fail_key("tag", "'" + s.tag + "' is not one of robot.input_tags");
      }
    } else if (r.has("tag")) {
      r.fail_key("tag", "only for source: rsi");
    }
    if (s.source == SourceKind::kUdpStream) {
      if (!r.has("channel")) {
        r.fail_key("channel", "missing (required for source: udp)");
      }
      r.optional("channel", s.channel, 0, 255);
    } else if (r.has("channel")) {
      r.fail_key("channel", "only for source: udp");
    }
    s.column = s.name;
    if (s.source == SourceKind::kReplay) {
      if (cfg.replay.trace.empty()) {
        r.fail_key("source", "replay needs the trace to play: set replay.trace");
      }
      r.optional("column", s.column);
    } else if (r.has("column")) {
      r.fail_key("column", "only for source: replay");
    }
    constexpr double kHuge = 1e12;
    r.optional("min", s.min, -kHuge, kHuge);
    r.optional("max", s.max, -kHuge, kHuge);
    if (!(s.min < s.max)) {
      r.fail_key("max", "must be greater than min");
    }
    r.optional("timeout_ms", s.timeout_ms, 0.1, 60000.0);
    r.optional("max_jump", s.max_jump, 0.0, kHuge);
    if (s.max_jump == 0.0) {
      r.fail_key("max_jump", "must be positive (leave it out for no plausibility bound)");
    }
    cfg.signals.push_back(s);
  }
}

void read_positioning(const MapReader& top, PositioningConfig& p) {
  if (!top.has("positioning")) {
    return;
  }
  const MapReader r(top.child("positioning"), top.file(), "positioning",
                    {"tolerance_mm", "tolerance_deg", "hold_ms", "timeout_s"});
  r.optional("tolerance_mm", p.tolerance_mm, 1e-5, 10.0);
  r.optional("tolerance_deg", p.tolerance_deg, 1e-6, 1.0);
  r.optional("hold_ms", p.hold_ms, 0.0, 10000.0);
  r.optional("timeout_s", p.timeout_s, 0.1, 3600.0);
}

void read_training(const MapReader& top, DaemonConfig& cfg) {
  TrainingConfig& t = cfg.training;
  if (top.has("training")) {
    const MapReader r(top.child("training"), top.file(), "training",
                      {"dofs", "range_mm", "range_deg", "speed_mm_s", "speed_deg_s",
                       "settle_cycles", "nominal_cycles", "min_r2", "directory"});
    if (r.has("dofs")) {
      t.dofs = read_dof_list(r, "dofs");
    }
    r.optional("range_mm", t.range_mm, 1e-3, 100.0);
    r.optional("range_deg", t.range_deg, 1e-4, 10.0);
    r.optional("speed_mm_s", t.speed_mm_s, 1e-3, 100.0);
    r.optional("speed_deg_s", t.speed_deg_s, 1e-4, 10.0);
    r.optional("settle_cycles", t.settle_cycles, 0, 10000);
    r.optional("nominal_cycles", t.nominal_cycles, 1, 10000);
    r.optional("min_r2", t.min_r2, 0.0, 1.0);
    r.optional("directory", t.directory);
    for (Dof d : t.dofs) {
      if (std::find(cfg.robot.dofs.begin(), cfg.robot.dofs.end(), d) == cfg.robot.dofs.end()) {
        r.fail_key("dofs", std::string("training moves ") + std::string(dof_name(d)) +
                               ", which robot.dofs does not drive");
      }
    }
  }
  // The training motion must pass the same safety limits as any other.
  const double cycle_s = cfg.robot.cycle_ms / 1000.0;
  if (t.speed_mm_s * cycle_s > cfg.limits.max_step_mm || t.speed_mm_s > cfg.limits.max_rate_mm_s ||
      t.speed_deg_s * cycle_s > cfg.limits.max_step_deg ||
      t.speed_deg_s > cfg.limits.max_rate_deg_s) {
    top.fail_key("training", "the training speed exceeds limits.max_step_* or limits.max_rate_*");
  }
  if (t.range_mm > cfg.limits.max_offset_mm || t.range_deg > cfg.limits.max_offset_deg) {
    top.fail_key("training", "the training range exceeds limits.max_offset_*");
  }
}

}  // namespace

DaemonConfig load_daemon_config(const std::string& file) {
  DaemonConfig cfg;
  cfg.file = file;
  const YAML::Node root = load_yaml(file);
  const MapReader top(root, file, "",
                      {"rt", "robot", "acquisition_hz", "signals", "udp_stream", "replay", "model",
                       "controller", "limits", "positioning", "training", "telemetry", "control"});
  read_rt(top, cfg.rt);
  read_robot(top, cfg.robot);
  top.optional("acquisition_hz", cfg.acquisition_hz, 1.0, 10000.0);
  if (top.has("replay")) {
    const MapReader r(top.child("replay"), file, "replay", {"trace", "loop"});
    r.required("trace", cfg.replay.trace);
    r.optional("loop", cfg.replay.loop);
  }
  read_signals(top, cfg);
  if (top.has("udp_stream")) {
    const MapReader r(top.child("udp_stream"), file, "udp_stream", {"listen_address", "port"});
    r.optional("listen_address", cfg.udp_stream.listen_address);
    r.optional("port", cfg.udp_stream.port, 1, 65535);
  }
  top.optional("model", cfg.model);
  if (top.has("controller")) {
    const MapReader r(
        top.child("controller"), file, "controller",
        {"kind", "kp", "gain", "delay_cycles", "lag_ms", "max_speed_mm_s", "max_speed_deg_s"});
    cfg.controller.kind = r.choice("kind", {"predictive", "proportional"}, 0) == 0
                              ? ControllerKind::kPredictive
                              : ControllerKind::kProportional;
    r.optional("kp", cfg.controller.kp, 1e-6, 1.0);
    r.optional("gain", cfg.controller.gain, 1e-3, 1.0);
    r.optional("delay_cycles", cfg.controller.delay_cycles, 0, 63);
    r.optional("lag_ms", cfg.controller.lag_ms, 0.0, 1000.0);
    r.optional("max_speed_mm_s", cfg.controller.max_speed_mm_s, 1e-3, 1000.0);
    r.optional("max_speed_deg_s", cfg.controller.max_speed_deg_s, 1e-4, 100.0);
  }
  if (top.has("limits")) {
    const MapReader r(top.child("limits"), file, "limits",
                      {"max_step_mm", "max_step_deg", "max_offset_mm", "max_offset_deg",
                       "max_rate_mm_s", "max_rate_deg_s"});
    r.optional("max_step_mm", cfg.limits.max_step_mm, 1e-4, 10.0);
    r.optional("max_step_deg", cfg.limits.max_step_deg, 1e-5, 1.0);
    r.optional("max_offset_mm", cfg.limits.max_offset_mm, 1e-3, 500.0);
    r.optional("max_offset_deg", cfg.limits.max_offset_deg, 1e-4, 45.0);
    r.optional("max_rate_mm_s", cfg.limits.max_rate_mm_s, 1e-3, 1000.0);
    r.optional("max_rate_deg_s", cfg.limits.max_rate_deg_s, 1e-4, 100.0);
  }
  read_positioning(top, cfg.positioning);
  if (top.has("telemetry")) {
    const MapReader r(top.child("telemetry"), file, "telemetry",
                      {"enabled", "domain_id", "interface", "dds_config", "cycle_decimation",
                       "daemon_id", "partition", "status_period_ms"});
    TelemetrySettings& t = cfg.telemetry;
    r.optional("enabled", t.enabled);
    r.optional("domain_id", t.domain_id, 0, 232);  // DDS domain ids that map to UDP ports
    r.optional("interface", t.interface);
    r.optional("dds_config", t.dds_config);
    r.optional("cycle_decimation", t.cycle_decimation, 1, 100000);
    r.optional("daemon_id", t.daemon_id);
    r.optional("partition", t.partition);
    r.optional("status_period_ms", t.status_period_ms, 10, 600000);
  }
  read_training(top, cfg);
  // The controller's own speed must stay below the step limit, or normal motion would fault.
  const double cycle_s = cfg.robot.cycle_ms / 1000.0;
  if (cfg.controller.max_speed_mm_s * cycle_s > cfg.limits.max_step_mm) {
    top.fail_key("controller",
                 "max_speed_mm_s × cycle exceeds limits.max_step_mm: normal motion "
                 "would trip the safety limit");
  }
  if (cfg.controller.max_speed_deg_s * cycle_s > cfg.limits.max_step_deg) {
    top.fail_key("controller", "max_speed_deg_s × cycle exceeds limits.max_step_deg");
  }
  if (cfg.controller.max_speed_mm_s > cfg.limits.max_rate_mm_s ||
      cfg.controller.max_speed_deg_s > cfg.limits.max_rate_deg_s) {
    top.fail_key("controller",
                 "the controller's speed exceeds limits.max_rate_*: normal motion "
                 "would trip the safety limit");
  }
  if (top.has("control")) {
    const MapReader r(top.child("control"), file, "control", {"socket", "mode"});
    r.optional("socket", cfg.control.socket);
    std::string mode;
    r.optional("mode", mode);
    if (!mode.empty()) {
      char* end = nullptr;
      const long bits = std::strtol(mode.c_str(), &end, 8);
      if (end == mode.c_str() || *end != '\0' || bits < 0 || bits > 0777) {
        r.fail_key("mode", "expected octal permissions such as \"0660\", found '" + mode + "'");
      }
      cfg.control.mode = static_cast<int>(bits);
    }
  }
  return cfg;
}

}  // namespace mpos::config
