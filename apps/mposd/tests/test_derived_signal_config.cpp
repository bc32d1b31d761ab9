// source: derived in mposd's config: what is read, and every error naming the signal and key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "config_test_fixture.hpp"
#include "daemon_config.hpp"
#include "derived_signal_config.hpp"

namespace mpos::config {
namespace {

const std::string kHead =
    "robot:\n  input_tags: [AK.A1, AK.A2, AK.A3]\nsignals:\n"
    "  - {name: s1, source: rsi, tag: AK.A1, model: false}\n"
    "  - {name: s2, source: rsi, tag: AK.A2}\n"
    "  - {name: s4, source: rsi, tag: AK.A3, model: false}\n";  // signals on lines 4..6

TEST_F(DaemonConfigTest, ReadsDerivedSignalsAndOrdersThemAfterTheirInputs) {
  // `gap` reads `yaw`, defined after it: it is evaluated after it.
  const DaemonConfig c =
      load(kHead +
           "  - {name: gap, source: derived, op: difference, inputs: [yaw, s2]}\n"
           "  - {name: yaw, source: derived, op: line_angle, inputs: [s1, s4], "
           "positions: [-20, -150], min: -5, max: 5}\n"
           "  - {name: m, source: derived, op: mean, inputs: [s1, s2, s4]}\n");
  ASSERT_EQ(c.signals.size(), 6U);
  EXPECT_FALSE(c.signals[0].model);
  EXPECT_TRUE(c.signals[1].model);
  const SignalConfig& yaw = c.signals[4];
  EXPECT_EQ(yaw.source, SourceKind::kDerived);
  EXPECT_EQ(yaw.derived.op, rt::DerivedOp::kLineAngle);
  EXPECT_EQ(yaw.derived.input_of, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(yaw.derived.positions, (std::vector<double>{-20.0, -150.0}));
  EXPECT_EQ(c.signals[3].derived.input_of, (std::vector<std::size_t>{4, 1}));
  ASSERT_EQ(c.derived_order.size(), 3U);
  EXPECT_EQ(c.derived_order[0], 4U);  // yaw before gap, which reads it
  EXPECT_EQ(c.derived_order[1], 3U);
  EXPECT_EQ(c.derived_order[2], 5U);

  // The RT side takes it as configured: yaw written to slot 4, gap to 3, evaluated in order.
  const rt::DerivedSignals d = make_derived_signals(c);
  EXPECT_EQ(d.mask(), (std::uint64_t{1} << 3) | (std::uint64_t{1} << 4) | (std::uint64_t{1} << 5));
  SignalFrame f;
  f.count = 6;
  f.values.head(3) << 31.0, 40.0, 37.5;  // s1 at −20, s4 at −150: slope (31 − 37.5) / 130
  f.state.fill(SignalState::kValid);
  d.evaluate(f);
  const double yaw_deg = std::atan(-6.5 / 130.0) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(f.values[4], yaw_deg, 1e-12);
  EXPECT_NEAR(f.values[3], yaw_deg - 40.0, 1e-12);
  EXPECT_NEAR(f.values[5], (31.0 + 40.0 + 37.5) / 3.0, 1e-12);
}

TEST_F(DaemonConfigTest, RejectsDerivedSignalsThatCannotBeComputed) {
  const std::string d = "  - {name: yaw, source: derived, ";  // line 7
  expect_error(kHead + d + "inputs: [s1, s4]}\n", 7, "'signals[3].op': missing");
  expect_error(kHead + d + "op: median, inputs: [s1, s4]}\n", 7,
               "expected one of difference, mean, line_offset, line_angle");
  expect_error(kHead + d + "op: mean}\n", 7, "'signals[3].inputs': missing");
  expect_error(kHead + d + "op: mean, inputs: s1}\n", 7, "'signals[3].inputs': expected a list");
  expect_error(kHead + d + "op: mean, inputs: [s1]}\n", 7, "1 inputs; op mean takes 2 to 8");
  expect_error(kHead + d + "op: difference, inputs: [s1, s2, s4]}\n", 7,
               "3 inputs; op difference takes 2");
  expect_error(kHead + d + "op: mean, inputs: [s1, s1]}\n", 7,
               "'signals[3].inputs[1]': 's1' is already inputs[0]");
  expect_error(kHead + d + "op: mean, inputs: [s1, s9]}\n", 7,
               "'signals[3].inputs[1]' of 'yaw': 's9' is not a configured signal");
  expect_error(kHead + d + "op: mean, inputs: [s1, yaw]}\n", 7, "cannot be its own input");
  expect_error(kHead + d + "op: line_angle, inputs: [s1, s4]}\n", 7,
               "'signals[3].positions': missing");
  expect_error(kHead + d + "op: line_angle, inputs: [s1, s4], positions: [-20]}\n", 7,
               "1 positions for 2 inputs");
  expect_error(kHead + d + "op: line_angle, inputs: [s1, s4], positions: [-20, -20]}\n", 7,
               "'signals[3].positions[1]': the same position as positions[0]");
  expect_error(kHead + d + "op: line_offset, inputs: [s1, s4], positions: [-20, far]}\n", 7,
               "'signals[3].positions[1]': expected a finite number");
  expect_error(kHead + d + "op: mean, inputs: [s1, s4], positions: [1, 2]}\n", 7,
               "only for op: line_offset or line_angle");
  expect_error(kHead + d + "op: mean, inputs: [s1, s4], timeout_ms: 50}\n", 7,
               "not for source: derived");
  expect_error(kHead + "  - {name: s5, source: udp, channel: 0, op: mean}\n", 7,
               "'signals[3].op': only for source: derived");
  expect_error(kHead + "  - {name: s5, source: udp, channel: 0, model: maybe}\n", 7,
               "true or false");
}

TEST_F(DaemonConfigTest, RejectsACycleOfDerivedSignalsNamingIt) {
  expect_error(kHead +
                   "  - {name: a, source: derived, op: difference, inputs: [b, s2]}\n"
                   "  - {name: b, source: derived, op: mean, inputs: [s1, c]}\n"
                   "  - {name: c, source: derived, op: mean, inputs: [a, s4]}\n",
               7, "derived signals in a cycle: a → b → c → a");
}

}  // namespace
}  // namespace mpos::config
