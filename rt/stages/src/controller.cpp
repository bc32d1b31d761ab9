#include "mpos/rt/controller.hpp"

#include <algorithm>
#include <cmath>

namespace mpos::rt {

PoseVector limit_speed(const PoseVector& inc, const LoopParams& p) noexcept {
  PoseVector out = inc;
  const double trans = out.head<3>().cwiseAbs().maxCoeff();
  const double trans_cap = p.max_speed_mm_s * p.cycle_s;
  if (trans > trans_cap) {
    out.head<3>() *= trans_cap / trans;
  }
  const double rot = out.tail<3>().cwiseAbs().maxCoeff();
  const double rot_cap = p.max_speed_deg_s * p.cycle_s;
  if (rot > rot_cap) {
    out.tail<3>() *= rot_cap / rot;
  }
  return out;
}

PoseVector controller_increment(const PoseVector& delta_r, const LoopParams& p) noexcept {
  return limit_speed(-p.kp * delta_r, p);
}

void Controller::reset() noexcept {
  head_ = 0;
  filled_ = 0;
  response_.setZero();
  in_flight_.setZero();
  base_.setZero();
  started_ = false;
  target_.reset();
  target_steps_ = 0;
  velocity_.setZero();
  tool_.setZero();
}

void Controller::estimate_velocity(const PoseVector& target, double cycle_s,
                                   std::uint8_t dofs) noexcept {
  target_.push(static_cast<double>(target_steps_++) * cycle_s, target);
  if (!target_.full()) {
    velocity_.setZero();  // too short a history to tell a speed from noise
    return;
  }
  PoseVector slope;
  PoseVector slope_se;
  target_.fit(slope, slope_se);
  // Only along the conveyor, and only a velocity the window tells apart from its own scatter:
  // a part that stands, seen through the play of the robot's gears (the command reversing
  // within it while the tool does not follow), looks like a target moving with the command,
  // and feeding that forward drives the command through the play (seen on the simulated cell:
  // 0.025 mm rms in Y and Z where 0.005 without).
  for (Eigen::Index d = 0; d < velocity_.size(); ++d) {
    const bool conveyor = ((static_cast<unsigned>(dofs) >> static_cast<unsigned>(d)) & 1U) != 0;
    velocity_[d] = conveyor && std::abs(slope[d]) > kSignificance * slope_se[d] ? slope[d] : 0.0;
  }
}

PoseVector Controller::increment(const PoseVector& delta_r, const PoseVector& commanded,
                                 const LoopParams& p, bool feed_forward,
                                 const PoseVector* measured_velocity,
                                 const PoseVector* robot_applied) noexcept {
  if (!started_) {
    // Whatever was commanded before this motion has long acted (or the robot would be moving).
    base_ = commanded;
    started_ = true;
  }
  const PoseVector own = commanded - base_;
  // What went out by the previous answer: normally all that was commanded so far.
  const PoseVector sent = robot_applied != nullptr ? (*robot_applied - base_).eval() : own;
  head_ = (head_ + 1) % history_.size();
  history_[head_] = sent;
  filled_ = std::min(filled_ + 1, history_.size());
  // The command that reaches Δr now left delay_cycles ago; before the history is that deep,
  // nothing of this motion has arrived yet.
  const auto delay = static_cast<std::size_t>(std::clamp(p.delay_cycles, 0, kMaxDelayCycles));
  const PoseVector arriving = delay < filled_
                                  ? history_[(head_ + history_.size() - delay) % history_.size()]
                                  : PoseVector::Zero().eval();
  const double alpha = p.lag_s > 0.0 ? 1.0 - std::exp(-p.cycle_s / p.lag_s) : 1.0;
  response_ += alpha * (arriving - response_);
  // Δr shows the robot where response_ has taken it; what is still in flight (also what has
  // not gone out yet) will move it further by (own − response_).
  in_flight_ = own - response_;
  if (p.controller == ControllerKind::kProportional) {
    return controller_increment(delta_r, p);  // the model above only tells the stop criterion
  }
  const PoseVector predicted = delta_r + in_flight_;
  if (!feed_forward) {
    return limit_speed(-p.gain * predicted, p);
  }
  // The tool follows the modelled response only beyond the play.
  tool_ = tool_.cwiseMax(response_ - p.backlash / 2.0).cwiseMin(response_ + p.backlash / 2.0);
  // The estimate runs on also with a measured velocity: should that stop (an encoder's signal
  // lost), it takes over at once.
  estimate_velocity(tool_ - delta_r, p.cycle_s, p.conveyor_mask);
  if (measured_velocity != nullptr) {
    velocity_ = *measured_velocity;
  }
  // How far the robot's response lags a ramp: the dead time, and (1 − α)/α cycles for the
  // discrete first-order lag (τ − cycle/2 for a lag much longer than a cycle).
  const double ahead = (static_cast<double>(delay) + (1.0 - alpha) / alpha) * p.cycle_s;
  return limit_speed(velocity_ * p.cycle_s - p.gain * (predicted - velocity_ * ahead), p);
}

}  // namespace mpos::rt
