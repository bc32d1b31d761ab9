#pragma once
// The robot handshake (DigitalIo) on GPIO lines, found by name on any chip: request in, done,
// fault, in-tolerance and camera trigger out. See drivers/gpiod/README.md for the config keys,
// wiring and faults.
//
// Threads: read() and write() run on one RT thread after start(): no heap, no blocking, one
// non-blocking read() syscall per read and one ioctl per output change. start(), service() and
// stop() run on one non-RT thread. The lines' handle is handed between them by DeviceLink: an
// I/O error on the RT side marks the device lost; service() then releases every line and
// requests them again with back-off, re-driving each output to the last level written.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "mpos/gpiod/debounced_input.hpp"
#include "mpos/gpiod/gpio_backend.hpp"
#include "mpos/hal/digital_io.hpp"

namespace mpos::gpiod {

// One handshake line (config: handshake.gpio.<line>.line, handshake.gpio.<line>.active_low).
struct GpioLineConfig {
  std::string name;         // the line's name as gpioinfo shows it; empty: line not used
  bool active_low = false;  // logical high is a low wire (sinking opto-isolated I/O)
};

struct GpioHandshakeConfig {
  std::array<GpioLineConfig, kHandshakeLines> lines{};  // indexed by HandshakeLine
  std::int64_t request_debounce_ms = 0;  // handshake.gpio.request.debounce_ms; 0: none
  std::string consumer = "mposd";        // the owner gpioinfo shows on our lines

  GpioLineConfig& line(HandshakeLine l) { return lines[static_cast<std::size_t>(l)]; }
  const GpioLineConfig& line(HandshakeLine l) const { return lines[static_cast<std::size_t>(l)]; }
};

// Longest debounce accepted: the handshake is a human-scale signal; more is a config typo.
inline constexpr std::int64_t kMaxDebounceMs = 1000;

class GpioHandshake final : public DigitalIo {
 public:
  // Checks the config (std::invalid_argument naming the key); opens nothing. Handshake line i
  // uses backend slot i. The daemon passes make_libgpiod_backend().
  GpioHandshake(GpioHandshakeConfig config, std::unique_ptr<GpioBackend> backend);
  ~GpioHandshake() override;
  GpioHandshake(const GpioHandshake&) = delete;
  GpioHandshake& operator=(const GpioHandshake&) = delete;

  std::string_view kind() const noexcept override { return "gpio"; }

  // Finds and requests every configured line; DeviceError naming the config key and the line
  // when one is missing, busy or refused. After a failed start, service() keeps retrying.
  void start() override;
  void stop() noexcept override;
  void service(std::int64_t now_ns) noexcept override;
  DeviceHealth health() const noexcept override { return DeviceHealth::of(link_); }

  bool has(HandshakeLine line) const noexcept override;
  bool read(HandshakeLine line, LineLevel& out) noexcept override;
  void write(HandshakeLine line, bool high) noexcept override;

  // The fd that polls readable when the request line has edges (-1 when not open), for a
  // caller that sleeps on it. A reopen changes it: fetch it again when health().reopens grows.
  int event_fd(HandshakeLine line) const noexcept;

 private:
  struct OpenFailure {
    HandshakeLine line;
    const char* what;  // static, for DeviceLink
    int error;         // errno
    std::string message;
  };

  std::optional<OpenFailure> open_lines();
  std::optional<OpenFailure> open_line(HandshakeLine line);
  void release_lines() noexcept;
  bool drain(std::size_t i) noexcept;

  GpioHandshakeConfig config_;
  std::unique_ptr<GpioBackend> backend_;
  DeviceLink link_;
  bool started_ = false;  // non-RT: start() ran and stop() did not

  // Owned by whoever owns the handle (DeviceLink): the RT side while open, else service().
  std::array<DebouncedInput, kHandshakeLines> inputs_{};
  std::array<bool, kHandshakeLines> driven_{};  // logical level on each output's wire

  // RT writes, service() reads to re-drive outputs after a reopen.
  std::array<std::atomic<bool>, kHandshakeLines> commanded_{};
};

}  // namespace mpos::gpiod
