#include "mpos/text/number_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace mpos::text {

namespace {

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Trims, then drops one '+' unless another sign follows ("+-1" stays invalid).
std::string_view number_body(std::string_view text) {
  text = trim_blanks(text);
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  return text;
}

// The whole of `text` (after number_body) as one T, by std::from_chars(…, format...): a decimal
// integer, or a double in fixed or scientific form.
template <typename T, typename... Format>
NumberStatus parse_whole(std::string_view text, T& out, Format... format) {
  text = number_body(text);
  T value{};
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, format...);
  if (ptr != end || text.empty()) {
    return NumberStatus::not_numeric;
  }
  if (ec == std::errc::result_out_of_range) {
    return NumberStatus::out_of_range;
  }
  if (ec != std::errc()) {
    return NumberStatus::not_numeric;
  }
  out = value;
  return NumberStatus::ok;
}

std::size_t put(std::string_view text, char* out, std::size_t capacity) {
  if (text.size() > capacity) {
    return 0;
  }
  std::memcpy(out, text.data(), text.size());
  return text.size();
}

std::size_t length(const std::to_chars_result& r, const char* out) {
  return r.ec == std::errc() ? static_cast<std::size_t>(r.ptr - out) : 0;
}

// "-0.000" (a value that rounded to zero) loses its sign: shifts the text left by one.
std::size_t unsigned_zero(char* out, std::size_t n) {
  if (n > 1 && out[0] == '-' &&
      std::all_of(out + 1, out + n, [](char c) { return c == '0' || c == '.'; })) {
    std::memmove(out, out + 1, n - 1);
    return n - 1;
  }
  return n;
}

}  // namespace

std::string_view trim_blanks(std::string_view text) noexcept {
  while (!text.empty() && is_blank(text.front())) {
    text.remove_prefix(1);
  }
  while (!text.empty() && is_blank(text.back())) {
    text.remove_suffix(1);
  }
  return text;
}

NumberStatus parse_real(std::string_view text, double& out) noexcept {
  return parse_whole(text, out, std::chars_format::general);
}

NumberStatus parse_integer(std::string_view text, std::int64_t& out) noexcept {
  return parse_whole(text, out, 10);
}

NumberStatus parse_integer(std::string_view text, std::uint64_t& out) noexcept {
  return parse_whole(text, out, 10);
}

std::size_t format_shortest(double value, char* out, std::size_t capacity) noexcept {
  if (std::isnan(value)) {
    return put("nan", out, capacity);
  }
  return length(std::to_chars(out, out + capacity, value), out);
}

std::size_t format_fixed(double value, int decimals, char* out, std::size_t capacity,
                         TrailingZeros zeros) noexcept {
  if (std::isnan(value)) {
    return put("nan", out, capacity);
  }
  std::size_t n = length(
      std::to_chars(out, out + capacity, value, std::chars_format::fixed, std::max(decimals, 0)),
      out);
  if (n == 0 || !std::isfinite(value)) {
    return n;
  }
  if (zeros == TrailingZeros::trim && std::memchr(out, '.', n) != nullptr) {
    while (out[n - 1] == '0') {
      --n;
    }
    if (out[n - 1] == '.') {
      --n;
    }
  }
  return unsigned_zero(out, n);
}

std::size_t format_significant(double value, int digits, char* out, std::size_t capacity) noexcept {
  if (std::isnan(value)) {
    return put("nan", out, capacity);
  }
  if (value == 0.0) {
    value = 0.0;  // -0.0 too
  }
  return length(
      std::to_chars(out, out + capacity, value, std::chars_format::general, std::max(digits, 1)),
      out);
}

std::size_t format_integer(std::int64_t value, char* out, std::size_t capacity) noexcept {
  return length(std::to_chars(out, out + capacity, value), out);
}

std::size_t format_integer(std::uint64_t value, char* out, std::size_t capacity) noexcept {
  return length(std::to_chars(out, out + capacity, value), out);
}

}  // namespace mpos::text
