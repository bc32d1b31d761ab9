#pragma once
// A test robot for the controller tests: it answers a correction `delay` cycles late and
// through a first-order lag, and its tool follows beyond a gear play. Δr is where the tool is
// plus the part's error.

#include <cmath>
#include <deque>

#include "mpos/hal/pose.hpp"

namespace mpos::rt {

struct DelayedRobot {
  int delay;
  double lag_s;
  double cycle_s;
  std::deque<PoseVector> in_flight;
  PoseVector position = PoseVector::Zero();
  PoseVector play = PoseVector::Zero();  // gear backlash, full width: the tool follows beyond it
  PoseVector tool = PoseVector::Zero();

  PoseVector measure(const PoseVector& error) const { return error + tool; }
  void command(const PoseVector& offset) {
    in_flight.push_back(offset);
    const PoseVector arriving =
        static_cast<int>(in_flight.size()) > delay ? in_flight.front() : PoseVector::Zero().eval();
    if (static_cast<int>(in_flight.size()) > delay) {
      in_flight.pop_front();
    }
    position += (1.0 - std::exp(-cycle_s / lag_s)) * (arriving - position);
    tool = tool.cwiseMax(position - play / 2.0).cwiseMin(position + play / 2.0);
  }
  // Where a process force pushing the tool along `push` (per DOF −1, 0 or +1) moves it to:
  // across the play to the flank that force presses it against.
  PoseVector loaded(const PoseVector& push) const {
    return tool + (position + push.cwiseProduct(play) / 2.0 - tool).cwiseProduct(push.cwiseAbs());
  }
};

}  // namespace mpos::rt
