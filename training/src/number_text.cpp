#include "mpos/training/number_text.hpp"

#include <algorithm>
#include <array>

namespace mpos {

std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  if (text::parse_real(text, value) != text::NumberStatus::ok) {
    return std::nullopt;
  }
  return value;
}

std::string format_number(double value) {
  std::array<char, text::kShortestChars> buf{};
  return {buf.data(), text::format_shortest(value, buf.data(), buf.size())};
}

std::string format_fixed(double value, int decimals) {
  // Up to 309 integer digits, the sign and the point, then the decimals.
  decimals = std::clamp(decimals, 0, 1000);
  std::string out(312 + static_cast<std::size_t>(decimals), '\0');
  out.resize(text::format_fixed(value, decimals, out.data(), out.size()));
  return out;
}

std::string format_significant(double value, int digits) {
  // %g never writes more than the digits, the sign, the point and a 5-character exponent.
  digits = std::clamp(digits, 1, 1000);
  std::string out(8 + static_cast<std::size_t>(digits), '\0');
  out.resize(text::format_significant(value, digits, out.data(), out.size()));
  return out;
}

}  // namespace mpos
