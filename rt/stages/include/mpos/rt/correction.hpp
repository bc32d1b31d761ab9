#pragma once
// What the compute stage tells the RSI stage each cycle: the whole correction offset it wants
// the robot to have now (relative to where the motion started), and the loop's state.
// The RSI stage turns the offset into what the controller expects: in absolute mode the offset
// itself, in relative mode only the part not yet sent, so each increment is sent exactly once.

#include <cstdint>

#include <array>

#include "mpos/hal/pose.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos::rt {

enum class LoopState : std::uint8_t {
  kIdle,         // no motion commanded
  kPositioning,  // correcting until the stop criterion holds
  kTracking,     // correcting without end (a moving part)
  kDone,         // positioning converged; holding
  kFault,        // motion stopped; see FaultCode
  kTraining,     // moving along the training plan and recording the trace
};

enum class FaultCode : std::uint8_t {
  kNone,
  kNoModel,
  kSignalInvalid,
  kNotFinite,
  kStepLimit,
  kRateLimit,
  kOffsetLimit,
  kTimeout,
  kRobotLost,
  kUnobservable,  // the signals still valid cannot see a controlled DOF (fault_detail: the DOF)
  kNoRobotPose,   // training needs the robot's pose (<RIst>) in every packet
  kRobotLink,     // what the robot applied cannot be known, or its cycle is not the configured
                  // one (fault_detail: the LinkFault)
};

// Why the RSI link lets nothing move, when it does not.
enum class LinkFault : std::uint8_t {
  kNone,
  kNoDelay,            // the robot sends no Delay.D: what it applied cannot be confirmed
  kDelayUnreadable,    // its Delay.D was unreadable
  kDelayInconsistent,  // its Delay.D does not agree with the packets it sent
  kCycleMismatch,      // its packets do not come every configured cycle
};

const char* to_string(LoopState s);
const char* to_string(FaultCode f);
const char* to_string(LinkFault f);

struct CorrectionCommand {
  std::uint64_t sequence = 0;
  std::uint64_t session = 0;               // which motion the offset belongs to; a new one restarts
  PoseVector offset = PoseVector::Zero();  // wanted total correction, mm and deg
  PoseVector delta_r = PoseVector::Zero();  // Δr = Jᵀ·Δs of this cycle, for telemetry
  // What the robot held before the answer to packet `ipoc` (the RSI stage's books), and
  // whether the link lets it move.
  PoseVector robot_applied = PoseVector::Zero();
  LinkFault link_fault = LinkFault::kNone;
  LoopState state = LoopState::kIdle;
  FaultCode fault = FaultCode::kNone;
  std::uint8_t fault_detail = 0;      // the signal or DOF index the fault names
  std::uint64_t invalid_mask = 0;     // bit i: model signal i is invalid this cycle
  std::uint8_t model_variant = 0;     // hal/model_variant.hpp
  bool request_flag = false;          // the robot program's request tag as this step saw it
  std::uint64_t ipoc = 0;             // of the newest robot packet when this was computed
  std::uint64_t trainings_done = 0;   // completed training motions since start
  std::uint32_t training_cycles = 0;  // cycles of the current or last training
  std::uint8_t approaches = 0;        // far points the one-side approach visited, this positioning
  std::int64_t made_ns = 0;           // CLOCK_MONOTONIC when the compute stage made it
  // Δs of the model's signals (row order of J) and their states, for telemetry.
  std::uint32_t signals = 0;
  SignalVector delta_s = SignalVector::Zero();
  std::array<SignalState, kMaxSignals> signal_state{};
};

// One answered packet, for telemetry: what came, when the answer left, what it carried.
struct CycleSample {
  std::uint64_t ipoc = 0;  // of the packet answered
  std::int64_t received_ns = 0;
  std::int64_t answered_ns = 0;
  PoseVector correction_sent = PoseVector::Zero();  // RKorr as sent (mode-dependent)
  CorrectionCommand command;                        // the command the answer was made from
};

}  // namespace mpos::rt
