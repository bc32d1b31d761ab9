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
  target_head_ = 0;
  target_filled_ = 0;
  velocity_.setZero();
  tool_.setZero();
}

void Controller::estimate_velocity(const PoseVector& target, double cycle_s,
                                   std::uint8_t dofs) noexcept {
  target_head_ = (target_head_ + 1) % target_.size();
  target_[target_head_] = target;
  target_filled_ = std::min(target_filled_ + 1, target_.size());
  if (target_filled_ < target_.size()) {
    velocity_.setZero();  // too short a history to tell a speed from noise
    return;
  }
  // Least-squares slope over equally spaced samples: Σ (i − ī)(x_i − x̄) / Σ (i − ī)².
  constexpr auto kN = static_cast<double>(kVelocityWindow);
  const double mean_i = (kN - 1.0) / 2.0;
  PoseVector mean_x = PoseVector::Zero();
  for (const PoseVector& x : target_) {
    mean_x += x;
  }
  mean_x /= kN;
  PoseVector num = PoseVector::Zero();
  double den = 0.0;
  for (std::size_t age = 0; age < target_.size(); ++age) {
    const double i = kN - 1.0 - static_cast<double>(age);  // the newest has the largest i
    const PoseVector& x = target_[(target_head_ + target_.size() - age) % target_.size()];
    num += (i - mean_i) * (x - mean_x);
    den += (i - mean_i) * (i - mean_i);
  }
  const PoseVector slope = num / den;
  // Only along the conveyor, and only a velocity the window tells apart from its own scatter:
  // a part that stands, seen through the play of the robot's gears (the command reversing
  // within it while the tool does not follow), looks like a target moving with the command,
  // and feeding that forward drives the command through the play (seen on the simulated cell:
  // 0.025 mm rms in Y and Z where 0.005 without).
  PoseVector scatter = PoseVector::Zero();
  for (std::size_t age = 0; age < target_.size(); ++age) {
    const double i = kN - 1.0 - static_cast<double>(age);
    const PoseVector& x = target_[(target_head_ + target_.size() - age) % target_.size()];
    scatter += (x - mean_x - slope * (i - mean_i)).cwiseAbs2();
  }
  const PoseVector slope_se = (scatter / ((kN - 2.0) * den)).cwiseSqrt();
  for (Eigen::Index d = 0; d < velocity_.size(); ++d) {
    const bool conveyor = ((static_cast<unsigned>(dofs) >> static_cast<unsigned>(d)) & 1U) != 0;
    velocity_[d] =
        conveyor && std::abs(slope[d]) > kSignificance * slope_se[d] ? slope[d] / cycle_s : 0.0;
  }
}

PoseVector Controller::increment(const PoseVector& delta_r, const PoseVector& commanded,
                                 const LoopParams& p, bool feed_forward) noexcept {
  if (!started_) {
    // Whatever was commanded before this motion has long acted (or the robot would be moving).
    base_ = commanded;
    started_ = true;
  }
  const PoseVector own = commanded - base_;
  head_ = (head_ + 1) % history_.size();
  history_[head_] = own;
  filled_ = std::min(filled_ + 1, history_.size());
  // The command that reaches Δr now left delay_cycles ago; before the history is that deep,
  // nothing of this motion has arrived yet.
  const auto delay = static_cast<std::size_t>(std::clamp(p.delay_cycles, 0, kMaxDelayCycles));
  const PoseVector arriving = delay < filled_
                                  ? history_[(head_ + history_.size() - delay) % history_.size()]
                                  : PoseVector::Zero().eval();
  const double alpha = p.lag_s > 0.0 ? 1.0 - std::exp(-p.cycle_s / p.lag_s) : 1.0;
  response_ += alpha * (arriving - response_);
  // Δr shows the robot where response_ has taken it; what is still in flight will move it
  // further by (own − response_).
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
  estimate_velocity(tool_ - delta_r, p.cycle_s, p.conveyor_mask);
  // How far the robot's response lags a ramp: the dead time, and (1 − α)/α cycles for the
  // discrete first-order lag (τ − cycle/2 for a lag much longer than a cycle).
  const double ahead = (static_cast<double>(delay) + (1.0 - alpha) / alpha) * p.cycle_s;
  return limit_speed(velocity_ * p.cycle_s - p.gain * (predicted - velocity_ * ahead), p);
}

}  // namespace mpos::rt
