#include "mpos/rt/compute_stage.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace mpos::rt {

namespace {

constexpr Eigen::Index kRotation = 3;  // X, Y, Z at 0..2; A, B, C at 3..5

// The stop criterion's band for single samples, in tolerances: wide enough for sensor noise,
// narrow enough to reject a motion sweeping through zero.
constexpr double kSampleBand = 4.0;

// A frame older than this means the acquisition thread has stalled.
constexpr std::int64_t kMaxFrameAgeNs = 100'000'000;

bool moving(LoopState s) {
  return s == LoopState::kPositioning || s == LoopState::kTracking || s == LoopState::kTraining;
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

void ComputeStage::request(const ControlRequest& r) noexcept {
  pending_ = true;
  pending_request_ = r;
}

void ComputeStage::request(LoopRequest r) noexcept {
  ControlRequest c;
  c.kind = r;
  request(c);
}

void ComputeStage::robot_input(const RobotInput& in, const RobotLinkState& link) noexcept {
  cmd_.ipoc = in.ipoc;
  has_robot_pose_ = in.has_pose;
  if (in.has_pose) {
    robot_pose_ = in.pose;
  }
  link_ = link;
  cmd_.robot_applied = link.applied;
  cmd_.link_fault = link.fault;
}

void ComputeStage::link_reset(std::uint64_t link_session, bool robot_lost,
                              const PoseVector& applied) noexcept {
  const bool restart = cmd_.session != 0 && link_session != cmd_.session;
  cmd_.session = link_session;
  cmd_.offset = applied;
  cmd_.robot_applied = applied;
  link_.applied = applied;
  controller_.reset();
  approach_.reset();
  // Motion cannot go on across a lost robot or a restarted RSI session; a first connection
  // keeps what was requested before it.
  if (moving(cmd_.state) && (robot_lost || restart)) {
    fault(FaultCode::kRobotLost, 0);
  }
}

void ComputeStage::fault(FaultCode code, std::size_t detail) noexcept {
  cmd_.state = LoopState::kFault;
  cmd_.fault = code;
  cmd_.fault_detail = static_cast<std::uint8_t>(detail);
}

void ComputeStage::start(const ControlRequest& r, std::int64_t now_ns) noexcept {
  const LoopRequest kind = r.kind;
  const TrainingPlan& plan = r.plan;
  feed_forward_ = r.feed_forward;
  use_encoder_ = r.use_encoder;
  if (kind == LoopRequest::kStop) {
    cmd_.state = LoopState::kIdle;
    return;
  }
  // A new motion clears an old fault; the offset continues from what the robot holds.
  cmd_.offset = link_.applied;
  cmd_.state = kind == LoopRequest::kPosition ? LoopState::kPositioning
               : kind == LoopRequest::kTrack  ? LoopState::kTracking
                                              : LoopState::kTraining;
  cmd_.fault = FaultCode::kNone;
  cmd_.fault_detail = 0;
  started_ns_ = now_ns;
  held_count_ = 0;
  held_sum_.setZero();
  mask_wait_since_ns_ = -1;
  awaiting_signals_ = true;
  seen_valid_ = 0;
  controller_.reset();
  approach_.reset();
  if (kind == LoopRequest::kTrain) {
    plan_ = plan;
    training_base_ = cmd_.offset;
    cmd_.training_cycles = 0;
  }
}

const ModelJacobian* ComputeStage::select_jacobian(const ActiveModel& model, bool& blind,
                                                   Dof& blind_dof) noexcept {
  blind = false;
  const std::uint64_t invalid = cmd_.invalid_mask;
  const ModelVariant* variant = nullptr;
  if (invalid == 0) {
    cmd_.model_variant = kFullModelVariant;
    return &model.jacobian;
  }
  if (std::popcount(invalid) == 1) {
    const auto i = static_cast<std::size_t>(std::countr_zero(invalid));
    cmd_.model_variant = static_cast<std::uint8_t>(1 + i);
    variant = &model.without[i];
  } else if (invalid == model.mask) {
    cmd_.model_variant = kMaskModelVariant;
    variant = &model.mask_variant;
  } else {
    cmd_.model_variant = kNoModelVariant;
    return nullptr;
  }
  if (!variant->observable) {
    blind = true;
    blind_dof = variant->blind_dof;
    return nullptr;
  }
  return &variant->jacobian;
}

bool ComputeStage::in_tolerance(const ActiveModel& model) const noexcept {
  const bool judged = cmd_.state == LoopState::kPositioning || cmd_.state == LoopState::kTracking ||
                      cmd_.state == LoopState::kDone;
  if (!judged || model.version == 0) {
    return false;
  }
  for (std::uint32_t j = 0; j < model.dofs; ++j) {
    const double tol =
        is_rotational(model.dof[j]) ? model.params.tolerance_deg : model.params.tolerance_mm;
    if (!(std::abs(cmd_.delta_r[static_cast<Eigen::Index>(model.dof[j])]) < tol)) {
      return false;
    }
  }
  return true;
}

bool ComputeStage::converged(const ActiveModel& model) noexcept {
  // The mean of Δr over the hold time, not every single sample, must be within tolerance: a
  // sensor's noise alone puts single samples outside 0.01 mm now and then, and the robot's
  // position is what is judged, not one reading.
  const LoopParams& p = model.params;
  // Samples spanning the hold time: 120 ms at 12 ms are 11 samples, 0 to 120 ms.
  const auto window = static_cast<std::size_t>(
      std::clamp(std::round(p.hold_s / p.cycle_s) + 1.0, 1.0, static_cast<double>(kRateWindow)));
  if (held_count_ == window) {
    const std::size_t oldest = (held_head_ + kRateWindow - window) % kRateWindow;
    held_sum_ -= held_[oldest];
    --held_count_;
  }
  held_[held_head_] = cmd_.delta_r;
  held_sum_ += cmd_.delta_r;
  held_head_ = (held_head_ + 1) % kRateWindow;
  ++held_count_;
  if (held_count_ < window) {
    return false;
  }
  // Besides the mean: no single sample far out (a motion sweeping through zero has a small
  // mean too), and nothing still in flight to the robot (it would move on after "done"):
  // neither what the controller commanded lately nor what the RSI stage has not yet paced out.
  const PoseVector mean = held_sum_ / static_cast<double>(held_count_);
  for (std::uint32_t j = 0; j < model.dofs; ++j) {
    const auto d = static_cast<Eigen::Index>(model.dof[j]);
    const double tol = is_rotational(model.dof[j]) ? p.tolerance_deg : p.tolerance_mm;
    if (std::abs(mean[d]) >= tol || std::abs(controller_.in_flight()[d]) >= tol ||
        std::abs(cmd_.offset[d] - link_.applied[d]) >= tol) {
      return false;
    }
    for (std::size_t i = 0; i < held_count_; ++i) {
      if (std::abs(held_[(held_head_ + kRateWindow - 1 - i) % kRateWindow][d]) >=
          kSampleBand * tol) {
        return false;
      }
    }
  }
  return true;
}

bool ComputeStage::within_rate(const PoseVector& inc, const LoopParams& p, std::int64_t now,
                               std::size_t& dof) noexcept {
  recent_.forget_before(now);
  for (Eigen::Index d = 0; d < 6; ++d) {
    const double cap = d >= kRotation ? p.max_rate_deg_s : p.max_rate_mm_s;
    if (recent_.sum()[d] + std::abs(inc[d]) > cap) {
      dof = static_cast<std::size_t>(d);
      return false;
    }
  }
  return true;
}

bool ComputeStage::apply(const PoseVector& inc, const LoopParams& p, std::int64_t now_ns) noexcept {
  // Safety limits, independent of the controller: never send a value that breaks one.
  for (Eigen::Index d = 0; d < 6; ++d) {
    const bool rot = d >= kRotation;
    if (!std::isfinite(inc[d])) {
      fault(FaultCode::kNotFinite, static_cast<std::size_t>(d));
      return false;
    }
    if (std::abs(inc[d]) > (rot ? p.max_step_deg : p.max_step_mm)) {
      fault(FaultCode::kStepLimit, static_cast<std::size_t>(d));
      return false;
    }
    if (std::abs(cmd_.offset[d] + inc[d]) > (rot ? p.max_offset_deg : p.max_offset_mm)) {
      fault(FaultCode::kOffsetLimit, static_cast<std::size_t>(d));
      return false;
    }
  }
  std::size_t rate_dof = 0;
  if (!within_rate(inc, p, now_ns, rate_dof)) {
    fault(FaultCode::kRateLimit, rate_dof);
    return false;
  }
  recent_.add(inc.cwiseAbs(), now_ns);
  cmd_.offset += inc;
  return true;
}

void ComputeStage::training_step(const ActiveModel& model, const SignalFrame& frame,
                                 std::int64_t now_ns) noexcept {
  if (!has_robot_pose_) {
    fault(FaultCode::kNoRobotPose, 0);
    return;
  }
  const LoopParams& p = model.params;
  const std::uint32_t cycle = cmd_.training_cycles++;
  const std::uint32_t recorded_from = plan_.settle_cycles;
  const std::uint32_t motion_from = recorded_from + plan_.nominal_cycles;
  const auto motion_cycles =
      static_cast<std::uint32_t>(std::ceil(plan_.motion_duration() / plan_.cycle_s));
  const std::uint32_t end = motion_from + motion_cycles + plan_.tail_cycles;
  if (cycle >= end) {
    cmd_.state = LoopState::kIdle;
    ++cmd_.trainings_done;
    return;
  }
  if (cycle >= recorded_from) {
    record_row(frame, now_ns, cycle < motion_from, cmd_.offset - training_base_);
  }
  PoseVector target = training_base_;
  if (cycle >= motion_from) {
    // The robot's clock (one cycle per packet), not ours, times the motion: its speed is then
    // exact whatever our wake-up jitter.
    target += plan_.offset_at(static_cast<double>(cycle - motion_from) * plan_.cycle_s);
  }
  apply(target - cmd_.offset, p, now_ns);
}

void ComputeStage::record_row(const SignalFrame& frame, std::int64_t now_ns, bool nominal,
                              const PoseVector& commanded) noexcept {
  sample_.loop_state = cmd_.state;
  sample_.ipoc = cmd_.ipoc;
  sample_.t_ns = now_ns;
  sample_.nominal = nominal;
  sample_.pose = robot_pose_;
  sample_.commanded = commanded;
  sample_.count = frame.count;
  sample_.values = frame.values;
  sample_.state = frame.state;
  sample_ready_ = true;
}

const CorrectionCommand& ComputeStage::step(const ActiveModel& model, const SignalFrame& frame,
                                            std::int64_t now_ns) noexcept {
  ++cmd_.sequence;
  sample_ready_ = false;
  if (pending_) {
    pending_ = false;
    start(pending_request_, now_ns);
  }

  // Δs over the model's signals; rows of invalid signals and unused rows of J are zero, so the
  // fixed 64 x 6 product is exact.
  SignalVector& ds = cmd_.delta_s;
  ds.setZero();
  cmd_.invalid_mask = 0;
  cmd_.made_ns = now_ns;
  cmd_.signals = model.signals;
  for (std::uint32_t i = 0; i < model.signals; ++i) {
    const std::size_t f = model.frame_index[i];
    cmd_.signal_state[i] = f < frame.count ? frame.state[f] : SignalState::kSourceError;
    if (f >= frame.count || !frame.valid(f)) {
      cmd_.invalid_mask |= std::uint64_t{1} << i;
      continue;
    }
    ds[i] = frame.values[static_cast<Eigen::Index>(f)] - model.s0[i];
  }
  const std::uint8_t previous_variant = cmd_.model_variant;
  bool blind = false;
  Dof blind_dof = Dof::X;
  const ModelJacobian* jacobian =
      model.version != 0 ? select_jacobian(model, blind, blind_dof) : nullptr;
  if (cmd_.model_variant != previous_variant) {
    held_count_ = 0;  // the stop criterion starts over on the new J
    held_sum_.setZero();
  }
  cmd_.delta_r.setZero();
  if (jacobian != nullptr) {
    const Eigen::Matrix<double, static_cast<int>(kMaxDofs), 1> dr = jacobian->transpose() * ds;
    for (std::uint32_t j = 0; j < model.dofs; ++j) {
      cmd_.delta_r[static_cast<Eigen::Index>(model.dof[j])] = dr[j];
    }
  }

  // The control trace: every cycle outside a training (positioning, tracking, holding, idle),
  // whatever this step then decides, with the packet's pose and all the frame's signals, also
  // those the model does not use: an added sensor is learnt from them, a replaced one
  // re-taught.
  if (cmd_.state != LoopState::kTraining && frame.sequence != 0 && has_robot_pose_) {
    record_row(frame, now_ns, false, cmd_.offset);
  }

  // A conveyor encoder is followed in every state, so that tracking starts with its velocity
  // (a part that enters at speed).
  const bool has_encoder = model.params.encoder_slot >= 0;
  if (has_encoder && frame.sequence != 0) {
    encoder_.observe(frame, static_cast<std::uint32_t>(model.params.encoder_slot),
                     model.params.encoder_direction);
  }

  if (moving(cmd_.state) && link_.fault != LinkFault::kNone) {
    fault(FaultCode::kRobotLink, static_cast<std::size_t>(link_.fault));
    return cmd_;
  }
  if (moving(cmd_.state) && !link_.period_ready) {
    return cmd_;  // a session just opened: hold until the robot's packet period is measured
  }
  if (cmd_.state == LoopState::kTraining) {
    training_step(model, frame, now_ns);
    return cmd_;
  }
  if (!moving(cmd_.state) || frame.sequence == 0) {
    return cmd_;  // idle, done, fault; or acquisition has not delivered its first frame yet
  }
  const LoopParams& p = model.params;
  if (now_ns - frame.timestamp_ns > kMaxFrameAgeNs) {
    fault(FaultCode::kSignalInvalid, kStaleFrameDetail);  // acquisition stalled
    return cmd_;
  }
  if (model.version == 0) {
    fault(FaultCode::kNoModel, 0);
    return cmd_;
  }
  if (awaiting_signals_) {
    // A motion that has just begun waits for its signals: after RSI was off (the robot program
    // moved the arm), signals carried in the robot's packets are stale until a few packets
    // have come again. Losing a signal later is a failure; not having it yet is not.
    // A signal seen valid in this motion and invalid now is lost, not late: judged at once,
    // so a loss that leaves a DOF blind faults in the cycle its re-solve is swapped in, not when
    // the wait runs out (issue 12: 48 cycles later at 4 ms).
    const std::uint64_t all =
        model.signals >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << model.signals) - 1;
    seen_valid_ |= all & ~cmd_.invalid_mask;
    const bool lost = (cmd_.invalid_mask & seen_valid_) != 0;
    if (cmd_.invalid_mask != 0 && !lost && seconds(now_ns - started_ns_) <= p.mask_wait_s) {
      return cmd_;
    }
    awaiting_signals_ = false;  // all there, or waited long enough: judge them from now on
  }
  if (blind) {
    fault(FaultCode::kUnobservable, static_cast<std::size_t>(blind_dof));
    return cmd_;
  }
  if (jacobian == nullptr) {
    // Several signals lost at once: hold still while the non-RT side solves for them.
    if (mask_wait_since_ns_ < 0) {
      mask_wait_since_ns_ = now_ns;
    }
    if (seconds(now_ns - mask_wait_since_ns_) > p.mask_wait_s) {
      fault(FaultCode::kSignalInvalid,
            static_cast<std::size_t>(
                model.frame_index[static_cast<std::size_t>(std::countr_zero(cmd_.invalid_mask))]));
    }
    return cmd_;
  }
  mask_wait_since_ns_ = -1;
  if (!cmd_.delta_r.allFinite()) {
    fault(FaultCode::kNotFinite, 0);
    return cmd_;
  }
  PoseVector aimed = cmd_.delta_r;
  if (cmd_.state == LoopState::kPositioning) {
    // The stop criterion judges Δr itself; while the approach still goes to its far point, a
    // deviation that happens to be within tolerance does not end the motion.
    aimed -= approach_.aim(cmd_.delta_r, p);
    cmd_.approaches = approach_.approaches();
    const bool converged_now = converged(model);  // keeps the hold time's window current
    if (!approach_.pending() && converged_now) {
      cmd_.state = LoopState::kDone;
      return cmd_;
    }
    if (seconds(now_ns - started_ns_) > p.timeout_s) {
      fault(FaultCode::kTimeout, 0);
      return cmd_;
    }
  }
  const bool feed_forward = cmd_.state == LoopState::kTracking && feed_forward_;
  const PoseVector* encoder_velocity =
      feed_forward && use_encoder_ && has_encoder ? encoder_.velocity() : nullptr;
  apply(
      controller_.increment(aimed, cmd_.offset, p, feed_forward, encoder_velocity, &link_.applied),
      p, now_ns);
  return cmd_;
}

}  // namespace mpos::rt
