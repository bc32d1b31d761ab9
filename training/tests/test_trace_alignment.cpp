// Delay and backlash estimated from simulated training traces (drivers/sim) whose true values
// are known, and the solve on the corrected trace.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mpos/sim/trace_simulator.hpp"
#include "mpos/training/solve_variants.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace_alignment.hpp"

namespace mpos {
namespace {

// What the estimates must come back within: a tenth of a 12 ms cycle and 10 µm of play. The
// simulated traces' lag from a delay is v·delay = 1.8 µm per ms at their 1.8 mm/s.
constexpr double kDelayTolerance = 0.0012;
constexpr double kBacklashTolerance = 0.010;

sim::TraceSimConfig xyz(double delay, double backlash, std::uint64_t seed = 1) {
  sim::TraceSimConfig c;
  c.ranges = {{Dof::X, 5.0, 0.0}, {Dof::Y, 5.0, 0.0}, {Dof::Z, 5.0, 0.0}};
  c.sensor_delay = delay;
  c.mechanics.backlash.head<3>().setConstant(backlash);
  c.seed = seed;
  return c;
}

Trace simulated(const sim::TraceSimConfig& c) {
  return sim::simulate_training_trace(sim::CellGeometry::paper_fig4(), c);
}

SolveOptions plain() {
  SolveOptions o;
  o.align = false;
  return o;
}

struct Case {
  double delay;
  double backlash;
};

class KnownDelayAndBacklash : public ::testing::TestWithParam<Case> {};

TEST_P(KnownDelayAndBacklash, AreEstimatedWithinTolerance) {
  const Case c = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TraceAlignment a = estimate_alignment(simulated(xyz(c.delay, c.backlash, seed)));
    EXPECT_NEAR(a.delay_s, c.delay, kDelayTolerance) << "seed " << seed;
    EXPECT_NEAR(a.delay_cycles, c.delay / 0.012, kDelayTolerance / 0.012) << "seed " << seed;
    EXPECT_NEAR(a.cycle_s, 0.012, 1e-12);
    ASSERT_EQ(a.backlash.size(), 3);
    for (Eigen::Index j = 0; j < 3; ++j) {
      EXPECT_NEAR(a.backlash[j], c.backlash, kBacklashTolerance) << "seed " << seed << " DOF " << j;
    }
    EXPECT_TRUE(a.applied) << a.reason;
    EXPECT_LT(a.mean_square_after, a.mean_square_before);
  }
}

INSTANTIATE_TEST_SUITE_P(Traces, KnownDelayAndBacklash,
                         ::testing::Values(Case{0.0, 0.15}, Case{0.006, 0.15}, Case{0.012, 0.3},
                                           Case{0.006, 0.0}, Case{0.012, 0.0}, Case{0.024, 0.15}));

TEST(TraceAlignment, EstimatesEachDofsOwnBacklash) {
  sim::TraceSimConfig c = xyz(0.006, 0.0);
  c.mechanics.backlash.head<3>() << 0.1, 0.3, 0.0;
  const TraceAlignment a = estimate_alignment(simulated(c));
  EXPECT_NEAR(a.delay_s, 0.006, kDelayTolerance);
  EXPECT_NEAR(a.backlash[0], 0.1, kBacklashTolerance);
  EXPECT_NEAR(a.backlash[1], 0.3, kBacklashTolerance);
  EXPECT_NEAR(a.backlash[2], 0.0, kBacklashTolerance);
}

TEST(TraceAlignment, ARotationsBacklashIsInDegrees) {
  sim::TraceSimConfig c = xyz(0.006, 0.15);
  c.ranges.push_back({Dof::C, 0.5, 0.0});
  c.samples = 3666;
  c.mechanics.backlash[5] = 0.05;
  const TraceAlignment a = estimate_alignment(simulated(c));
  ASSERT_EQ(a.dofs.size(), 4U);
  EXPECT_EQ(a.dofs[3], Dof::C);
  EXPECT_NEAR(a.backlash[3], 0.05, 0.005);
  EXPECT_NEAR(a.delay_s, 0.006, kDelayTolerance);
}

TEST(TraceAlignment, TheSolveFitsBetterOnTheCorrectedTrace) {
  const Trace t = simulated(xyz(0.006, 0.15));
  const Solution before = solve(t, plain());
  const Solution after = solve(t);
  ASSERT_TRUE(after.alignment && after.alignment->applied);
  EXPECT_FALSE(before.alignment);
  EXPECT_GT(after.r2_total, before.r2_total);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_GT(after.r2[j], before.r2[j]) << j;
  }
  for (std::size_t i = 0; i < after.signal_figures.size(); ++i) {
    const SignalFigures& f = after.signal_figures[i];
    EXPECT_LT(f.fit_residual_rms, 0.5 * before.signal_figures[i].fit_residual_rms) << f.name;
    // Down to the sensor's own noise: the model is what the simulator does.
    EXPECT_LT(f.fit_residual_rms, 1.2 * f.noise_rms) << f.name;
  }
}

