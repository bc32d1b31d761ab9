#pragma once
// The training motion of paper 4.2 as a fixed-size plan: from the nominal pose, each DOF in turn
// goes 0 → −range → +range → 0 at constant speed while the others stay still. The compute thread
// evaluates it every cycle (noexcept, no heap); training::TrainingProfile builds on the same
// shape, so the daemon, the trace generator and the simulator all move alike.

#include <array>
#include <cstdint>

#include "mpos/hal/dof.hpp"
#include "mpos/hal/pose.hpp"

namespace mpos {

// The unit triangle 0 → −1 → +1 → 0 over phase u ∈ [0, 1]: a quarter of the path each to −1 and
// back to 0, half from −1 to +1, so the speed is constant.
inline double sweep_shape(double u) noexcept {
  if (u < 0.25) {
    return -4.0 * u;
  }
  if (u < 0.75) {
    return -1.0 + 4.0 * (u - 0.25);
  }
  return 1.0 - 4.0 * (u - 0.75);
}

struct TrainingSweep {
  Dof dof = Dof::X;
  double range = 0.0;       // mm or deg
  double duration_s = 0.0;  // the whole 0 → −range → +range → 0
};

struct TrainingPlan {
  std::uint32_t sweeps = 0;
  std::array<TrainingSweep, kMaxDofs> sweep{};
  std::uint32_t settle_cycles = 25;   // at rest before anything is recorded
  std::uint32_t nominal_cycles = 50;  // at rest, recorded: r0 and s0 are their averages
  std::uint32_t tail_cycles = 25;     // at rest after the last sweep, recorded
  double cycle_s = 0.012;             // the robot's cycle: one step of the motion per packet

  double motion_duration() const noexcept {
    double total = 0.0;
    for (std::uint32_t i = 0; i < sweeps; ++i) {
      total += sweep[i].duration_s;
    }
    return total;
  }

  // The commanded offset from the nominal pose `t` seconds into the motion; zero outside it.
  PoseVector offset_at(double t) const noexcept {
    PoseVector offset = PoseVector::Zero();
    double start = 0.0;
    for (std::uint32_t i = 0; i < sweeps; ++i) {
      const TrainingSweep& s = sweep[i];
      if (t >= start && t < start + s.duration_s) {
        offset[static_cast<Eigen::Index>(s.dof)] =
            s.range * sweep_shape((t - start) / s.duration_s);
        break;
      }
      start += s.duration_s;
    }
    return offset;
  }
};

}  // namespace mpos
