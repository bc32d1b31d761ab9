#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpos/rt/derived_signals.hpp"

namespace mpos::rt {
namespace {

// A frame of `count` valid signals with the given values, each sampled at 1000 + its slot ns.
SignalFrame frame_of(std::initializer_list<double> values, std::uint32_t count = 8) {
  SignalFrame f;
  f.count = count;
  f.state.fill(SignalState::kNoData);
  Eigen::Index i = 0;
  for (const double v : values) {
    f.values[i] = v;
    f.state[static_cast<std::size_t>(i)] = SignalState::kValid;
    f.sample_ns[static_cast<std::size_t>(i)] = 1000 + i;
    ++i;
  }
  return f;
}

DerivedSignal derived(DerivedOp op, std::uint32_t slot, std::initializer_list<std::uint32_t> in,
                      std::initializer_list<double> positions = {}) {
  DerivedSignal s;
  s.op = op;
  s.slot = slot;
  for (const std::uint32_t i : in) {
    s.input[s.inputs++] = i;
  }
  std::size_t k = 0;
  for (const double p : positions) {
    s.position[k++] = p;
  }
  return s;
}

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

TEST(DerivedSignals, DifferenceIsFirstMinusSecond) {
  DerivedSignals d;
  d.add(derived(DerivedOp::kDifference, 5, {2, 0}));
  SignalFrame f = frame_of({40.25, 1.0, 47.5});
  d.evaluate(f);
  EXPECT_TRUE(f.valid(5));
  EXPECT_DOUBLE_EQ(f.values[5], 47.5 - 40.25);
  EXPECT_EQ(f.sample_ns[5], 1000);  // the older input's time
  EXPECT_EQ(d.mask(), std::uint64_t{1} << 5);
}

TEST(DerivedSignals, MeanOfThree) {
  DerivedSignals d;
  d.add(derived(DerivedOp::kMean, 4, {0, 1, 3}));
  SignalFrame f = frame_of({10.0, 13.0, 99.0, 19.0});
  d.evaluate(f);
  EXPECT_TRUE(f.valid(4));
  EXPECT_NEAR(f.values[4], 14.0, 1e-12);
}

TEST(DerivedSignals, LineThroughTwoPointsIsExact) {
  // value = 30 − 0.05·position: the offset at position 0 is 30, the angle atan(−0.05).
  DerivedSignals d;
  d.add(derived(DerivedOp::kLineOffset, 2, {0, 1}, {-20.0, -150.0}));
  d.add(derived(DerivedOp::kLineAngle, 3, {0, 1}, {-20.0, -150.0}));
  SignalFrame f = frame_of({30.0 + 0.05 * 20.0, 30.0 + 0.05 * 150.0});
  d.evaluate(f);
  EXPECT_NEAR(f.values[2], 30.0, 1e-12);
  EXPECT_NEAR(f.values[3], degrees(std::atan(-0.05)), 1e-12);
}

TEST(DerivedSignals, LineThroughFourPointsIsTheLeastSquaresFit) {
  const Eigen::Vector4d x(-100.0, -10.0, 35.0, 120.0);
  const Eigen::Vector4d y(51.3, 52.9, 52.2, 56.4);  // not on one line
  // The same fit by Eigen's QR of [1 x]: the reference, computed another way.
  Eigen::Matrix<double, 4, 2> a;
  a.col(0).setOnes();
  a.col(1) = x;
  const Eigen::Vector2d fit = a.colPivHouseholderQr().solve(y);
  DerivedSignals d;
  d.add(derived(DerivedOp::kLineOffset, 4, {0, 1, 2, 3}, {x[0], x[1], x[2], x[3]}));
  d.add(derived(DerivedOp::kLineAngle, 5, {0, 1, 2, 3}, {x[0], x[1], x[2], x[3]}));
  SignalFrame f = frame_of({y[0], y[1], y[2], y[3]});
  d.evaluate(f);
  EXPECT_NEAR(f.values[4], fit[0], 1e-9);
  EXPECT_NEAR(f.values[5], degrees(std::atan(fit[1])), 1e-9);
}

TEST(DerivedSignals, AnInvalidInputMakesItInvalidWithThatInputsState) {
  DerivedSignals d;
  d.add(derived(DerivedOp::kMean, 3, {0, 1, 2}));
  SignalFrame f = frame_of({1.0, 2.0, 3.0});
  f.state[1] = SignalState::kTimeout;
  d.evaluate(f);
  EXPECT_EQ(f.state[3], SignalState::kTimeout);
  EXPECT_TRUE(std::isnan(f.values[3]));
  // Back when the input is.
  f.state[1] = SignalState::kValid;
  d.evaluate(f);
  EXPECT_TRUE(f.valid(3));
  EXPECT_NEAR(f.values[3], 2.0, 1e-12);
}

TEST(DerivedSignals, ValidityPropagatesThroughADerivedInput) {
  DerivedSignals d;
  d.add(derived(DerivedOp::kDifference, 3, {0, 1}));
  d.add(derived(DerivedOp::kDifference, 4, {3, 2}));  // (s0 − s1) − s2
  SignalFrame f = frame_of({10.0, 4.0, 1.5});
  d.evaluate(f);
  EXPECT_TRUE(f.valid(4));
  EXPECT_DOUBLE_EQ(f.values[4], 4.5);
  f.state[0] = SignalState::kOutOfRange;
  d.evaluate(f);
  EXPECT_EQ(f.state[3], SignalState::kOutOfRange);
  EXPECT_EQ(f.state[4], SignalState::kOutOfRange);
}

TEST(DerivedSignals, ItsOwnRangeAndNonFiniteValuesAreJudged) {
  DerivedSignal s = derived(DerivedOp::kDifference, 2, {0, 1});
  s.min = -1.0;
  s.max = 1.0;
  DerivedSignals d;
  d.add(s);
  SignalFrame f = frame_of({5.0, 3.0});
  d.evaluate(f);
  EXPECT_EQ(f.state[2], SignalState::kOutOfRange);
  f = frame_of({5.0, 4.5});
  d.evaluate(f);
  EXPECT_TRUE(f.valid(2));
  f = frame_of({1e308, -1e308});
  d.evaluate(f);
  EXPECT_EQ(f.state[2], SignalState::kNotFinite);
}

TEST(DerivedSignals, AnInputBeyondTheFramesCountIsNeverValid) {
  DerivedSignals d;
  d.add(derived(DerivedOp::kDifference, 1, {0, 6}));
  SignalFrame f = frame_of({5.0}, 2);
  d.evaluate(f);
  EXPECT_EQ(f.state[1], SignalState::kSourceError);
}

TEST(DerivedSignals, RefusesWhatCannotBeEvaluated) {
  DerivedSignals d;
  EXPECT_THROW(d.add(derived(DerivedOp::kDifference, 3, {0, 1, 2})), std::invalid_argument);
  EXPECT_THROW(d.add(derived(DerivedOp::kMean, 3, {0})), std::invalid_argument);
  EXPECT_THROW(d.add(derived(DerivedOp::kLineAngle, 3, {0, 1}, {5.0, 5.0})), std::invalid_argument);
  EXPECT_THROW(d.add(derived(DerivedOp::kMean, 3, {0, 3})), std::invalid_argument);  // itself
  EXPECT_THROW(d.add(derived(DerivedOp::kMean, 64, {0, 1})), std::invalid_argument);
  d.add(derived(DerivedOp::kMean, 3, {0, 4}));
  EXPECT_THROW(d.add(derived(DerivedOp::kMean, 3, {0, 1})), std::invalid_argument);  // twice
  // Slot 4 is read by the signal in slot 3, evaluated first: it would read last cycle's value.
  EXPECT_THROW(d.add(derived(DerivedOp::kMean, 4, {0, 1})), std::invalid_argument);
  EXPECT_EQ(d.size(), 1U);
}

}  // namespace
}  // namespace mpos::rt
