#include "daemon_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <set>
#include <span>
#include <unordered_map>
#include <utility>

#include "active_model_builder.hpp"
#include "camera_config_reader.hpp"
#include "can_signal_config.hpp"
#include "control_socket.hpp"
#include "derived_signal_config.hpp"
#include "handshake_config_reader.hpp"
#include "mpos/hal/robot_link.hpp"
#include "mpos/hal/signal_frame.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/replay/trace_replay_source.hpp"
#include "mpos/rsi/limits.hpp"
#include "mpos/rsi/reply_layout.hpp"
#include "mpos/rsi/tag_set.hpp"
#include "mpos/rt/acquisition_stage.hpp"
#include "mpos/training/trace.hpp"
#include "mpos/udp/signal_datagram.hpp"
#include "mpos/udp/udp_signal_source.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

namespace {

// The reason a start-up check gave, for a config error message. Such reasons quote the value,
// and a 5 MB value must not make a 5 MB message: a long one keeps its start and its end (where
// the reason is), without the middle.
std::string reason(const std::exception& e) {
  constexpr std::size_t kKept = 150;
  std::string what = e.what();
  if (what.size() <= 3 * kKept) {
    return what;
  }
  const auto boundary = [&](std::size_t at) {  // not inside a UTF-8 sequence
    while (at > 0 && (static_cast<unsigned char>(what[at]) & 0xC0U) == 0x80U) {
      --at;
    }
    return at;
  };
  const std::size_t head = boundary(kKept);
  const std::size_t tail = boundary(what.size() - kKept);
  return what.substr(0, head) + "…[" + std::to_string(tail - head) + " bytes]…" + what.substr(tail);
}

// An IPv4 address as the sockets take it (net::make_endpoint, as start-up calls it).
void check_ipv4(const MapReader& r, const char* key, const std::string& address) {
  try {
    net::make_endpoint(address, 0);
  } catch (const std::invalid_argument& e) {
    r.fail_key(key, reason(e));
  }
}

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
// `items` receives the list's nodes, for errors found later.
std::vector<std::string> read_string_list(const MapReader& r, const char* key,
                                          std::vector<YAML::Node>* items = nullptr) {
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
    if (items != nullptr) {
      items->push_back(item);
    }
  }
  return out;
}

// Tags as the RSI link compiles them at start-up (rsi::TagSet: names, duplicates, a name used
// both as a text element and as a group, at most rsi::kMaxTags); `at(i)` fails at tag i.
template <typename FailAt>
void check_tags(const std::vector<std::string>& tags, const FailAt& at) {
  try {
    const rsi::TagSet set{std::span<const std::string>(tags)};
    return;
  } catch (const std::invalid_argument&) {
    // Located below: the shortest prefix TagSet refuses ends with the tag at fault.
  }
  for (std::size_t k = 1; k <= tags.size(); ++k) {
    try {
      const rsi::TagSet set{std::span<const std::string>(tags.data(), k)};
    } catch (const std::invalid_argument& e) {
      at(k - 1, reason(e));
    }
  }
}

// The robot's input tags: at most what a packet carries (hal::kMaxRobotTags, rsi::kMaxTags),
// each one the RSI codec can read.
void check_input_tags(const MapReader& r, const std::vector<std::string>& tags,
                      const std::vector<YAML::Node>& items) {
  constexpr std::size_t kMostTags = std::min(kMaxRobotTags, rsi::kMaxTags);
  if (tags.size() > kMostTags) {
    r.fail_key("input_tags", std::to_string(tags.size()) + " tags; RSI carries at most " +
                                 std::to_string(kMostTags) + " per direction");
  }
  check_tags(tags, [&](std::size_t i, const std::string& why) {
    r.fail(items[i], "'" + r.path_of("input_tags") + "': " + why);
  });
}

