#pragma once
// A fault as an integrator reads it: the code's name and what it means in this cell, e.g.
// "robot_link: the robot's packets come every 4.0 ms, robot.cycle_ms is 12". Used by the log,
// `mpos status` and the DDS Fault and Status topics alike.

#include <cstdint>
#include <string>

#include "mpos/rt/correction.hpp"

namespace mpos::daemon {

struct FaultContext {
  std::int64_t period_ns = 0;  // the robot's measured packet period
  int cycle_ms = 0;            // robot.cycle_ms
};

std::string fault_text(rt::FaultCode code, std::uint32_t detail, const FaultContext& context);

}  // namespace mpos::daemon
