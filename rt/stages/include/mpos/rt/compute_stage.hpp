#pragma once
// The compute stage's logic, one call per cycle (the thread around it is in pipeline.hpp):
// Δs = s − s0, the J for the signals valid this cycle, Δr = Jᵀ·Δs (paper eq. 18), the
// controller, the safety limits, the stop criterion, and the training motion with its
// recording. No heap, no locks, no I/O: fixed-size Eigen products only.

#include <array>
#include <cstdint>

#include "mpos/hal/robot_link.hpp"
#include "mpos/hal/signal_frame.hpp"
#include "mpos/hal/training_plan.hpp"
#include "mpos/rt/active_model.hpp"
#include "mpos/rt/controller.hpp"
#include "mpos/rt/conveyor_encoder.hpp"
#include "mpos/rt/correction.hpp"
#include "mpos/rt/one_side_approach.hpp"
#include "mpos/rt/window_sum.hpp"

namespace mpos::rt {

enum class LoopRequest : std::uint8_t { kPosition, kTrack, kStop, kTrain };

// What the control side asks for; the plan matters for kTrain only.
struct ControlRequest {
  LoopRequest kind = LoopRequest::kStop;
  TrainingPlan plan;
  // kTrack: estimate the part's velocity and feed it forward (controller.hpp); off tracks as
  // positioning does, lagging a moving part.
  bool feed_forward = true;
  bool use_encoder = true;  // tracking: a configured conveyor encoder's velocity, not the estimate
};

// One row of the training trace, handed to the non-RT side through a ring; outside a training,
// one row of the control trace (paper 5.2), from which the non-RT side learns signals added
// after the training and re-teaches replaced ones.
struct TrainingSample {
  LoopState loop_state = LoopState::kTraining;  // kTraining: a training row; else a control row
  std::uint64_t ipoc = 0;
  std::int64_t t_ns = 0;
  bool nominal = false;                  // in the nominal window: r0 and s0 are averaged over these
  PoseVector pose = PoseVector::Zero();  // <RIst> of the newest packet
  PoseVector commanded = PoseVector::Zero();  // offset in force before this cycle's step
  std::uint32_t count = 0;                    // signals in the frame
  SignalVector values = SignalVector::Zero();
  std::array<SignalState, kMaxSignals> state{};
};

// What the RSI stage tells the compute stage about the robot with each packet.
struct RobotLinkState {
  PoseVector applied = PoseVector::Zero();  // the correction it holds (the RSI stage's books)
  LinkFault fault = LinkFault::kNone;       // why it must not move, if it must not
  bool period_ready = false;                // its packet period is measured: it may move
};

// fault_detail of kSignalInvalid when the whole frame is stale rather than one signal invalid.
inline constexpr std::uint8_t kStaleFrameDetail = 255;

// Members are grouped by purpose, not packed: one instance, and 52 bytes of padding in a 110 KB
// object do not matter.
class ComputeStage {  // NOLINT(clang-analyzer-optin.performance.Padding)
 public:
  // A request from the control side, applied at the next cycle.
  void request(const ControlRequest& r) noexcept;
  void request(LoopRequest r) noexcept;

  // The newest robot packet (its pose is recorded by the training), with what the RSI stage
  // knows of the robot: the correction it holds before this packet's answer, and whether the
  // link lets it move.
  void robot_input(const RobotInput& in, const RobotLinkState& link) noexcept;

  // The robot link opened a new RSI session, or went silent: motion stops, and the offset is
  // what the robot holds (nothing in a new session).
  void link_reset(std::uint64_t link_session, bool robot_lost, const PoseVector& applied) noexcept;

  const CorrectionCommand& step(const ActiveModel& model, const SignalFrame& frame,
                                std::int64_t now_ns) noexcept;

  const CorrectionCommand& last() const noexcept { return cmd_; }
  // The robot program's request flag as the pipeline last read it, carried in the commands so
  // that the answer to a packet whose request has not reached this stage yet can tell.
  void note_request_flag(bool high) noexcept { cmd_.request_flag = high; }
  // The last step's Δr is within tolerance on every DOF the model controls, while positioning,
  // tracking or done (the in-tolerance output; the stop criterion also asks for the hold time).
  bool in_tolerance(const ActiveModel& model) const noexcept;

  // The training or control-trace row the last step recorded, or nullptr.
  const TrainingSample* training_sample() const noexcept {
    return sample_ready_ ? &sample_ : nullptr;
  }

 private:
  void fault(FaultCode code, std::size_t detail) noexcept;
  void start(const ControlRequest& r, std::int64_t now_ns) noexcept;
  const ModelJacobian* select_jacobian(const ActiveModel& model, bool& blind,
                                       Dof& blind_dof) noexcept;
  bool converged(const ActiveModel& model) noexcept;
  void training_step(const ActiveModel& model, const SignalFrame& frame,
                     std::int64_t now_ns) noexcept;
  void record_row(const SignalFrame& frame, std::int64_t now_ns, bool nominal,
                  const PoseVector& commanded) noexcept;
  // Checks the safety limits and adds the increment; a violation is a fault and adds nothing.
  bool apply(const PoseVector& inc, const LoopParams& p, std::int64_t now_ns) noexcept;
  bool within_rate(const PoseVector& inc, const LoopParams& p, std::int64_t now,
                   std::size_t& dof) noexcept;

  // The correction of the last second, per DOF: |increments| over a ring of cycles.
  static constexpr std::size_t kRateWindow = 1024;  // ≥ one second of 1 ms cycles
  WindowSum<PoseVector, kRateWindow> recent_{1'000'000'000};

  // Δr over the hold time, for the stop criterion: its mean must be within tolerance.
  std::array<PoseVector, kRateWindow> held_{};
  std::size_t held_head_ = 0;
  std::size_t held_count_ = 0;
  PoseVector held_sum_ = PoseVector::Zero();

  CorrectionCommand cmd_;
  Controller controller_;
  OneSideApproach approach_;  // of the current positioning
  bool feed_forward_ = true;  // of the current tracking
  bool use_encoder_ = true;
  ConveyorEncoder encoder_;
  bool pending_ = false;
  ControlRequest pending_request_;
  std::int64_t started_ns_ = 0;
  std::int64_t mask_wait_since_ns_ = -1;  // waiting for the non-RT side to solve a mask
  bool awaiting_signals_ = false;         // a motion began and has not seen all signals yet
  std::uint64_t seen_valid_ = 0;          // the model's signals seen valid since it began

  TrainingPlan plan_;
  PoseVector training_base_ = PoseVector::Zero();
  TrainingSample sample_;
  bool sample_ready_ = false;

  PoseVector robot_pose_ = PoseVector::Zero();
  bool has_robot_pose_ = false;
  // Nothing holds motion back until the RSI stage says so with a packet.
  RobotLinkState link_{PoseVector::Zero(), LinkFault::kNone, true};
};

}  // namespace mpos::rt
