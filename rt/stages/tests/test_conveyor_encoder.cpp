#include "mpos/rt/conveyor_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mpos::rt {
namespace {

constexpr std::int64_t kCycleNs = 12'000'000;

// An encoder in slot 1 reading the conveyor's travel in units of 0.5 mm, measured once a cycle.
SignalFrame reading(double units, std::int64_t at_ns) {
  SignalFrame f;
  f.sequence = 1;
  f.count = 2;
  f.values[1] = units;
  f.sample_ns[1] = at_ns;
  return f;
}

TEST(ConveyorEncoder, TheSlopeOfItsReadingsAlongTheDirectionIsTheVelocity) {
  ConveyorEncoder e;
  const PoseVector* v = nullptr;
  // 100 mm/s: 1.2 mm a cycle, 2.4 units of 0.5 mm; readings rounded to 0.01 units.
  for (int k = 0; k < static_cast<int>(ConveyorEncoder::kWindow); ++k) {
    EXPECT_EQ(v, nullptr) << k;  // not before the window is full
    const double units = std::round(2.4 * k * 100.0) / 100.0;
    e.observe(reading(units, 1'000'000'000 + k * kCycleNs), 1, along(Dof::X, 0.5));
    v = e.velocity();
  }
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR((*v)[0], 100.0, 0.5);
  EXPECT_EQ((*v)[1], 0.0);
}

TEST(ConveyorEncoder, ARepeatedSampleIsNotANewReadingAndALostOneStartsOver) {
  ConveyorEncoder e;
  const PoseVector* v = nullptr;
  std::int64_t t = 0;
  double x = 0.0;
  for (std::size_t k = 0; k < ConveyorEncoder::kWindow; ++k, t += kCycleNs, x += 1.2) {
    e.observe(reading(x, t), 1, along(Dof::X, 1.0));
    v = e.velocity();
    // The same sample again (a compute step without a new reading) changes nothing.
    e.observe(reading(x, t), 1, along(Dof::X, 1.0));
    v = e.velocity();
  }
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR((*v)[0], 100.0, 1e-6);
  SignalFrame lost = reading(x, t);
  lost.state[1] = SignalState::kTimeout;
  e.observe(lost, 1, along(Dof::X, 1.0));
  EXPECT_EQ(e.velocity(), nullptr);
  e.observe(reading(x, t + kCycleNs), 1, along(Dof::X, 1.0));
  EXPECT_EQ(e.velocity(), nullptr);  // refilling
  e.observe(reading(1.0, 0), 5, along(Dof::X, 1.0));
  EXPECT_EQ(e.velocity(), nullptr);  // a slot beyond the frame
}

}  // namespace
}  // namespace mpos::rt
