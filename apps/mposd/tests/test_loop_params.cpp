#include <gtest/gtest.h>

#include "active_model_builder.hpp"

namespace mpos::daemon {
namespace {

// A model of X and Y whose training measured 0.2 mm of play on X.
Model xy_model_with_play() {
  Model m;
  m.dofs = {Dof::X, Dof::Y};
  m.align = true;
  TraceAlignment a;
  a.dofs = m.dofs;
  a.backlash = Eigen::Vector2d(0.2, 0.05);
  a.applied = true;
  m.alignment = a;
  return m;
}

TEST(LoopParams, TheApproachActsOnTheModelsDofsAndTakesUpTheMeasuredPlay) {
  config::DaemonConfig cfg;
  cfg.controller.approach = {{Dof::X, 1}, {Dof::Y, -1}, {Dof::Z, 1}};
  cfg.controller.approach_overshoot_mm = 0.3;
  const Model m = xy_model_with_play();
  const rt::LoopParams p = loop_params(cfg, &m);
  EXPECT_EQ(p.approach_side[0], 1);
  EXPECT_EQ(p.approach_side[1], -1);
  // Z is not the model's: a side there would wait for a far point Δr never shows.
  EXPECT_EQ(p.approach_side[2], 0);
  EXPECT_DOUBLE_EQ(p.approach_overshoot[0], 0.4);  // twice the play beats the configured 0.3
  EXPECT_DOUBLE_EQ(p.approach_overshoot[1], 0.3);
  // Without a model (nothing to position with) there is no approach.
  const rt::LoopParams none = loop_params(cfg, nullptr);
  EXPECT_EQ(none.approach_side[0], 0);
}

TEST(LoopParams, AConveyorEncoderIsFoundByItsSignalsSlot) {
  config::DaemonConfig cfg;
  cfg.signals.resize(3);
  cfg.signals[0].name = "s1";
  cfg.signals[1].name = "s2";
  cfg.signals[2].name = "belt";
  cfg.controller.conveyor_encoder.signal = "belt";
  cfg.controller.conveyor_encoder.direction = {0.0, 2.0, 0.0};
  const rt::LoopParams p = loop_params(cfg, nullptr);
  EXPECT_EQ(p.encoder_slot, 2);
  EXPECT_DOUBLE_EQ(p.encoder_direction[1], 2.0);
  EXPECT_EQ(loop_params(config::DaemonConfig{}, nullptr).encoder_slot, -1);
}

}  // namespace
}  // namespace mpos::daemon
