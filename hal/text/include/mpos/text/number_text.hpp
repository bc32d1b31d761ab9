#pragma once
// Numbers as text, one way for all of mpos: the RT RSI codec (drivers/rsi), the simulated
// controller's packets (apps/mpos-cellsim), and the files (training's traces, models and CSV,
// `mpos record`'s CSV). Everything here is noexcept, allocates nothing, ignores the locale and
// writes only into a caller's buffer; training/number_text.hpp has the std::string forms for the
// file formats and messages, on top of these.
//
// Parsing: std::from_chars (exact: the nearest double) over the whole text after trimming
// blanks (space, tab, CR, LF) and one leading '+' (from_chars takes none; spreadsheets and some
// controllers write it: "+-1" and "++1" stay invalid). Nothing else may surround the number:
// "1.5 mm", "0x10" and "" are not numbers. "nan", "inf" and "infinity" (any case) are read as
// such; a caller that needs a finite value checks. A value beyond double's range (or so small
// that it would read as 0, such as 1e-400) is out_of_range, not ±inf or 0.
//
// Formatting:
// - format_shortest: the shortest text that reads back as exactly the same double (the
//   round-trip form; lossless, so a file written and read back has the same values).
// - format_fixed: `decimals` digits after the point, correctly rounded ("%.*f"); with
//   TrailingZeros::trim the trailing zeros (and then the point) are dropped. What the RSI
//   attributes and the <Rob> packet carry.
// - format_significant: `digits` significant digits ("%.*g"), for messages and reports.
// - format_integer: decimal integers.
// All three write NaN as "nan" (whatever its sign bit) and infinities as "inf" / "-inf". The
// shortest form is exact, so -0.0 is "-0"; in the other two a value that comes out as zero has
// no sign ("0.0000", never "-0.0000": a controller writes 0.0000, and the sign says nothing).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace mpos::text {

enum class NumberStatus : std::uint8_t {
  ok,            // the whole text is a number of the type (a real may be nan or inf)
  not_numeric,   // empty, not a number of the type, or something around it
  out_of_range,  // a number that the type cannot hold
};

// Strips blanks (space, tab, CR, LF) from both ends.
std::string_view trim_blanks(std::string_view text) noexcept;

// `out` is written only when the result is ok.
NumberStatus parse_real(std::string_view text, double& out) noexcept;
// Decimal integers; a '-' on an unsigned one is not_numeric.
NumberStatus parse_integer(std::string_view text, std::int64_t& out) noexcept;
NumberStatus parse_integer(std::string_view text, std::uint64_t& out) noexcept;

// Room for any double in its shortest form ("-2.2250738585072014e-308" is 24 characters).
inline constexpr std::size_t kShortestChars = 32;

enum class TrailingZeros : bool { keep, trim };

// Each writes into out[0, capacity) and returns the length written, or 0 when it does not fit
// (the buffer's content is then unspecified). No terminating NUL.
std::size_t format_shortest(double value, char* out, std::size_t capacity) noexcept;
std::size_t format_fixed(double value, int decimals, char* out, std::size_t capacity,
                         TrailingZeros zeros = TrailingZeros::keep) noexcept;
std::size_t format_significant(double value, int digits, char* out, std::size_t capacity) noexcept;

// Room for any 64-bit integer in decimal.
inline constexpr std::size_t kIntegerChars = 24;

// Decimal, a '-' for negative values (bool: 0 or 1).
std::size_t format_integer(std::int64_t value, char* out, std::size_t capacity) noexcept;
std::size_t format_integer(std::uint64_t value, char* out, std::size_t capacity) noexcept;
template <std::integral Integer>
requires(!std::same_as<Integer, std::int64_t> && !std::same_as<Integer, std::uint64_t>) std::size_t
    format_integer(Integer value, char* out, std::size_t capacity)
noexcept {
  if constexpr (std::is_signed_v<Integer>) {
    return format_integer(static_cast<std::int64_t>(value), out, capacity);
  } else {
    return format_integer(static_cast<std::uint64_t>(value), out, capacity);
  }
}

}  // namespace mpos::text
