#pragma once
// The model file's optional key `signal_linear_ranges` (model_file.hpp), both ways.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mpos/training/linear_range.hpp"

namespace mpos::detail {

// [{"signal", "min", "max", "min_cut", "max_cut"}, ...]; an unbounded end is null.
nlohmann::json linear_ranges_json(const std::vector<SignalLinearRange>& ranges);

// Throws FileError naming `source` and the key for anything but that form, a signal not in
// `signals` or listed twice, or min > max.
std::vector<SignalLinearRange> parse_linear_ranges(const nlohmann::json& value,
                                                   const std::vector<std::string>& signals,
                                                   const std::string& source);

}  // namespace mpos::detail
