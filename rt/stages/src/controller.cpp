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
}

PoseVector Controller::increment(const PoseVector& delta_r, const PoseVector& commanded,
                                 const LoopParams& p) noexcept {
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
  return limit_speed(-p.gain * predicted, p);
}

}  // namespace mpos::rt
