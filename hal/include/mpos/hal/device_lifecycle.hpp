#pragma once
// The lifecycle every driver object follows (signal sources and handshake I/O alike):
//   construct  configure: parse and check the config, allocate (non-RT, may throw)
//   start()    open the device, set up its buffers (non-RT, throws DeviceError when missing)
//   poll/read/write on the RT threads: no heap, no locks, no blocking
//   service()  non-RT, every few ms while running: reopen a lost device with back-off
//   stop()     release the device (non-RT, after the RT threads have stopped)
// A device lost while running marks what it feeds invalid with the reason (DeviceLink) and is
// retried by service(); it never stops the daemon.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "mpos/hal/device_link.hpp"

namespace mpos {

// A device that cannot be opened or set up at start; the message names the device and the
// config entry it came from, e.g. "signals[2] 'gap': CAN interface can1: no such device".
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a device is doing, for status and telemetry. A source with no device of its own (RSI
// tags, a trace) is always open with no errors.
struct DeviceHealth {
  DeviceState state = DeviceState::kOpen;
  DeviceProblem last_problem;
  std::uint64_t errors = 0;   // problems noted, device lost or not (error frames, timeouts)
  std::uint64_t reopens = 0;  // times it came back after a loss or a failed start

  static DeviceHealth of(const DeviceLink& link) noexcept {
    return {link.state(), link.last_problem(), link.errors(), link.reopens()};
  }
};

class DeviceLifecycle {
 public:
  DeviceLifecycle() = default;
  DeviceLifecycle(const DeviceLifecycle&) = delete;
  DeviceLifecycle& operator=(const DeviceLifecycle&) = delete;
  virtual ~DeviceLifecycle() = default;

  // What kind of driver this is ("rsi", "udp", "can", "camera", "gpio"), as status shows it.
  virtual std::string_view kind() const noexcept = 0;
  // Which device ("can0", "/dev/video0", "gpiochip0"); "" for a source with none of its own.
  virtual std::string_view device() const noexcept { return ""; }

  virtual void start() {}
  virtual void stop() noexcept {}
  virtual void service(std::int64_t /*now_ns*/) noexcept {}
  virtual DeviceHealth health() const noexcept { return {}; }
};

}  // namespace mpos