// The reply's layout as the RSI link builds it at start-up (rsi::ReplyLayout): the sensor type
// must fit an XML attribute and the codec's buffer, the output tags must be valid, distinct and
// not elements mpos writes itself (the correction, IPOC).
void check_reply(const MapReader& r, const RobotConfig& robot) {
  try {
    const rsi::ReplyLayout layout(robot.sensor_type);
  } catch (const std::invalid_argument& e) {
    r.fail_key("sensor_type", reason(e));
  }
  std::vector<const char*> keys;
  std::vector<std::string> tags;
  for (const auto& [key, tag] :
       {std::pair<const char*, const std::string*>{"status_tag", &robot.status_tag},
        {"done_tag", &robot.done_tag},
        {"fault_tag", &robot.fault_tag}}) {
    if (!tag->empty()) {
      keys.push_back(key);
      tags.push_back(*tag);
    }
  }
  check_tags(tags, [&](std::size_t i, const std::string& why) { r.fail_key(keys[i], why); });
  for (std::size_t i = 0; i < tags.size(); ++i) {
    try {
      const rsi::ReplyLayout layout(robot.sensor_type,
                                    rsi::TagSet{std::span<const std::string>(&tags[i], 1)});
    } catch (const std::invalid_argument& e) {
      r.fail_key(keys[i], reason(e));
    }
  }
}

std::vector<Dof> read_dof_list(const MapReader& r, const char* key);
std::vector<std::pair<Dof, int>> read_approach(const MapReader& r);
void read_conveyor_encoder(const MapReader& controller, DaemonConfig& cfg);

void read_robot(const MapReader& top, RobotConfig& robot) {
  if (!top.has("robot")) {
    return;
  }
  const MapReader r(
      top.child("robot"), top.file(), "robot",
      {"listen_address", "listen_port", "robot_address", "robot_port", "cycle_ms", "sensor_type",
       "correction_mode", "silence_cycles", "dofs", "input_tags", "status_tag", "done_tag",
       "fault_tag", "request_tag", "holdon", "answer_budget_us"});
  r.optional("listen_address", robot.listen_address);
  check_ipv4(r, "listen_address", robot.listen_address);
  r.optional("listen_port", robot.listen_port, 1, 65535);
  r.optional("robot_address", robot.robot_address);
  check_ipv4(r, "robot_address", robot.robot_address);
  r.optional("robot_port", robot.robot_port, 0, 65535);
  r.optional("cycle_ms", robot.cycle_ms, 1, 100);
  if (robot.cycle_ms != 4 && robot.cycle_ms != 12) {
    r.fail_key("cycle_ms", "RSI runs at 4 ms (KRC4 IPO_FAST) or 12 ms (KRC2, IPO)");
  }
  r.optional("sensor_type", robot.sensor_type);
  robot.mode = r.choice("correction_mode", {"relative", "absolute"}, 0) == 0
                   ? CorrectionMode::kRelative
                   : CorrectionMode::kAbsolute;
  r.optional("silence_cycles", robot.silence_cycles, 1, 1000);
  // Waiting longer than a quarter of the cycle would eat the controller's own margin.
  r.optional("answer_budget_us", robot.answer_budget_us, 0, robot.cycle_ms * 250);
  if (r.has("dofs")) {
    robot.dofs = read_dof_list(r, "dofs");
  }
  std::vector<YAML::Node> tag_items;
  robot.input_tags = read_string_list(r, "input_tags", &tag_items);
  check_input_tags(r, robot.input_tags, tag_items);
  r.optional("status_tag", robot.status_tag);
  r.optional("done_tag", robot.done_tag);
  r.optional("fault_tag", robot.fault_tag);
  check_reply(r, robot);
  r.optional("request_tag", robot.request_tag);
  if (!robot.request_tag.empty() && std::find(robot.input_tags.begin(), robot.input_tags.end(),
                                              robot.request_tag) == robot.input_tags.end()) {
    r.fail_key("request_tag", shown(robot.request_tag) + " is not one of robot.input_tags");
  }
  r.optional("holdon", robot.holdon);
}

