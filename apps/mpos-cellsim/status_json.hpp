#pragma once
// The `status` reply: a snapshot of the cell simulator as JSON (NaN values as null), keys in a
// fixed, readable order (poses X Y Z A B C).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cellsim_types.hpp"

namespace mpos::cellsim {

nlohmann::ordered_json status_json(const Snapshot& s, const std::vector<std::string>& sensor_names,
                                   const CellSimConfig& config);

}  // namespace mpos::cellsim
