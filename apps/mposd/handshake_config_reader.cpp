#include "handshake_config_reader.hpp"

#include <linux/gpio.h>

#include <unordered_map>

namespace mpos::config {

namespace {

// The longest line name the kernel reports (GPIO_MAX_NAME_SIZE less the terminator): a longer
// name never matches a line.
constexpr std::size_t kMaxLineName = GPIO_MAX_NAME_SIZE - 1;

// handshake.gpio.<line>: {line, active_low}, and debounce_ms for the request (the one input).
void read_line(const MapReader& gpio, HandshakeLine which, gpiod::GpioHandshakeConfig& out,
               std::unordered_map<std::string, YAML::Node>& names) {
  const char* key = to_string(which);
  if (!gpio.has(key)) {
    return;
  }
  const MapReader r = is_input(which) ? MapReader(gpio.child(key), gpio.file(), gpio.path_of(key),
                                                  {"line", "active_low", "debounce_ms"})
                                      : MapReader(gpio.child(key), gpio.file(), gpio.path_of(key),
                                                  {"line", "active_low"});
  if (!r.has("line")) {
    r.fail_key("line", "missing (required): the GPIO line's name as gpioinfo shows it");
  }
  gpiod::GpioLineConfig& line = out.line(which);
  r.required("line", line.name);
  if (line.name.empty() || line.name.size() > kMaxLineName) {
    r.fail_key("line", shown(line.name) + ": a GPIO line name has 1.." +
                           std::to_string(kMaxLineName) + " characters");
  }
  const auto [first, inserted] = names.emplace(line.name, r.child("line"));
  if (!inserted) {
    r.fail_key("line", "line '" + line.name + "' is another handshake line's too (at " +
                           r.where(first->second) + ")");
  }
  r.optional("active_low", line.active_low);
  int debounce_ms = 0;
  r.optional("debounce_ms", debounce_ms, 0, static_cast<int>(gpiod::kMaxDebounceMs));
  if (is_input(which)) {
    out.request_debounce_ms = debounce_ms;
  }
}

// A GPIO handshake and robot's handshake tags would both answer the robot: refused, naming the
// tag's place too.
void refuse_rsi_handshake_tags(const MapReader& top, const MapReader& handshake,
                               const RobotConfig& robot) {
  for (const auto& [key, tag] :
       {std::pair<const char*, const std::string*>{"request_tag", &robot.request_tag},
        {"done_tag", &robot.done_tag},
        {"fault_tag", &robot.fault_tag}}) {
    if (!tag->empty()) {
      handshake.fail_key("source", std::string("gpio, but robot.") + key + " is set too (at " +
                                       top.where(top.child("robot")[key]) +
                                       "): one handshake at a time; leave out robot.request_tag, "
                                       "done_tag and fault_tag, or use source: rsi");
    }
  }
}

}  // namespace

void read_handshake(const MapReader& top, DaemonConfig& cfg) {
  if (!top.has("handshake")) {
    return;
  }
  const MapReader r(top.child("handshake"), top.file(), "handshake", {"source", "gpio"});
  HandshakeConfig& h = cfg.handshake;
  h.where = top.where(top.child("handshake")) + ": handshake";
  h.source =
      r.choice("source", {"rsi", "gpio"}, 0) == 0 ? HandshakeSource::kRsi : HandshakeSource::kGpio;
  if (h.source == HandshakeSource::kRsi) {
    r.refuse({"gpio"},
             "only for source: gpio (the RSI handshake is robot.request_tag, done_tag "
             "and fault_tag)");
    return;
  }
  if (!r.has("gpio")) {
    r.fail_key("source", "gpio needs its lines: set handshake.gpio");
  }
  refuse_rsi_handshake_tags(top, r, cfg.robot);
  const MapReader g(r.child("gpio"), top.file(), "handshake.gpio",
                    {"consumer", "request", "done", "fault", "in_tolerance", "camera_trigger"});
  g.optional("consumer", h.gpio.consumer);
  if (h.gpio.consumer.empty()) {
    g.fail_key("consumer", "must not be empty (gpioinfo shows it as the lines' owner)");
  }
  std::unordered_map<std::string, YAML::Node> names;
  for (HandshakeLine line : kAllHandshakeLines) {
    read_line(g, line, h.gpio, names);
  }
  if (names.empty()) {
    r.fail_key("gpio",
               "no lines: configure at least one of request, done, fault, in_tolerance, "
               "camera_trigger");
  }
}

}  // namespace mpos::config
