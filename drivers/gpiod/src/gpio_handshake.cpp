#include "mpos/gpiod/gpio_handshake.hpp"

#include <cerrno>
#include <cstring>
#include <set>
#include <stdexcept>
#include <utility>

namespace mpos::gpiod {
namespace {

// The longest line name the kernel reports (GPIO_MAX_NAME_SIZE less the terminator): a longer
// configured name can never match.
constexpr std::size_t kMaxLineName = 31;

// Edge batches one read() drains at most, so a chattering input cannot hold the RT thread.
constexpr int kMaxBatches = 4;

// An edge stamped further ahead of CLOCK_MONOTONIC than this is on another clock (uAPI v1
// before Linux 5.7 stamps CLOCK_REALTIME, decades ahead of the boot-relative clock).
constexpr std::int64_t kFutureEdgeNs = 1'000'000'000;

constexpr std::size_t index(HandshakeLine line) noexcept { return static_cast<std::size_t>(line); }

std::string key(HandshakeLine line) { return std::string("handshake.") + to_string(line); }

// DeviceLink wants static strings naming the step and the line.
enum class Step : std::uint8_t { kFind, kRequest, kRead, kWrite, kOverflow };
const char* what(Step step, HandshakeLine line) noexcept {
  static constexpr const char* kWhat[5][kHandshakeLines] = {
      {"find gpio handshake.request", "find gpio handshake.done", "find gpio handshake.fault",
       "find gpio handshake.in_tolerance", "find gpio handshake.camera_trigger"},
      {"request gpio handshake.request", "request gpio handshake.done",
       "request gpio handshake.fault", "request gpio handshake.in_tolerance",
       "request gpio handshake.camera_trigger"},
      {"read gpio handshake.request", "read gpio handshake.done", "read gpio handshake.fault",
       "read gpio handshake.in_tolerance", "read gpio handshake.camera_trigger"},
      {"write gpio handshake.request", "write gpio handshake.done", "write gpio handshake.fault",
       "write gpio handshake.in_tolerance", "write gpio handshake.camera_trigger"},
      {"gpio handshake.request: edge events overflowed, level re-read",
       "gpio handshake.done: edge events overflowed, level re-read",
       "gpio handshake.fault: edge events overflowed, level re-read",
       "gpio handshake.in_tolerance: edge events overflowed, level re-read",
       "gpio handshake.camera_trigger: edge events overflowed, level re-read"}};
  return kWhat[static_cast<std::size_t>(step)][index(line)];
}
constexpr const char* kForeignClock =
    "gpio edge timestamp ahead of CLOCK_MONOTONIC (kernel before 5.7 stamps REALTIME)";

std::string chips_text(const LineSearch& search) {
  if (search.error != 0) {
    return std::string("cannot list the GPIO chips: ") + std::strerror(search.error);
  }
  if (search.chips_searched.empty()) {
    return "no GPIO chips found (/dev/gpiochip*)";
  }
  std::string text = "chips searched: ";
  for (std::size_t i = 0; i < search.chips_searched.size(); ++i) {
    text += (i == 0 ? "" : ", ") + search.chips_searched[i];
  }
  return text;
}

void check_config(const GpioHandshakeConfig& config) {
  if (config.request_debounce_ms < 0 || config.request_debounce_ms > kMaxDebounceMs) {
    throw std::invalid_argument(
        "handshake.gpio.request.debounce_ms: " + std::to_string(config.request_debounce_ms) +
        " is outside 0.." + std::to_string(kMaxDebounceMs));
  }
  if (config.request_debounce_ms > 0 && config.line(HandshakeLine::kRequest).name.empty()) {
    throw std::invalid_argument(
        "handshake.gpio.request.debounce_ms is set but handshake.gpio.request.line is not");
  }
  if (config.consumer.empty()) {
    throw std::invalid_argument("handshake.gpio.consumer must not be empty");
  }
  std::set<std::string> seen;
  for (HandshakeLine line : kAllHandshakeLines) {
    const std::string& name = config.line(line).name;
    if (name.empty()) {
      continue;
    }
    if (name.size() > kMaxLineName) {
      throw std::invalid_argument(key(line) + ".name: '" + name + "' is longer than the " +
                                  std::to_string(kMaxLineName) +
                                  " characters a GPIO line name can have");
    }
    if (!seen.insert(name).second) {
      throw std::invalid_argument(key(line) + ".name: line '" + name +
                                  "' is already used by another handshake line");
    }
  }
}

}  // namespace

GpioHandshake::GpioHandshake(GpioHandshakeConfig config, std::unique_ptr<GpioBackend> backend)
    : config_(std::move(config)), backend_(std::move(backend)) {
  if (backend_ == nullptr) {
    throw std::invalid_argument("GpioHandshake needs a GPIO backend");
  }
  check_config(config_);
  inputs_[index(HandshakeLine::kRequest)] = DebouncedInput(config_.request_debounce_ms * 1'000'000);
}

GpioHandshake::~GpioHandshake() { stop(); }

void GpioHandshake::start() {
  started_ = true;
  release_lines();
  std::optional<OpenFailure> failure = open_lines();
  if (failure) {
    link_.retry_failed(failure->what, failure->error, backend_->now_ns());
    throw DeviceError(failure->message);
  }
  link_.opened();
}

void GpioHandshake::stop() noexcept {
  started_ = false;
  link_.closed();
  release_lines();
}

void GpioHandshake::service(std::int64_t now_ns) noexcept {
  if (!started_ || !link_.retry_due(now_ns)) {
    return;
  }
  try {
    release_lines();
    std::optional<OpenFailure> failure = open_lines();
    if (failure) {
      link_.retry_failed(failure->what, failure->error, now_ns);
    } else {
      link_.opened();
    }
  } catch (...) {  // only std::bad_alloc can come here (the messages are strings)
    release_lines();
    link_.retry_failed("reopen gpio handshake: out of memory", ENOMEM, now_ns);
  }
}

std::optional<GpioHandshake::OpenFailure> GpioHandshake::open_lines() {
  for (HandshakeLine line : kAllHandshakeLines) {
    if (!has(line)) {
      continue;
    }
    std::optional<OpenFailure> failure = open_line(line);
    if (failure) {
      release_lines();
      return failure;
    }
  }
  // An output written while we were requesting is driven now; one written after this and
  // before opened() is driven by the RT side's next write.
  for (HandshakeLine line : kAllHandshakeLines) {
    const std::size_t i = index(line);
    const bool want = commanded_[i].load(std::memory_order_relaxed);
    if (has(line) && !is_input(line) && want != driven_[i]) {
      const int r = backend_->set_value(i, want != config_.lines[i].active_low);
      if (r < 0) {
        release_lines();
        return OpenFailure{line, what(Step::kWrite, line), -r,
                           key(line) + ": cannot drive GPIO line: " + std::strerror(-r)};
      }
      driven_[i] = want;
    }
  }
  return std::nullopt;
}

std::optional<GpioHandshake::OpenFailure> GpioHandshake::open_line(HandshakeLine line) {
  const std::size_t i = index(line);
  const GpioLineConfig& config = config_.lines[i];
  const LineSearch search = backend_->find_line(config.name);
  if (!search.found) {
    return OpenFailure{
        line, what(Step::kFind, line), search.error != 0 ? search.error : ENOENT,
        key(line) + ": GPIO line '" + config.name + "' not found; " + chips_text(search)};
  }
  const LineLocation& at = *search.found;
  const std::string where =
      "GPIO line '" + config.name + "' (" + at.chip + " line " + std::to_string(at.offset) + ")";
  const bool want = commanded_[i].load(std::memory_order_relaxed);
  const int r = is_input(line)
                    ? backend_->request_input(i, at, config_.consumer)
                    : backend_->request_output(i, at, config_.consumer, want != config.active_low);
  if (r == -EBUSY) {
    return OpenFailure{line, what(Step::kRequest, line), EBUSY,
                       key(line) + ": " + where + " is busy: requested by '" +
                           (at.consumer.empty() ? "another process" : at.consumer) + "'"};
  }
  if (r < 0) {
    return OpenFailure{line, what(Step::kRequest, line), -r,
                       key(line) + ": " + where + " cannot be requested: " + std::strerror(-r)};
  }
  if (!is_input(line)) {
    driven_[i] = want;
    return std::nullopt;
  }
  const int level = backend_->get_value(i);
  if (level < 0) {
    return OpenFailure{line, what(Step::kRead, line), -level,
                       key(line) + ": " + where + " cannot be read: " + std::strerror(-level)};
  }
  inputs_[i].reset((level == 1) != config.active_low, backend_->now_ns());
  return std::nullopt;
}

void GpioHandshake::release_lines() noexcept {
  for (std::size_t i = 0; i < kHandshakeLines; ++i) {
    backend_->release(i);
  }
}

bool GpioHandshake::has(HandshakeLine line) const noexcept {
  return !config_.lines[index(line)].name.empty();
}

bool GpioHandshake::read(HandshakeLine line, LineLevel& out) noexcept {
  const std::size_t i = index(line);
  if (!is_input(line) || !has(line) || !link_.open() || !drain(i)) {
    return false;
  }
  inputs_[i].settle(backend_->now_ns());
  out = inputs_[i].level();
  return true;
}

// Feed every pending edge to the input's debouncer; false when the device is lost.
bool GpioHandshake::drain(std::size_t i) noexcept {
  const auto line = static_cast<HandshakeLine>(i);
  const bool active_low = config_.lines[i].active_low;
  const std::int64_t now = backend_->now_ns();
  std::array<LineEdge, kEdgeBatch> edges{};
  bool full = false;
  for (int batch = 0; batch < kMaxBatches; ++batch) {
    const int n = backend_->read_edges(i, edges);
    if (n < 0) {
      link_.lost(what(Step::kRead, line), -n, now);
      return false;
    }
    for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
      std::int64_t at = edges[k].timestamp_ns;
      if (at > now + kFutureEdgeNs) {
        link_.note(kForeignClock, 0);
        at = now;
      }
      inputs_[i].edge(edges[k].high != active_low, at);
    }
    if (static_cast<std::size_t>(n) < kEdgeBatch) {
      break;
    }
    full = true;
  }
  if (full) {
    // The kernel FIFO was full, so it may have dropped edges: the wire's level now is the truth.
    const int level = backend_->get_value(i);
    if (level < 0) {
      link_.lost(what(Step::kRead, line), -level, now);
      return false;
    }
    link_.note(what(Step::kOverflow, line), 0);
    inputs_[i].edge((level == 1) != active_low, now);
  }
  return true;
}

void GpioHandshake::write(HandshakeLine line, bool high) noexcept {
  const std::size_t i = index(line);
  if (is_input(line) || !has(line)) {
    return;
  }
  commanded_[i].store(high, std::memory_order_relaxed);
  if (!link_.open() || driven_[i] == high) {
    return;
  }
  const int r = backend_->set_value(i, high != config_.lines[i].active_low);
  if (r < 0) {
    link_.lost(what(Step::kWrite, line), -r, backend_->now_ns());
    return;
  }
  driven_[i] = high;
}

int GpioHandshake::event_fd(HandshakeLine line) const noexcept {
  return link_.open() ? backend_->event_fd(index(line)) : -1;
}

}  // namespace mpos::gpiod
