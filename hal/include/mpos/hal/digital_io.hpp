#pragma once
// The digital handshake between the robot program and mposd (paper 4.3: the robot asks for a
// positioning and waits for done), whatever carries it: RSI tags in the <Rob>/<Sen> packets, or
// GPIO lines on the edge box. One handshake source at a time.

#include <array>
#include <cstdint>

#include "mpos/hal/device_lifecycle.hpp"

namespace mpos {

enum class HandshakeLine : std::uint8_t {
  kRequest,        // in: raised = position, lowered = stop and hand back
  kDone,           // out: positioned within tolerance, held
  kFault,          // out: the loop stopped with a fault
  kInTolerance,    // out: the deviation is within tolerance right now
  kCameraTrigger,  // out: a pulse per cycle for a triggered camera
};
inline constexpr std::size_t kHandshakeLines = 5;
inline constexpr std::array<HandshakeLine, kHandshakeLines> kAllHandshakeLines = {
    HandshakeLine::kRequest, HandshakeLine::kDone, HandshakeLine::kFault,
    HandshakeLine::kInTolerance, HandshakeLine::kCameraTrigger};

inline constexpr bool is_input(HandshakeLine line) noexcept {
  return line == HandshakeLine::kRequest;
}

// The config key of each line (handshake.<name>).
inline const char* to_string(HandshakeLine line) noexcept {
  switch (line) {
    case HandshakeLine::kRequest:
      return "request";
    case HandshakeLine::kDone:
      return "done";
    case HandshakeLine::kFault:
      return "fault";
    case HandshakeLine::kInTolerance:
      return "in_tolerance";
    case HandshakeLine::kCameraTrigger:
      return "camera_trigger";
  }
  return "?";
}

// An input's level and when it last changed (the kernel's edge timestamp where the device gives
// one, CLOCK_MONOTONIC ns; else when the change was seen).
struct LineLevel {
  bool high = false;
  std::int64_t changed_ns = 0;
};

class DigitalIo : public DeviceLifecycle {
 public:
  // Whether the config names this line (an unnamed output is not driven; an unnamed request
  // means positioning is asked for by the CLI only).
  virtual bool has(HandshakeLine line) const noexcept = 0;

  // RT: the input's current level. False when it cannot be read now (device lost, line not
  // configured): the caller keeps its last known level and the device health says why.
  virtual bool read(HandshakeLine line, LineLevel& out) noexcept = 0;

  // RT: drive an output. Writes only on a change (a GPIO write is a syscall); a line the config
  // does not name is ignored. Never blocks.
  virtual void write(HandshakeLine line, bool high) noexcept = 0;
};

}  // namespace mpos
