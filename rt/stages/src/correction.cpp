#include "mpos/rt/correction.hpp"

namespace mpos::rt {

const char* to_string(LoopState s) {
  switch (s) {
    case LoopState::kIdle:
      return "idle";
    case LoopState::kPositioning:
      return "positioning";
    case LoopState::kTracking:
      return "tracking";
    case LoopState::kDone:
      return "done";
    case LoopState::kFault:
      return "fault";
    case LoopState::kTraining:
      return "training";
  }
  return "unknown";
}

const char* to_string(FaultCode f) {
  switch (f) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kNoModel:
      return "no_model";
    case FaultCode::kSignalInvalid:
      return "signal_invalid";
    case FaultCode::kNotFinite:
      return "not_finite";
    case FaultCode::kStepLimit:
      return "step_limit";
    case FaultCode::kRateLimit:
      return "rate_limit";
    case FaultCode::kOffsetLimit:
      return "offset_limit";
    case FaultCode::kTimeout:
      return "timeout";
    case FaultCode::kRobotLost:
      return "robot_lost";
    case FaultCode::kUnobservable:
      return "unobservable";
    case FaultCode::kNoRobotPose:
      return "no_robot_pose";
    case FaultCode::kRobotLink:
      return "robot_link";
  }
  return "unknown";
}

const char* to_string(LinkFault f) {
  switch (f) {
    case LinkFault::kNone:
      return "none";
    case LinkFault::kNoDelay:
      return "no_delay";
    case LinkFault::kDelayUnreadable:
      return "delay_unreadable";
    case LinkFault::kDelayInconsistent:
      return "delay_inconsistent";
    case LinkFault::kCycleMismatch:
      return "cycle_mismatch";
  }
  return "unknown";
}

}  // namespace mpos::rt
