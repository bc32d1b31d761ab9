#include "fault_text.hpp"

#include <array>
#include <cstdio>

#include "mpos/hal/dof.hpp"

namespace mpos::daemon {

namespace {

std::string link_fault_text(rt::LinkFault f, const FaultContext& c) {
  switch (f) {
    case rt::LinkFault::kNone:
      break;
    case rt::LinkFault::kNoDelay:
      return "the robot's packets carry no Delay.D, so what it applied cannot be confirmed "
             "(add DEF_Delay to the SEND section of its RSI Ethernet config)";
    case rt::LinkFault::kDelayUnreadable:
      return "the robot's Delay.D could not be read, so what it applied is not known";
    case rt::LinkFault::kDelayInconsistent:
      return "the robot's Delay.D does not agree with the packets that came, so what it applied "
             "is not known (start RSI again in the robot program)";
    case rt::LinkFault::kCycleMismatch: {
      std::array<char, 128> text{};
      std::snprintf(text.data(), text.size(),
                    "the robot's packets come every %.1f ms, robot.cycle_ms is %d",
                    static_cast<double>(c.period_ns) * 1e-6, c.cycle_ms);
      return text.data();
    }
  }
  return "the link to the robot cannot be trusted";
}

}  // namespace

std::string fault_text(rt::FaultCode code, std::uint32_t detail, const FaultContext& context) {
  std::string text = rt::to_string(code);
  switch (code) {
    case rt::FaultCode::kUnobservable:
      return text + ": the remaining signals cannot see " +
             std::string(dof_name(static_cast<Dof>(detail)));
    case rt::FaultCode::kRobotLink:
      return text + ": " + link_fault_text(static_cast<rt::LinkFault>(detail), context);
    case rt::FaultCode::kStepLimit:
    case rt::FaultCode::kRateLimit:
    case rt::FaultCode::kOffsetLimit:
    case rt::FaultCode::kNotFinite:
      return detail < kMaxDofs ? text + " (" + std::string(dof_name(static_cast<Dof>(detail))) + ")"
                               : text;
    default:
      return text;
  }
}

}  // namespace mpos::daemon