TEST(TraceAlignment, ATraceWithoutDelayOrBacklashIsLeftAsItIs) {
  sim::TraceSimConfig c = xyz(0.0, 0.0);
  c.mechanics.jitter_sigma.setZero();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    c.seed = seed;
    const Trace t = simulated(c);
    const TraceAlignment a = estimate_alignment(t);
    EXPECT_FALSE(a.applied) << "seed " << seed << ": delay " << a.delay_s;
    EXPECT_FALSE(a.reason.empty());
    EXPECT_NEAR(a.delay_s, 0.0, kDelayTolerance);
    EXPECT_LT(a.backlash.maxCoeff(), 0.002);
    const Solution aligned = solve(t);
    EXPECT_EQ(aligned.jacobian, solve(t, plain()).jacobian);  // not applied: the very same solve
  }
}

TEST(TraceAlignment, ANoiseFreeLinearTraceIsExactAlready) {
  Trace t = simulated(xyz(0.0, 0.0));
  Eigen::MatrixXd g(3, 4);
  g << 0.1, 0.0, 1.0, 0.1, 1.0, 0.0, -0.1, 0.7, 0.0, 1.0, 0.0, 0.0;
  t.s = (t.r.rowwise() - t.nominal_r.transpose()) * g;
  t.s.rowwise() += t.nominal_s.transpose();
  const TraceAlignment a = estimate_alignment(t);
  EXPECT_FALSE(a.applied);
  EXPECT_EQ(a.reason, "the plain forward fit is exact already");
}

TEST(TraceAlignment, InvalidSamplesAndUnevenTimesAreHandled) {
  const Trace full = simulated(xyz(0.012, 0.3));
  // Every seventh row missing (uneven times) and a run of invalid s1 samples.
  Trace t = full;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < full.t.size(); ++i) {
    if (i % 7 != 3) {
      keep.push_back(i);
    }
  }
  t.t = full.t(keep);
  t.r = full.r(keep, Eigen::all);
  t.s = full.s(keep, Eigen::all);
  t.s.col(0).segment(400, 150).setConstant(std::numeric_limits<double>::quiet_NaN());
  const TraceAlignment a = estimate_alignment(t);
  EXPECT_NEAR(a.cycle_s, 0.012, 1e-12);  // the median interval
  EXPECT_NEAR(a.delay_s, 0.012, kDelayTolerance);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_NEAR(a.backlash[j], 0.3, kBacklashTolerance) << j;
  }
  const Solution s = solve(t);
  EXPECT_EQ(s.signal_figures[0].invalid_samples, 150U);
  EXPECT_GT(s.r2.minCoeff(), solve(t, plain()).r2.maxCoeff());
}