// `conveyor_encoder: {signal: NAME, direction: [DX, DY, DZ]}`: a configured signal the model
// leaves out (a conveyor's travel is not the robot's), and mm of the part's X, Y, Z per unit.
void read_conveyor_encoder(const MapReader& controller, DaemonConfig& cfg) {
  const MapReader r(controller.child("conveyor_encoder"), controller.file(),
                    "controller.conveyor_encoder", {"signal", "direction"});
  auto& e = cfg.controller.conveyor_encoder;
  r.required("signal", e.signal);
  const auto it = std::find_if(cfg.signals.begin(), cfg.signals.end(),
                               [&](const SignalConfig& s) { return s.name == e.signal; });
  if (it == cfg.signals.end()) {
    r.fail_key("signal", shown(e.signal) + " is not one of the configured signals");
  }
  if (it->model) {
    r.fail_key("signal", shown(e.signal) +
                             " must be `model: false`: a conveyor's travel is not in the model");
  }
  if (!r.has("direction")) {
    r.fail_key("direction", "missing: the part's X, Y, Z motion (mm) per unit of the signal");
  }
  const std::vector<double> d = number_list(r, "direction", "mm per unit");
  if (d.size() != 3 || (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0)) {
    r.fail_key("direction", "expected [DX, DY, DZ], not all zero: the part's motion per unit");
  }
  std::copy(d.begin(), d.end(), e.direction.begin());
  if (cfg.controller.conveyor_dofs.empty()) {
    r.fail_key("signal", "needs controller.conveyor_dofs: the DOFs the part moves along");
  }
}

