#pragma once
// The reply mpos sends for each robot packet, and its formatter:
//   <Sen Type="ImFree"><RKorr X="0.0125" Y="0.0000" … C="0.0000"/><DiO>1</DiO><Out o1="1" o2="0"/>
//   <IPOC>8412336</IPOC></Sen>   (one line, no whitespace)
// Corrections are written fixed with 4 decimals (0.1 µm, 0.0001 deg); output tag values as
// integers when integral, otherwise fixed with up to 6 decimals (trailing zeros dropped); a
// value that rounds to zero is written without a sign. Attributes of one group share one
// element; elements come in the order of their first tag in the layout, IPOC last. Numbers go
// through mpos's one formatter (mpos/text/number_text.hpp, std::to_chars), so the locale does
// not matter.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mpos/rsi/limits.hpp"
#include "mpos/rsi/reply_layout.hpp"

namespace mpos::rsi {

struct SensorReply {
  std::uint64_t ipoc = 0;  // echoed unchanged from the robot packet being answered
  // X Y Z A B C for RKorr, A1 … A6 for AKorr.
  std::array<double, 6> correction{};
  // Output tags, in the layout's TagSet order.
  std::array<double, kMaxTags> tag_values{};
};

// Writes the reply into buffer[0, capacity) and returns the number of bytes written (no NUL
// is added). Returns 0 when it does not fit or when a value is NaN or infinite: the controller
// cannot take those, and the caller must decide what to send instead. Never writes past
// capacity, never allocates, never throws.
std::size_t format_sensor_reply(const SensorReply& reply, const ReplyLayout& layout, char* buffer,
                                std::size_t capacity) noexcept;

}  // namespace mpos::rsi