TEST(TraceAlignment, AlignedRowsPairSensorsWithThePoseAtTheirSamplingTime) {
  const Trace t = simulated(xyz(0.0, 0.0));
  TraceAlignment a;
  a.dofs = t.dofs;
  a.backlash = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(align_trace(t, a).r, t.r);  // nothing to correct: the trace as it is

  a.delay_s = 0.018;  // one and a half cycles
  const Trace shifted = align_trace(t, a);
  ASSERT_EQ(shifted.samples(), t.samples());
  EXPECT_EQ(shifted.t, t.t);
  EXPECT_EQ(shifted.s, t.s);
  EXPECT_EQ(shifted.r.row(0), t.r.row(0));  // before the first sample its pose holds
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_NEAR(shifted.r(2, j), 0.5 * (t.r(0, j) + t.r(1, j)), 1e-9);
    EXPECT_NEAR(shifted.r(100, j), 0.5 * (t.r(98, j) + t.r(99, j)), 1e-9);
  }

  a.delay_s = 0.0;
  a.backlash << 0.2, 0.0, 0.0;
  const Trace corrected = align_trace(t, a);
  // X moves first to −range: the tool is b/2 behind, on the + side, until X turns.
  EXPECT_NEAR(corrected.r(100, 0), t.r(100, 0) + 0.1, 1e-12);
  EXPECT_EQ(corrected.r.col(1), t.r.col(1));
}

TEST(TraceAlignment, DropModelVariantsUseTheFullSolvesAlignment) {
  const Trace t = simulated(xyz(0.006, 0.15));
  const Solution full = solve(t);
  ASSERT_TRUE(full.alignment);
  // Estimated again from s2..s4 alone it would differ a little; the variant must not.
  SolveOptions rest;
  rest.signal_columns = {1, 2, 3};
  const TraceAlignment own = *solve(t, rest).alignment;
  EXPECT_NE(own.delay_s, full.alignment->delay_s);
  rest.alignment = full.alignment;
  const Solution expected = solve(t, rest);
  const ModelVariantSolution v = solve_variant(t, t.signals, t.dofs, {"s1"}, SolveOptions{});
  ASSERT_TRUE(v.observable) << v.reason;
  EXPECT_EQ(v.jacobian.bottomRows(3), expected.jacobian);
}

TEST(TraceAlignment, RejectsBadInput) {
  const Trace good = simulated(xyz(0.006, 0.15));
  Trace t = good;
  t.t[10] = t.t[9];
  EXPECT_THROW(estimate_alignment(t), std::invalid_argument);
  EXPECT_THROW(solve(t), std::invalid_argument);
  EXPECT_NO_THROW(solve(t, plain()));  // the plain solve does not need the times
  try {
    estimate_alignment(t);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 11"), std::string::npos) << e.what();
  }
  t = good;
  t.t[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(estimate_alignment(t), std::invalid_argument);
  t = good;
  t.r(7, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(estimate_alignment(t), std::invalid_argument);
  t = good;
  t.s.conservativeResize(t.s.rows() - 1, Eigen::NoChange);
  EXPECT_THROW(estimate_alignment(t), std::invalid_argument);
  EXPECT_THROW(estimate_alignment(good, {4}), std::invalid_argument);
  EXPECT_THROW(estimate_alignment(good, {1, 1}), std::invalid_argument);
  TraceAlignmentOptions o;
  o.max_delay_cycles = -1.0;
  EXPECT_THROW(estimate_alignment(good, {}, o), std::invalid_argument);
  o = {};
  o.backlash_rounds = 0;
  EXPECT_THROW(estimate_alignment(good, {}, o), std::invalid_argument);

  TraceAlignment other = estimate_alignment(good);
  other.dofs = {Dof::X, Dof::Y};
  other.backlash = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(align_trace(good, other), std::invalid_argument);
  SolveOptions reuse;
  reuse.alignment = other;
  reuse.alignment->applied = true;
  EXPECT_THROW(solve(good, reuse), std::invalid_argument);
  other = estimate_alignment(good);
  other.backlash[0] = -0.1;
  EXPECT_THROW(align_trace(good, other), std::invalid_argument);
}

TEST(TraceAlignment, TooShortATraceIsNotAlignedRatherThanAnError) {
  Trace t = simulated(xyz(0.006, 0.15));
  const std::vector<Eigen::Index> rows{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  t.t = Eigen::VectorXd(t.t(rows));
  t.r = Eigen::MatrixXd(t.r(rows, Eigen::all));
  t.s = Eigen::MatrixXd(t.s(rows, Eigen::all));
  const TraceAlignment a = estimate_alignment(t);
  EXPECT_FALSE(a.applied);
  EXPECT_NE(a.reason.find("too few"), std::string::npos) << a.reason;
}

}  // namespace
}  // namespace mpos