// `approach: [+X, -Z]`: each DOF at most once, with the sign of its last motion.
std::vector<std::pair<Dof, int>> read_approach(const MapReader& r) {
  std::vector<std::pair<Dof, int>> out;
  for (const std::string& item : read_string_list(r, "approach")) {
    const auto d = item.size() >= 2 && (item[0] == '+' || item[0] == '-')
                       ? dof_from_name(item.substr(1))
                       : std::nullopt;
    if (!d) {
      r.fail_key("approach",
                 "'" + item + "' is not a DOF with the sign of its last motion (+X, -X, … +C, -C)");
    }
    for (const auto& [dof, side] : out) {
      if (dof == *d) {
        r.fail_key("approach",
                   "'" + item + "': " + std::string(dof_name(dof)) + " is listed twice");
      }
    }
    out.emplace_back(*d, item[0] == '+' ? 1 : -1);
  }
  return out;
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

MapReader signal_reader(const YAML::Node& node, const std::string& file, std::string path) {
  return {node,
          file,
          std::move(path),
          {"name", "source", "tag", "channel", "column", "min", "max", "timeout_ms", "max_jump",
           // source: can (can_signal_config.hpp); scale, offset and unit also source: camera
           "interface", "id", "extended", "fd", "byte", "bytes", "byte_order", "signed", "scale",
           "offset", "unit", "request",
           // source: camera (camera_config_reader.hpp)
           "camera", "feature", "output",
           // source: derived (derived_signal_config.hpp); model: any signal
           "op", "inputs", "positions", "model"}};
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
    const MapReader r = signal_reader(list[i], top.file(), path);
    SignalConfig s;
    r.required("name", s.name);
    if (!is_valid_signal_name(s.name)) {
      r.fail_key("name", shown(s.name) + " is not made of [A-Za-z0-9_.-]+");
    }
    const auto [first, inserted] = names.emplace(s.name, r.child("name"));
    if (!inserted) {
      r.fail_key("name", "signal '" + s.name + "' is defined twice (first at " +
                             r.where(first->second) + ")");
    }
    if (!r.has("source")) {
      r.fail_key("source", "missing (required: rsi, udp, replay, can, camera or derived)");
    }
    static constexpr std::array<SourceKind, 6> kKinds = {
        SourceKind::kRsiTag, SourceKind::kUdpStream, SourceKind::kReplay,
        SourceKind::kCan,    SourceKind::kCamera,    SourceKind::kDerived};
    s.source = kKinds[r.choice("source", {"rsi", "udp", "replay", "can", "camera", "derived"}, 0)];
    s.where = r.where(list[i]) + ": " + path + " '" + s.name + "'";
    if (s.source == SourceKind::kCan) {
      read_can_signal(r, s.can);
    } else {
      r.refuse(kCanSignalKeys, "only for source: can");
    }
    if (s.source == SourceKind::kCamera) {
      read_camera_signal(r, i, cfg, s);
    } else {
      r.refuse(kCameraSignalKeys, "only for source: camera");
    }
    if (s.source != SourceKind::kCan && s.source != SourceKind::kCamera) {
      r.refuse(kScaledSignalKeys, "only for source: can or camera");
    }
    if (s.source == SourceKind::kDerived) {
      read_derived_signal(r, s);
    } else {
      r.refuse(kDerivedSignalKeys, "only for source: derived");
    }
    r.optional("model", s.model);
    if (s.source == SourceKind::kRsiTag) {
      r.required("tag", s.tag);
      const auto& tags = cfg.robot.input_tags;
      if (std::find(tags.begin(), tags.end(), s.tag) == tags.end()) {
        r.fail_key("tag", shown(s.tag) + " is not one of robot.input_tags");
      }
    } else if (r.has("tag")) {
      r.fail_key("tag", "only for source: rsi");
    }
    if (s.source == SourceKind::kUdpStream) {
      if (!r.has("channel")) {
        r.fail_key("channel", "missing (required for source: udp)");
      }
      // The datagram's values (udp::kMaxValues), as the UDP signal source takes them.
      r.optional("channel", s.channel, 0, static_cast<int>(udp::kMaxValues) - 1);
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
  resolve_derived_signals(top, cfg);
}

// The signal sources start-up builds (the RSI tags, the UDP stream, the replay, one per CAN
// interface, one per camera) fit the acquisition stage (rt::kMaxSources).
void check_source_count(const MapReader& top, const DaemonConfig& cfg) {
  std::set<SourceKind> shared;  // the RSI tags, the UDP stream, the replay: one source each
  std::set<std::string> interfaces;
  for (const SignalConfig& s : cfg.signals) {
    if (s.source == SourceKind::kCan) {
      interfaces.insert(s.can.interface);
    } else if (s.source != SourceKind::kCamera && s.source != SourceKind::kDerived) {
      shared.insert(s.source);  // derived signals are computed, from no source
    }
  }
  const std::size_t sources = shared.size() + interfaces.size() + cfg.cameras.size();
  if (sources > rt::kMaxSources) {
    top.fail_key("signals", "they need " + std::to_string(sources) +
                                " signal sources (one per CAN interface, one per camera, the RSI "
                                "tags, the UDP stream, the replay); at most " +
                                std::to_string(rt::kMaxSources));
  }
}

// The replay trace as start-up loads it (read_trace, then TraceReplaySource, which wants every
// column the signals name).
void check_replay(const MapReader& top, const DaemonConfig& cfg) {
  std::vector<replay::ReplayChannel> channels;
  std::vector<std::size_t> signal_of;
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    if (cfg.signals[i].source == SourceKind::kReplay) {
      channels.push_back({cfg.signals[i].column, i});
      signal_of.push_back(i);
    }
  }
  if (channels.empty()) {
    return;
  }
  const MapReader r(top.child("replay"), top.file(), "replay", {"trace", "loop"});
  Trace trace;
  try {
    trace = read_trace(cfg.replay.trace);
  } catch (const std::exception& e) {
    r.fail_key("trace", "the trace does not load: " + reason(e));
  }
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const auto& names = trace.signals;
    if (std::find(names.begin(), names.end(), channels[k].column) == names.end()) {
      const std::string path = "signals[" + std::to_string(signal_of[k]) + "]";
      const MapReader sr = signal_reader(top.child("signals")[signal_of[k]], top.file(), path);
      sr.fail_key(
          sr.has("column") ? "column" : "name",
          "the replay trace " + cfg.replay.trace + " has no signal " + shown(channels[k].column));
    }
  }
  try {
    const replay::TraceReplaySource source(std::move(trace), channels, cfg.replay.loop);
  } catch (const std::invalid_argument& e) {
    r.fail_key("trace", reason(e));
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

// udp_stream.senders: "a.b.c.d" (any port of that address) or "a.b.c.d:port".
std::vector<UdpSender> read_senders(const MapReader& r) {
  std::vector<YAML::Node> items;
  const std::vector<std::string> texts = read_string_list(r, "senders", &items);
  if (texts.empty()) {
    r.fail_key("senders", "at least one sender (leave the key out for the default, 127.0.0.1)");
  }
  if (texts.size() > udp::kMaxSenders) {
    r.fail_key("senders", std::to_string(texts.size()) + " senders; at most " +
                              std::to_string(udp::kMaxSenders));
  }
  std::vector<UdpSender> out;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string& text = texts[i];
    const std::size_t colon = text.find(':');
    UdpSender sender{text.substr(0, colon), 0};
    if (colon != std::string::npos) {
      const std::string port = text.substr(colon + 1);
      const bool digits =
          !port.empty() && port.size() <= 5 &&
          std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
      sender.port = digits ? std::stoi(port) : 0;
      if (sender.port < 1 || sender.port > 65535) {
        r.fail(items[i], "'" + r.path_of("senders") + "': " + shown(text) +
                             ": the port must be 1..65535 (leave it out for any port)");
      }
    }
    try {
      net::make_endpoint(sender.address, sender.port);
    } catch (const std::invalid_argument& e) {
      r.fail(items[i], "'" + r.path_of("senders") + "': " + reason(e));
    }
    out.push_back(sender);
  }
  return out;
}

bool is_loopback(const std::string& address) {
  return (ntohl(net::make_endpoint(address, 0).addr.sin_addr.s_addr) >> 24) == 127U;
}

void read_udp_stream(const MapReader& top, DaemonConfig& cfg) {
  UdpStreamConfig& u = cfg.udp_stream;
  const bool stream = std::any_of(cfg.signals.begin(), cfg.signals.end(),
                                  [](const auto& s) { return s.source == SourceKind::kUdpStream; });
  // The UDP stream and the robot link bind one UDP socket each at start-up: the same port on
  // overlapping addresses cannot both be bound.
  const auto shares_robot_port = [&] {
    const std::string& a = u.listen_address;
    const std::string& b = cfg.robot.listen_address;
    return stream && u.port == cfg.robot.listen_port &&
           (a == b || a == "0.0.0.0" || b == "0.0.0.0");
  };
  const std::string conflict =
      "is robot.listen_port too: the stream and the robot link cannot share it";
  if (!top.has("udp_stream")) {
    if (shares_robot_port()) {
      top.fail_key("udp_stream", "the default port " + std::to_string(u.port) + " " + conflict);
    }
    return;
  }
  const MapReader r(top.child("udp_stream"), top.file(), "udp_stream",
                    {"listen_address", "port", "senders"});
  r.optional("listen_address", u.listen_address);
  check_ipv4(r, "listen_address", u.listen_address);
  r.optional("port", u.port, 1, 65535);
  if (r.has("senders")) {
    u.senders = read_senders(r);
  } else if (stream && !is_loopback(u.listen_address)) {
    // The default takes local senders only; a stream open to the network names who may send.
    r.fail_key("listen_address", u.listen_address +
                                     " is not a loopback address: list the sensors in "
                                     "udp_stream.senders (the default, 127.0.0.1, takes local "
                                     "senders only)");
  }
  if (shares_robot_port()) {
    r.fail_key("port", "port " + std::to_string(u.port) + " " + conflict);
  }
}

// Where start-up creates the control socket (ControlSocket checks the same before binding).
void check_control_socket(const MapReader& top, const ControlConfig& control) {
  try {
    daemon::check_socket_path(control.socket);
  } catch (const std::runtime_error& e) {
    if (top.has("control")) {
      const MapReader r(top.child("control"), top.file(), "control", {"socket", "mode"});
      r.fail_key("socket", reason(e));
    }
    top.fail_key("control", "the default control.socket: " + reason(e));
  }
}

// The model as start-up loads and activates it: the file and its trace load, the trace has the
// model's signals and DOFs, and the model fits this configuration.
void check_model(const MapReader& top, const DaemonConfig& cfg) {
  if (cfg.model.empty()) {
    return;
  }
  daemon::ModelFiles files;
  try {
    files = daemon::read_model_files(cfg.model);
  } catch (const std::exception& e) {
    top.fail_key("model", "the model does not load: " + reason(e));
  }
  try {
    daemon::check_model_fits(files.model, cfg);
  } catch (const std::invalid_argument& e) {
    top.fail_key("model", "the model does not fit this configuration: " + reason(e));
  }
}

}  // namespace

