#include "column_selection.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mpos::detail {

std::vector<std::size_t> resolve_columns(const std::vector<std::size_t>& requested,
                                         std::size_t available, const char* what) {
  if (requested.empty()) {
    std::vector<std::size_t> all(available);
    for (std::size_t i = 0; i < available; ++i) {
      all[i] = i;
    }
    return all;
  }
  for (std::size_t i = 0; i < requested.size(); ++i) {
    if (requested[i] >= available) {
      throw std::invalid_argument(std::string(what) + " index " + std::to_string(requested[i]) +
                                  " is out of range (the trace has " + std::to_string(available) +
                                  ")");
    }
    if (std::find(requested.begin(), requested.begin() + static_cast<std::ptrdiff_t>(i),
                  requested[i]) != requested.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument(std::string(what) + " index " + std::to_string(requested[i]) +
                                  " is selected twice");
    }
  }
  return requested;
}

}  // namespace mpos::detail
