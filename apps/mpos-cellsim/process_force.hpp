#pragma once
// mpos-cellsim --process-force: the direction a process force pushes the tool in once a
// positioning program is done (a press-fit, a screwdriver, a gripper closing), written as
// mposd's controller.approach is: signed DOFs, "-X,+Z".

#include <string_view>

#include "mpos/hal/pose.hpp"

namespace mpos::cellsim {

// Per DOF −1, 0 or +1. Throws std::invalid_argument naming the item that is not a signed DOF
// or a DOF given twice.
PoseVector process_force(std::string_view spec);

}  // namespace mpos::cellsim
