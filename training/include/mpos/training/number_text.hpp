#pragma once
// Numbers as std::string, for the file formats and messages: thin conveniences over mpos's one
// number parser and formatter (mpos/text/number_text.hpp, where the rules are), so a trace, a
// model, a CSV and an RSI packet read and write numbers alike.

#include <optional>
#include <string>
#include <string_view>

#include "mpos/text/number_text.hpp"

namespace mpos {

// The whole of `text` (surrounding blanks and one leading '+' allowed) as a number: "nan" and
// "inf" in any case are returned as such; nullopt for anything else that is not a complete
// number, and for a value beyond double's range.
std::optional<double> parse_number(std::string_view text);

// The shortest text that reads back as exactly `value` (nan, inf, -inf for those).
std::string format_number(double value);

// `value` with `decimals` digits after the point ("%.*f"; zero without a sign), for messages
// and tables.
std::string format_fixed(double value, int decimals);

// `value` with `digits` significant digits ("%.*g").
std::string format_significant(double value, int digits);

// Strips blanks (space, tab, CR, LF) from both ends.
inline std::string_view trim(std::string_view text) { return text::trim_blanks(text); }

}  // namespace mpos
