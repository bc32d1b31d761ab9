#include "process_force.hpp"

#include <stdexcept>
#include <string>

#include "mpos/hal/dof.hpp"

namespace mpos::cellsim {

PoseVector process_force(std::string_view spec) {
  PoseVector force = PoseVector::Zero();
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    const std::string_view item = spec.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const auto dof = item.size() >= 2 && (item[0] == '+' || item[0] == '-')
                         ? dof_from_name(item.substr(1))
                         : std::nullopt;
    if (!dof) {
      throw std::invalid_argument("'" + std::string(item) +
                                  "' is not a DOF with the sign of the force (+X, -X, … +C, -C)");
    }
    const auto d = static_cast<Eigen::Index>(*dof);
    if (force[d] != 0.0) {
      throw std::invalid_argument(std::string(dof_name(*dof)) + " is given twice");
    }
    force[d] = item[0] == '+' ? 1.0 : -1.0;
    if (comma == std::string_view::npos) {
      break;
    }
    start = comma + 1;
  }
  return force;
}

}  // namespace mpos::cellsim