DaemonConfig load_daemon_config(const std::string& file) {
  DaemonConfig cfg;
  cfg.file = file;
  const YAML::Node root = load_yaml(file);
  const MapReader top(
      root, file, "",
      {"rt", "robot", "handshake", "acquisition_hz", "cameras", "signals", "udp_stream", "replay",
       "model", "controller", "limits", "positioning", "training", "telemetry", "control"});
  read_rt(top, cfg.rt);
  read_robot(top, cfg.robot);
  read_handshake(top, cfg);
  top.optional("acquisition_hz", cfg.acquisition_hz, 1.0, 10000.0);
  if (top.has("replay")) {
    const MapReader r(top.child("replay"), file, "replay", {"trace", "loop"});
    r.required("trace", cfg.replay.trace);
    r.optional("loop", cfg.replay.loop);
  }
  read_cameras(top, cfg);
  read_signals(top, cfg);
  check_cameras(top, cfg);
  check_source_count(top, cfg);
  check_replay(top, cfg);
  read_udp_stream(top, cfg);
  top.optional("model", cfg.model);
  if (top.has("controller")) {
    const MapReader r(top.child("controller"), file, "controller",
                      {"kind", "kp", "gain", "delay_cycles", "lag_ms", "max_speed_mm_s",
                       "max_speed_deg_s", "conveyor_dofs", "conveyor_encoder", "approach",
                       "approach_overshoot_mm", "approach_overshoot_deg"});
    cfg.controller.kind = r.choice("kind", {"predictive", "proportional"}, 0) == 0
                              ? ControllerKind::kPredictive
                              : ControllerKind::kProportional;
    r.optional("kp", cfg.controller.kp, 1e-6, 1.0);
    r.optional("gain", cfg.controller.gain, 1e-3, 1.0);
    r.optional("delay_cycles", cfg.controller.delay_cycles, 0, 63);
    r.optional("lag_ms", cfg.controller.lag_ms, 0.0, 1000.0);
    r.optional("max_speed_mm_s", cfg.controller.max_speed_mm_s, 1e-3, 1000.0);
    r.optional("max_speed_deg_s", cfg.controller.max_speed_deg_s, 1e-4, 100.0);
    if (r.has("conveyor_dofs")) {
      cfg.controller.conveyor_dofs = read_dof_list(r, "conveyor_dofs");
    }
    if (r.has("conveyor_encoder")) {
      read_conveyor_encoder(r, cfg);
    }
    if (r.has("approach")) {
      cfg.controller.approach = read_approach(r);
    }
    r.optional("approach_overshoot_mm", cfg.controller.approach_overshoot_mm, 0.01, 5.0);
    r.optional("approach_overshoot_deg", cfg.controller.approach_overshoot_deg, 0.001, 0.5);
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
  // The far point of a one-side approach adds to the correction: it must leave room for the
  // part's own offset.
  if (!cfg.controller.approach.empty() &&
      (cfg.controller.approach_overshoot_mm > cfg.limits.max_offset_mm / 4.0 ||
       cfg.controller.approach_overshoot_deg > cfg.limits.max_offset_deg / 4.0)) {
    top.fail_key("controller",
                 "approach_overshoot_mm/_deg exceed a quarter of limits.max_offset_mm/_deg: the "
                 "approach's far point would leave too little of the offset range for the part");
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
  check_control_socket(top, cfg.control);
  check_model(top, cfg);
  return cfg;
}

}  // namespace mpos::config
