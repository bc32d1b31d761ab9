#pragma once
// One CAN or CAN FD frame as the driver sees it, independent of the kernel's structs so a fake
// port can produce the same thing a SocketCAN socket does.

#include <array>
#include <cstdint>

namespace mpos::socketcan {

inline constexpr std::size_t kMaxCanPayload = 64;  // CAN FD; classic CAN carries at most 8

struct CanId {
  std::uint32_t value = 0;  // 11 bits (standard) or 29 bits (extended)
  bool extended = false;

  bool operator==(const CanId&) const = default;
};

struct CanMessage {
  CanId id;
  bool fd = false;     // a CAN FD frame (up to 64 data bytes)
  bool error = false;  // an error frame: `error_class` holds the kernel's CAN_ERR_* bits
  std::uint32_t error_class = 0;
  std::uint8_t length = 0;  // data bytes
  std::array<std::uint8_t, kMaxCanPayload> data{};
  std::int64_t received_ns = 0;  // the kernel's receive stamp, CLOCK_MONOTONIC
};

}  // namespace mpos::socketcan
