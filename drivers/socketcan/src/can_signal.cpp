#include "mpos/socketcan/can_signal.hpp"

#include <cmath>
#include <limits>

namespace mpos::socketcan {

namespace {

constexpr std::uint32_t kStandardIdMax = 0x7FF;
constexpr std::uint32_t kExtendedIdMax = 0x1FFFFFFF;

std::uint64_t field_mask(std::uint8_t length) noexcept {
  return length >= 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8U * length)) - 1U;
}

}  // namespace

std::string check(const CanSignalLayout& l) {
  const std::uint32_t id_max = l.id.extended ? kExtendedIdMax : kStandardIdMax;
  if (l.id.value > id_max) {
    return "id " + std::to_string(l.id.value) + " does not fit " +
           (l.id.extended ? "29 bits (extended)" : "11 bits (standard; set extended: true)");
  }
  if (l.length < 1 || l.length > 8) {
    return "length " + std::to_string(l.length) + " bytes is outside 1..8";
  }
  if (l.byte_offset + l.length > kMaxCanPayload) {
    return "bytes " + std::to_string(l.byte_offset) + ".." +
           std::to_string(l.byte_offset + l.length - 1) + " do not fit a 64-byte CAN FD frame";
  }
  if (!std::isfinite(l.scale) || l.scale == 0.0) {
    return "scale must be a finite non-zero number";
  }
  if (!std::isfinite(l.offset)) {
    return "offset must be finite";
  }
  return "";
}

bool decode(const CanSignalLayout& l, std::span<const std::uint8_t> data, double& value) noexcept {
  if (l.length < 1 || l.length > 8 ||
      static_cast<std::size_t>(l.byte_offset) + l.length > data.size()) {
    return false;
  }
  std::uint64_t raw = 0;
  for (std::uint8_t i = 0; i < l.length; ++i) {
    const std::uint8_t byte = data[l.byte_offset + i];
    const unsigned shift = l.order == ByteOrder::kLittle ? 8U * i : 8U * (l.length - 1U - i);
    raw |= static_cast<std::uint64_t>(byte) << shift;
  }
  double number = 0.0;
  if (l.is_signed) {
    const std::uint64_t sign = std::uint64_t{1} << (8U * l.length - 1U);
    const auto extended = static_cast<std::int64_t>((raw ^ sign) - sign);  // sign-extend
    number = static_cast<double>(extended);
  } else {
    number = static_cast<double>(raw);
  }
  value = number * l.scale + l.offset;
  return true;
}

bool encode(const CanSignalLayout& l, double value, std::span<std::uint8_t> data) noexcept {
  if (l.length < 1 || l.length > 8 ||
      static_cast<std::size_t>(l.byte_offset) + l.length > data.size()) {
    return false;
  }
  const double counts = std::round((value - l.offset) / l.scale);
  const unsigned bits = 8U * l.length;
  std::uint64_t raw = 0;
  if (l.is_signed) {
    const double hi = std::ldexp(1.0, static_cast<int>(bits) - 1) - 1.0;
    const double lo = -std::ldexp(1.0, static_cast<int>(bits) - 1);
    const double clamped = std::isnan(counts) ? 0.0 : std::fmin(std::fmax(counts, lo), hi);
    raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(clamped)) & field_mask(l.length);
  } else {
    const double hi = bits >= 64 ? static_cast<double>(std::numeric_limits<std::uint64_t>::max())
                                 : std::ldexp(1.0, static_cast<int>(bits)) - 1.0;
    const double clamped = std::isnan(counts) ? 0.0 : std::fmin(std::fmax(counts, 0.0), hi);
    raw =
        clamped >= 18446744073709549568.0 ? ~std::uint64_t{0} : static_cast<std::uint64_t>(clamped);
  }
  for (std::uint8_t i = 0; i < l.length; ++i) {
    const unsigned shift = l.order == ByteOrder::kLittle ? 8U * i : 8U * (l.length - 1U - i);
    data[l.byte_offset + i] = static_cast<std::uint8_t>((raw >> shift) & 0xFFU);
  }
  return true;
}

}  // namespace mpos::socketcan
