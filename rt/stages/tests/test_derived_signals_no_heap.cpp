// The derived signals are evaluated on the compute thread every cycle: no heap calls there.
#include <gtest/gtest.h>

#include <cstdlib>

#include "heap_counter.hpp"
#include "mpos/rt/derived_signals.hpp"

namespace mpos::rt {
namespace {

TEST(DerivedSignalsNoHeap, EvaluationMakesNoHeapCalls) {
  DerivedSignals d;
  const DerivedOp ops[] = {DerivedOp::kDifference, DerivedOp::kMean, DerivedOp::kLineOffset,
                           DerivedOp::kLineAngle};
  std::uint32_t slot = 4;
  for (const DerivedOp op : ops) {
    DerivedSignal s;
    s.op = op;
    s.slot = slot++;
    s.inputs = 2;
    s.input = {0, 3};
    s.position = {-20.0, -150.0};
    d.add(s);
  }
  SignalFrame frame;
  frame.count = 8;
  for (std::size_t i = 0; i < 4; ++i) {
    frame.values[static_cast<Eigen::Index>(i)] = 40.0 + static_cast<double>(i);
  }
  std::uint64_t calls = 0;
  {
    test::HeapCountScope scope;
    for (int cycle = 0; cycle < 1000; ++cycle) {
      frame.state[3] = cycle % 7 == 0 ? SignalState::kTimeout : SignalState::kValid;
      d.evaluate(frame);
    }
    calls = scope.calls();
  }
  EXPECT_EQ(calls, 0U);
  EXPECT_TRUE(frame.valid(7));  // it did evaluate: the last cycle's inputs were valid
  // The counter works in this binary: a heap call inside a scope is seen.
  test::HeapCountScope probe;
  void* volatile p = std::malloc(64);  // volatile: the compiler may not elide the pair
  std::free(p);
  EXPECT_GT(probe.calls(), 0U);
}

}  // namespace
}  // namespace mpos::rt
