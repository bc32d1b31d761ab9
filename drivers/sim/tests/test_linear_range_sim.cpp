// The linear-range detection and the solve on the linear part (training/linear_range.hpp) on
// traces of the simulated cells, with their noise, backlash and delay.

#include <gtest/gtest.h>

#include "mpos/sim/trace_simulator.hpp"
#include "mpos/training/linear_range.hpp"
#include "mpos/training/solver.hpp"

namespace mpos::sim {
namespace {

Trace xyz_trace(const CellGeometry& cell) {
  TraceSimConfig c;
  c.ranges = {{Dof::X, 5.0, 0.0}, {Dof::Y, 5.0, 0.0}, {Dof::Z, 5.0, 0.0}};
  return simulate_training_trace(cell, c);
}

// ∂s/∂r at the nominal pose from the noise-free geometry (n x 3), by central differences.
Eigen::MatrixXd true_sensitivity(const CellGeometry& cell) {
  Eigen::MatrixXd s(static_cast<Eigen::Index>(cell.sensors.size()), 3);
  for (Eigen::Index j = 0; j < 3; ++j) {
    PoseVector plus = cell.nominal_tool_pose;
    PoseVector minus = cell.nominal_tool_pose;
    plus[j] += 0.01;
    minus[j] -= 0.01;
    s.col(j) = (cell.ideal_readings(plus) - cell.ideal_readings(minus)) / 0.02;
  }
  return s;
}

// How far Δr = Jᵀ·Δs is from the truth for small moves about the nominal pose: Jᵀ·S should be
// the identity.
double gain_error(const Solution& s, const CellGeometry& cell) {
  return (s.jacobian.transpose() * true_sensitivity(cell) - Eigen::Matrix3d::Identity())
      .cwiseAbs()
      .maxCoeff();
}

std::vector<std::string> cut_ones(const std::vector<LinearRange>& ranges) {
  std::vector<std::string> out;
  for (const LinearRange& r : ranges) {
    if (r.cut()) {
      out.push_back(r.signal + " " + std::string(dof_name(r.dof)));
    }
  }
  return out;
}

TEST(LinearRangeSim, ThePaperCellIsLinearEverywhere) {
  const std::vector<LinearRange> ranges =
      detect_linear_ranges(xyz_trace(CellGeometry::paper_fig4()));
  ASSERT_EQ(ranges.size(), 12U);
  EXPECT_TRUE(cut_ones(ranges).empty()) << cut_ones(ranges).front();
  for (const LinearRange& r : ranges) {
    EXPECT_TRUE(r.determined);
    EXPECT_NEAR(r.low, -5.0, 0.05);
    EXPECT_NEAR(r.high, 5.0, 0.05);
  }
}

TEST(LinearRangeSim, FindsWhereTheSaturatingSensorBends) {
  // s3 bends from X = +2.5 mm; the test finds it once the bend exceeds twice the residual of
  // noise and hysteresis (about 0.16 mm here): within a mm of the knee.
  const CellGeometry cell = CellGeometry::saturating_sensor();
  const std::vector<LinearRange> ranges = detect_linear_ranges(xyz_trace(cell));
  ASSERT_EQ(cut_ones(ranges), std::vector<std::string>{"s3 X"});
  const LinearRange& s3x = ranges[2];
  EXPECT_TRUE(s3x.high_cut);
  EXPECT_GT(s3x.high, 2.5);
  EXPECT_LT(s3x.high, 3.5);
  // Its value there is the sensor's reading at that X, nearly: it has barely bent yet.
  PoseVector at = cell.nominal_tool_pose;
  at[0] += s3x.high;
  EXPECT_NEAR(s3x.signal_high, cell.ideal_readings(at)[2], 0.25);
}

TEST(LinearRangeSim, FindsWhereTheBeamRunsOffTheEdge) {
  const std::vector<LinearRange> ranges =
      detect_linear_ranges(xyz_trace(CellGeometry::edge_sensor()));
  ASSERT_EQ(cut_ones(ranges), std::vector<std::string>{"s1 X"});
  EXPECT_NEAR(ranges[0].high, 2.5, 0.25);
}

TEST(LinearRangeSim, TheLinearPartGivesTheBetterJacobian) {
  SolveOptions all;
  all.linear_range_only = false;
  {
    const CellGeometry cell = CellGeometry::saturating_sensor();
    const Trace t = xyz_trace(cell);
    const Solution with = solve(t);
    const Solution without = solve(t, all);
    EXPECT_LT(gain_error(with, cell), 0.25 * gain_error(without, cell))
        << gain_error(with, cell) << " vs " << gain_error(without, cell);
    EXPECT_GT(with.r2[0], without.r2[0]);
    EXPECT_GT(with.r2_total, without.r2_total);
    // As good as the linear cell's own solve, whose trace has the same noise.
    const Solution linear = solve(xyz_trace(CellGeometry::paper_fig4()));
    EXPECT_LT(gain_error(with, cell), 2.0 * gain_error(linear, cell) + 1e-3);
  }
  {
    // s1 off the edge: with s4 the solve can lean on s4 for Y and hardly suffers; without it,
    // s1's kink pulls J far off unless the samples beyond it are left out.
    const CellGeometry cell = CellGeometry::edge_sensor();
    const Trace t = xyz_trace(cell);
    SolveOptions without_s4;
    without_s4.signal_columns = {0, 1, 2};
    SolveOptions all_without_s4 = without_s4;
    all_without_s4.linear_range_only = false;
    const auto s_only = [&](const Eigen::MatrixXd& j) {
      return (j.transpose() * true_sensitivity(cell).topRows(3) - Eigen::Matrix3d::Identity())
          .cwiseAbs()
          .maxCoeff();
    };
    const Solution with = solve(t, without_s4);
    const Solution without = solve(t, all_without_s4);
    EXPECT_LT(s_only(with.jacobian), 0.1 * s_only(without.jacobian))
        << s_only(with.jacobian) << " vs " << s_only(without.jacobian);
    EXPECT_GT(with.r2_total, without.r2_total);
    EXPECT_GT(with.r2.minCoeff(), 0.99);
  }
}

}  // namespace
}  // namespace mpos::sim
