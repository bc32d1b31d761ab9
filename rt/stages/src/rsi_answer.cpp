#include "mpos/rt/rsi_answer.hpp"

#include <algorithm>
#include <cmath>

namespace mpos::rt {

bool RsiAnswerer::on_packet(const RobotInput& in, LinkCounters& counters) noexcept {
  counters.packets.fetch_add(1, std::memory_order_relaxed);
  silent_ns_ = 0;
  stale_ = false;
  bool new_session = !connected_;
  if (connected_) {
    // A little behind the newest: one packet overtaken by the next on the way. Far behind: the
    // controller started RSI again.
    constexpr std::uint64_t kReorderCycles = 16;
    if (in.ipoc < last_ipoc_ && ipoc_step_ != 0 &&
        last_ipoc_ - in.ipoc <= kReorderCycles * ipoc_step_) {
      counters.stale.fetch_add(1, std::memory_order_relaxed);
      // Its gap was counted as a loss when the newer packet came; it was late, not lost.
      if (counters.lost.load(std::memory_order_relaxed) > 0) {
        counters.lost.fetch_sub(1, std::memory_order_relaxed);
      }
      stale_ = true;
      return false;
    }
    if (in.ipoc < last_ipoc_) {
      counters.restarts.fetch_add(1, std::memory_order_relaxed);
      new_session = true;
    } else if (in.ipoc > last_ipoc_) {
      const std::uint64_t step = in.ipoc - last_ipoc_;
      if (ipoc_step_ == 0 || step < ipoc_step_) {
        ipoc_step_ = step;
      }
      // Controllers step IPOC by the cycle in ms, simulators by 1: count in learned steps.
      const std::uint64_t missing = (step + ipoc_step_ / 2) / ipoc_step_ - 1;
      counters.lost.fetch_add(missing, std::memory_order_relaxed);
    }
  }
  if (new_session) {
    ++session_;
    connected_ = true;
    ipoc_step_ = 0;
    sent_.setZero();
  }
  last_ipoc_ = in.ipoc;
  return new_session;
}

void RsiAnswerer::answer(const RobotInput& in, const CorrectionCommand& latest,
                         RobotOutput& out) noexcept {
  out.ipoc = in.ipoc;
  // A command of an older link session is stale: hold what was sent. So is a stale packet's
  // answer: the controller has moved on, and what it carries might never be applied.
  PoseVector target = latest.session == session_ && !stale_ ? latest.offset : sent_;
  PoseVector next = sent_;
  for (Eigen::Index d = 0; d < 6; ++d) {
    if ((p_.dof_mask & (1U << static_cast<unsigned>(d))) == 0 || !std::isfinite(target[d])) {
      continue;
    }
    // Pace a backlog (two commands between packets) instead of sending a double step.
    const double cap = d >= 3 ? p_.max_step_deg : p_.max_step_mm;
    const double step = std::clamp(target[d] - sent_[d], -cap, cap);
    next[d] = sent_[d] + std::round(step / p_.resolution) * p_.resolution;
  }
  out.correction = p_.relative ? (next - sent_).eval() : next;
  sent_ = next;

  const auto set = [&out](int index, double value) {
    if (index >= 0) {
      out.outputs[static_cast<std::size_t>(index)] = value;
    }
  };
  set(p_.status_output, static_cast<double>(latest.state));
  set(p_.done_output, latest.state == LoopState::kDone ? 1.0 : 0.0);
  set(p_.fault_output, latest.state == LoopState::kFault ? 1.0 : 0.0);
}

bool RsiAnswerer::on_silence(std::int64_t waited_ns, LinkCounters& counters) noexcept {
  if (!connected_) {
    return false;
  }
  silent_ns_ += waited_ns;
  if (silent_ns_ < static_cast<std::int64_t>(p_.silence_cycles) * p_.cycle_ns) {
    return false;
  }
  connected_ = false;
  counters.silences.fetch_add(1, std::memory_order_relaxed);
  return true;
}

}  // namespace mpos::rt
