#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mpos/sim/pose_math.hpp"
#include "mpos/sim/simulated_cell.hpp"

namespace mpos::sim {
namespace {

// An arm without mechanics, dead time, lag or repeatability error.
SimulatedCellConfig ideal_cell() {
  SimulatedCellConfig c;
  c.robot.delay_cycles = 0;
  c.robot.lag_s = 0.0;
  c.robot.mechanics.backlash.setZero();
  c.robot.mechanics.jitter_sigma.setZero();
  c.robot.repeatability_mm = 0.0;
  c.robot.repeatability_deg = 0.0;
  return c;
}

SimulatedCellConfig noiseless(SimulatedCellConfig c) {
  for (DistanceSensor& s : c.geometry.sensors) {
    s.noise_sigma = 0.0;
  }
  return c;
}

PoseVector pose(double x, double y, double z, double a, double b, double c) {
  PoseVector p;
  p << x, y, z, a, b, c;
  return p;
}

TEST(PoseMath, AbcRoundTripsThroughTheRotation) {
  for (const PoseVector& p : {pose(1, 2, 3, 0, 0, 0), pose(0, 0, 0, -5.8, 0.15, 0.75),
                              pose(10, -20, 30, 170.0, -60.0, -120.0)}) {
    const PoseVector back = pose_from_transform(pose_transform(p));
    EXPECT_TRUE(back.isApprox(p, 1e-12)) << back.transpose();
  }
}

TEST(SimulatedCell, ReadingsAtTheNominalPoseMatchTheIdealOnesWithinTheNoise) {
  SimulatedCell cell(SimulatedCellConfig{});  // default noise, mechanics and repeatability
  const CellGeometry& g = cell.geometry();
  ASSERT_EQ(cell.sensor_count(), 4U);
  const Eigen::VectorXd ideal = g.ideal_readings(cell.tool_pose());
  // The tool is within the repeatability of the nominal pose, so the ideal readings are too.
  const Eigen::VectorXd at_nominal = g.ideal_readings(g.nominal_tool_pose);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(4);
  const int samples = 2000;
  for (int n = 0; n < samples; ++n) {
    const Eigen::VectorXd s = cell.sensor_readings();
    for (Eigen::Index i = 0; i < 4; ++i) {
      const DistanceSensor& sensor = g.sensors[static_cast<std::size_t>(i)];
      ASSERT_TRUE(std::isfinite(s[i]));
      EXPECT_NEAR(s[i], ideal[i], 6.0 * sensor.noise_sigma + 0.5e-4) << i;
      EXPECT_NEAR(s[i] * 1e4, std::round(s[i] * 1e4), 1e-6) << "rounded to 4 decimals";
      EXPECT_NEAR(s[i], at_nominal[i], 6.0 * sensor.noise_sigma + 0.5);
    }
    sum += s;
  }
  for (Eigen::Index i = 0; i < 4; ++i) {
    const double sigma = g.sensors[static_cast<std::size_t>(i)].noise_sigma;
    EXPECT_NEAR(sum[i] / samples, ideal[i], 5.0 * sigma / std::sqrt(samples) + 1e-4) << i;
  }
}

TEST(SimulatedCell, EachFaultIsApplied) {
  SimulatedCell cell(SimulatedCellConfig{});
  SimulatedCell twin(SimulatedCellConfig{});  // same seed, no faults
  cell.set_sensor_fault(0, SensorFault::kDead);
  cell.set_sensor_fault(2, SensorFault::kNaN);
  const Eigen::VectorXd before = cell.sensor_readings();  // s4 healthy: its last value
  twin.sensor_readings();
  cell.set_sensor_fault(3, SensorFault::kFrozen);
  for (int n = 0; n < 20; ++n) {
    const Eigen::VectorXd s = cell.sensor_readings();
    const Eigen::VectorXd t = twin.sensor_readings();
    EXPECT_EQ(s[0], 0.0);           // a broken analog sensor reads 0
    EXPECT_TRUE(std::isnan(s[2]));  // no value
    EXPECT_EQ(s[3], before[3]);     // stuck at its last value
    EXPECT_EQ(s[1], t[1]) << "a fault elsewhere does not change a healthy sensor's noise";
  }
  EXPECT_EQ(cell.sensor_fault(3), SensorFault::kFrozen);
  cell.set_sensor_fault(3, SensorFault::kNone);
  bool moved = false;
  for (int n = 0; n < 20; ++n) {
    moved = moved || cell.sensor_readings()[3] != before[3];
  }
  EXPECT_TRUE(moved) << "healthy again, the noise shows";
  EXPECT_THROW(cell.set_sensor_fault(4, SensorFault::kDead), std::out_of_range);
  EXPECT_EQ(to_string(SensorFault::kFrozen), "freeze");
}

TEST(SimulatedCell, TrueErrorIsZeroAtTheNominalPose) {
  SimulatedCell cell(ideal_cell());
  EXPECT_LT(cell.true_error().cwiseAbs().maxCoeff(), 1e-9);
  cell.step(PoseVector::Zero(), 0.004);
  EXPECT_LT(cell.true_error().cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SimulatedCell, TrueErrorIsMinusTheOffsetWhenTheRobotHasNotMoved) {
  SimulatedCell cell(noiseless(ideal_cell()));
  const Eigen::VectorXd reference = cell.sensor_readings();
  cell.set_part_offset(pose(0.5, -0.3, 0.2, 0.0, 0.0, 0.0));
  const PoseVector e = cell.true_error();
  EXPECT_NEAR(e[0], -0.5, 1e-9);
  EXPECT_NEAR(e[1], 0.3, 1e-9);
  EXPECT_NEAR(e[2], -0.2, 1e-9);
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(cell.target_pose().isApprox(pose(1000.5, -0.3, 800.2, 0, 0, 0), 1e-12));
  // The sensors see the part move: every distance grows or shrinks.
  const Eigen::VectorXd moved = cell.sensor_readings();
  EXPECT_GT((moved - reference).cwiseAbs().minCoeff(), 0.05);
}

TEST(SimulatedCell, TeachMakesTheLandedPoseTheReference) {
  SimulatedCellConfig c = ideal_cell();
  c.robot.repeatability_mm = 0.15;
  SimulatedCell cell(c);
  cell.home();
  cell.step(PoseVector::Zero(), 0.004);
  const PoseVector landed = cell.true_error();
  ASSERT_GT(landed.head<3>().cwiseAbs().maxCoeff(), 1e-4);  // off the nominal pose
  cell.teach();
  EXPECT_LT(cell.true_error().cwiseAbs().maxCoeff(), 1e-9);
  // A new part: the target moves with it, from the taught pose.
  cell.set_part_offset(pose(1.0, 0.0, 0.0, 0.0, 0.0, 0.0));
  EXPECT_NEAR(cell.true_error()[0], -1.0, 1e-9);
  EXPECT_NEAR(cell.target_pose()[1], cell.tool_pose()[1], 1e-9);
}

TEST(SimulatedCell, ARotatedPartTurnsTheTargetAboutTheNominalTcp) {
  SimulatedCell cell(ideal_cell());
  cell.set_part_offset(pose(0.0, 0.0, 0.0, 0.5, 0.0, 0.0));
  PoseVector e = cell.true_error();
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 1e-9) << "the TCP point is the pivot";
  EXPECT_NEAR(e[3], -0.5, 1e-9);
  EXPECT_NEAR(e[4], 0.0, 1e-9);
  EXPECT_NEAR(e[5], 0.0, 1e-9);

  // Translated and turned: the target is p + R·d (d along Y, 2° about the base X axis).
  cell.set_part_offset(pose(0.0, 1.0, 0.0, 0.0, 0.0, 2.0));
  const PoseVector target = cell.target_pose();
  EXPECT_NEAR(target[0], 1000.0, 1e-12);
  EXPECT_NEAR(target[1], std::cos(deg_to_rad(2.0)), 1e-12);
  EXPECT_NEAR(target[2], 800.0 + std::sin(deg_to_rad(2.0)), 1e-12);
  EXPECT_NEAR(target[5], 2.0, 1e-12);
  // A general small turn: the rotation error is about −offset.
  cell.set_part_offset(pose(0.0, 0.0, 0.0, 0.3, -0.2, 0.1));
  e = cell.true_error();
  EXPECT_NEAR(e[3], -0.3, 2e-3);
  EXPECT_NEAR(e[4], 0.2, 2e-3);
  EXPECT_NEAR(e[5], -0.1, 2e-3);
}

TEST(SimulatedCell, WithTheToolAtItsTargetTheSensorsReadAsAtTheReference) {
  SimulatedCell cell(noiseless(ideal_cell()));
  const Eigen::VectorXd reference = cell.sensor_readings();
  cell.set_part_offset(pose(1.2, -0.8, 0.5, 0.3, -0.2, 0.4));
  const Eigen::VectorXd off = cell.sensor_readings();
  EXPECT_GT((off - reference).cwiseAbs().maxCoeff(), 0.3);
  // The correction that puts the tool on its target (program ABC is 0, so the sum is exact).
  const PoseVector correction = cell.target_pose() - cell.geometry().nominal_tool_pose;
  cell.step(correction, 0.004);
  EXPECT_LT(cell.true_error().cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::VectorXd on_target = cell.sensor_readings();
  for (Eigen::Index i = 0; i < reference.size(); ++i) {
    EXPECT_NEAR(on_target[i], reference[i], 1.01e-4) << i;
  }
}

TEST(SimulatedCell, HomeResetsTheCorrectionAndRedrawsTheRepeatability) {
  SimulatedCellConfig c;
  c.robot.delay_cycles = 0;
  c.robot.lag_s = 0.0;
  SimulatedCell cell(c);
  const PoseVector first_error = cell.plant().repeatability_error();
  PoseVector corr = PoseVector::Zero();
  corr[2] = 1.5;
  cell.step(corr, 0.004);
  EXPECT_NEAR(cell.reported_pose()[2], 801.5, 1e-12);
  cell.home();
  EXPECT_EQ(cell.reported_pose(), cell.geometry().nominal_tool_pose);
  EXPECT_NE(cell.plant().repeatability_error(), first_error);
  EXPECT_LE(cell.true_error().head<3>().cwiseAbs().maxCoeff(), 0.15 + 1e-12);
}

}  // namespace
}  // namespace mpos::sim
