#pragma once
// Frames and sources for the CAN tests: two distance sensors in one frame (0x181, little-endian
// u16 in 0.01 mm at bytes 0 and 2) and one in an extended-id frame (0x18FF0010, big-endian s32
// in µm).

#include <linux/can/error.h>

#include <memory>

#include "mpos/socketcan/socketcan_source.hpp"

namespace mpos::socketcan::test {

inline CanSignalLayout distance_u16(std::uint8_t byte) {
  CanSignalLayout l;
  l.id = {0x181, false};
  l.byte_offset = byte;
  l.length = 2;
  l.scale = 0.01;
  return l;
}

inline CanSignalLayout distance_s32_extended() {
  CanSignalLayout l;
  l.id = {0x18FF0010, true};
  l.length = 4;
  l.order = ByteOrder::kBig;
  l.is_signed = true;
  l.scale = 0.001;
  return l;
}

inline SocketCanConfig three_sensor_config() {
  SocketCanConfig c;
  c.where = "signals[0] 'd1'";
  c.channels = {{distance_u16(0), 0}, {distance_u16(2), 1}, {distance_s32_extended(), 2}};
  return c;
}

inline CanMessage frame_with(const CanSignalLayout& a, double va,
                             const CanSignalLayout* b = nullptr, double vb = 0.0,
                             std::int64_t at_ns = 1000) {
  CanMessage m;
  m.id = a.id;
  m.length = 8;
  encode(a, va, std::span<std::uint8_t>(m.data.data(), m.length));
  if (b != nullptr) {
    encode(*b, vb, std::span<std::uint8_t>(m.data.data(), m.length));
  }
  m.received_ns = at_ns;
  return m;
}

inline CanMessage error_frame(std::uint32_t error_class) {
  CanMessage m;
  m.error = true;
  m.error_class = error_class;
  m.length = 8;
  return m;
}

}  // namespace mpos::socketcan::test
