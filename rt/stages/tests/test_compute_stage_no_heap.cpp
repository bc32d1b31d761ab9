// Positioning with a one-side approach runs on the compute thread: no heap calls there.
#include <gtest/gtest.h>

#include "heap_counter.hpp"
#include "mpos/rt/compute_stage.hpp"

namespace mpos::rt {
namespace {

TEST(ComputeStageNoHeap, PositioningWithAOneSideApproachMakesNoHeapCalls) {
  ActiveModel m;
  m.version = 1;
  m.signals = 2;
  m.dofs = 2;
  for (std::uint8_t i = 0; i < 2; ++i) {
    m.frame_index[i] = i;
    m.dof[i] = static_cast<Dof>(i);
    m.jacobian(i, i) = 1.0;
  }
  m.params.approach_side = {1, -1, 0, 0, 0, 0};
  m.params.approach_overshoot.head<2>().setConstant(0.3);
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  SignalFrame f;
  f.sequence = 1;
  f.count = 2;
  std::uint64_t calls = 0;
  std::uint8_t approaches = 0;
  {
    test::HeapCountScope scope;
    std::int64_t t = 0;
    for (int cycle = 0; cycle < 500 && c.last().state != LoopState::kDone; ++cycle) {
      // The tool follows the offset at once; the part lies 1 mm off in X and Y.
      f.values[0] = 1.0 + c.last().offset[0];
      f.values[1] = 1.0 + c.last().offset[1];
      f.timestamp_ns = t;
      RobotInput in;
      in.has_pose = true;
      c.robot_input(in, RobotLinkState{c.last().offset, LinkFault::kNone, true});
      c.step(m, f, t);
      approaches = c.last().approaches;
      t += 12'000'000;
    }
    calls = scope.calls();
  }
  EXPECT_EQ(c.last().state, LoopState::kDone);
  EXPECT_EQ(approaches, 1);  // the approach did run
  EXPECT_EQ(calls, 0U);
}

}  // namespace
}  // namespace mpos::rt
