#pragma once
// Where a signal sits in a CAN frame and how its raw bits become a value in signal units:
// value = raw × scale + offset, raw being `length` bytes from `byte_offset`, in the configured
// byte order, signed (two's complement) or not. Whole bytes, as CAN distance sensors send them
// (a bit-level DBC layout can follow when a sensor needs it).

#include <cstdint>
#include <span>
#include <string>

#include "mpos/socketcan/can_message.hpp"

namespace mpos::socketcan {

enum class ByteOrder : std::uint8_t { kLittle, kBig };  // Intel, Motorola

struct CanSignalLayout {
  CanId id;
  std::uint8_t byte_offset = 0;
  std::uint8_t length = 2;  // bytes, 1..8
  ByteOrder order = ByteOrder::kLittle;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
};

// "" when the layout is usable, else what is wrong with it ("length 9 is outside 1..8").
std::string check(const CanSignalLayout& layout);

// The value of `layout` in `data`; false when the frame is too short to hold it (or the layout
// fails check()). Never allocates.
bool decode(const CanSignalLayout& layout, std::span<const std::uint8_t> data,
            double& value) noexcept;

// The raw integer that `value` encodes to (rounded, saturated at the field's range), written
// into `data`: what a simulated sensor sends. False when `data` is too short.
bool encode(const CanSignalLayout& layout, double value, std::span<std::uint8_t> data) noexcept;

}  // namespace mpos::socketcan
