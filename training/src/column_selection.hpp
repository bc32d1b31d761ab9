#pragma once
// Checking the column indices a caller selects from a trace (SolveOptions, the alignment).

#include <cstddef>
#include <vector>

namespace mpos::detail {

// `requested` checked against `available` columns (out of range, twice: std::invalid_argument
// naming `what`); empty means all, in trace order.
std::vector<std::size_t> resolve_columns(const std::vector<std::size_t>& requested,
                                         std::size_t available, const char* what);

}  // namespace mpos::detail
