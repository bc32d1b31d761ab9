#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

// The paper's solve of the rows as recorded: these cases check it against hand-computed and
// known values.
SolveOptions plain() {
  SolveOptions o;
  o.align = false;
  return o;
}

using testing::trace_from_deltas;
using testing::training_moves;

const std::vector<Dof> kXyz{Dof::X, Dof::Y, Dof::Z};

// Signals that respond to the robot through a known sensitivity G (m x n): ΔS = ΔR·G.
Eigen::MatrixXd sensitivity_3x3() {
  Eigen::MatrixXd g(3, 3);
  g << 0.1, 0.99, 0.0, 0.0, -0.01, 1.0, 0.99, -0.1, 0.002;
  return g;
}

bool contains(const std::vector<std::string>& warnings, const std::string& text) {
  for (const std::string& w : warnings) {
    if (w.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(Solver, RecoversAKnownJacobianFromANoiseFreeTrace) {
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  const Eigen::MatrixXd g = sensitivity_3x3();
  const Solution s = solve(trace_from_deltas(kXyz, dr, dr * g), plain());
  // ΔR = ΔS·J with ΔS = ΔR·G, so J = G⁻¹.
  const Eigen::MatrixXd expected = g.inverse();
  EXPECT_LT((s.jacobian - expected).cwiseAbs().maxCoeff(), 1e-9) << s.jacobian;
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_NEAR(s.r2[j], 1.0, 1e-12);
  }
  EXPECT_NEAR(s.r2_total, 1.0, 1e-12);
  EXPECT_EQ(s.rank, 3U);
  EXPECT_EQ(s.samples_used, 900U);
  EXPECT_TRUE(s.all_observable());
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Solver, RedundantNoiseFreeSignalsStillFitExactlyWithoutAWildJacobian) {
  // Four signals for three DOFs: the fourth is an exact combination of the others, so ΔS has
  // rank 3 and an untruncated pseudo-inverse would divide by rounding noise.
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  Eigen::MatrixXd g(3, 4);
  g.leftCols(3) = sensitivity_3x3();
  g.col(3) = 0.5 * g.col(0) + 0.5 * g.col(1);
  const Solution s = solve(trace_from_deltas(kXyz, dr, dr * g), plain());
  EXPECT_EQ(s.rank, 3U);
  EXPECT_LT(s.jacobian.cwiseAbs().maxCoeff(), 2.0) << s.jacobian;
  EXPECT_NEAR(s.r2.minCoeff(), 1.0, 1e-9);
  EXPECT_TRUE(contains(s.warnings, "linearly dependent")) << s.warnings.size();
}

TEST(Solver, TheNoisierOfTwoEquivalentSignalsGetsTheSmallerWeight) {
  // Paper, eq. 10: the least-squares solution suppresses the noisier signal by itself.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(1, 3000, 5.0);
  Eigen::MatrixXd ds(dr.rows(), 2);
  for (Eigen::Index i = 0; i < dr.rows(); ++i) {
    ds(i, 0) = dr(i, 0) + 0.05 * unit(rng);  // noisy
    ds(i, 1) = dr(i, 0) + 0.01 * unit(rng);  // quiet
  }
  const Solution s = solve(trace_from_deltas({Dof::X}, dr, ds), plain());
  const double noisy = s.jacobian(0, 0);
  const double quiet = s.jacobian(1, 0);
  EXPECT_GT(quiet, 10.0 * noisy) << s.jacobian.transpose();
  EXPECT_NEAR(noisy + quiet, 1.0, 0.01);
  EXPECT_GT(noisy, 0.0);
  EXPECT_EQ(s.rank, 2U);
  EXPECT_NEAR(s.signal_figures[0].noise_rms, 0.05, 0.005);
  EXPECT_NEAR(s.signal_figures[1].noise_rms, 0.01, 0.001);
}

TEST(Solver, CoefficientOfDeterminationMatchesAHandComputedCase) {
  // One DOF, one signal, five samples. By hand: J = Σs·r / Σs² = 9.9 / 10 = 0.99;
  // E = s·J − r = (0.12, −0.09, −0.3, −0.01, 0.08), ΣE² = 0.119;
  // ΣR² − (ΣR)²/k = 9.92 − 0.04/5 = 9.912; R² = 1 − 0.119/9.912 = 0.987994350282...
  Eigen::MatrixXd dr(5, 1);
  dr << -2.1, -0.9, 0.3, 1.0, 1.9;
  Eigen::MatrixXd ds(5, 1);
  ds << -2.0, -1.0, 0.0, 1.0, 2.0;
  const Solution s = solve(trace_from_deltas({Dof::X}, dr, ds), plain());
  EXPECT_NEAR(s.jacobian(0, 0), 0.99, 1e-12);
  EXPECT_NEAR(s.r2[0], 1.0 - 0.119 / 9.912, 1e-12);
  EXPECT_NEAR(s.r2[0], 0.987994350282, 1e-11);
  EXPECT_NEAR(s.r2_total, s.r2[0], 1e-15);
  EXPECT_NEAR(s.dof_figures[0].rms_error, std::sqrt(0.119 / 5.0), 1e-12);
}

TEST(Solver, TotalQualityIsTheProductOfTheDofQualities) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(3, 400, 5.0);
  Eigen::MatrixXd ds = dr * sensitivity_3x3();
  for (Eigen::Index i = 0; i < ds.size(); ++i) {
    ds.data()[i] += 0.05 * unit(rng);
  }
  const Solution s = solve(trace_from_deltas(kXyz, dr, ds), plain());
  EXPECT_NEAR(s.r2_total, s.r2[0] * s.r2[1] * s.r2[2], 1e-15);
  EXPECT_LT(s.r2_total, 1.0);
  EXPECT_GT(s.r2.minCoeff(), 0.99);
}

TEST(Solver, DroppingASignalEqualsSolvingATraceWithoutIt) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  Eigen::MatrixXd g(3, 4);
  g.leftCols(3) = sensitivity_3x3();
  g.col(3) << 0.1, 1.0, 0.01;
  Eigen::MatrixXd ds = dr * g;
  for (Eigen::Index i = 0; i < ds.size(); ++i) {
    ds.data()[i] += 0.01 * unit(rng);
  }
  const Trace full = trace_from_deltas(kXyz, dr, ds);
  SolveOptions drop_s1;
  drop_s1.signal_columns = {1, 2, 3};
  const Solution dropped = solve(full, drop_s1);

  Trace without = trace_from_deltas(kXyz, dr, ds.rightCols(3));
  without.nominal_s = full.nominal_s.tail(3);
  without.s = full.s.rightCols(3);
  const Solution direct = solve(without);
  EXPECT_EQ(dropped.signals, (std::vector<std::string>{"s2", "s3", "s4"}));
  EXPECT_LT((dropped.jacobian - direct.jacobian).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((dropped.r2 - direct.r2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(dropped.nominal_s, without.nominal_s);
}

TEST(Solver, ADofSubsetGivesTheSameColumnsAsTheFullSolve) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  Eigen::MatrixXd ds = dr * sensitivity_3x3();
  for (Eigen::Index i = 0; i < ds.size(); ++i) {
    ds.data()[i] += 0.02 * unit(rng);
  }
  const Trace trace = trace_from_deltas(kXyz, dr, ds);
  const Solution full = solve(trace);
  SolveOptions xz;
  xz.dof_columns = {2, 0};
  const Solution sub = solve(trace, xz);
  ASSERT_EQ(sub.dofs, (std::vector<Dof>{Dof::Z, Dof::X}));
  EXPECT_LT((sub.jacobian.col(0) - full.jacobian.col(2)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((sub.jacobian.col(1) - full.jacobian.col(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(sub.r2[0], full.r2[2], 1e-12);
}

TEST(Solver, RowsWithAnInvalidUsedSignalAreExcludedAndCounted) {
  const Eigen::MatrixXd dr = training_moves(3, 100, 5.0);
  Eigen::MatrixXd g(3, 4);
  g.leftCols(3) = sensitivity_3x3();
  g.col(3) << 0.0, 1.0, 0.0;
  Trace trace = trace_from_deltas(kXyz, dr, dr * g);
  trace.s(10, 3) = std::nan("");
  trace.s(20, 3) = std::nan("");
  trace.s(30, 0) = std::nan("");
  const Solution all = solve(trace);
  EXPECT_EQ(all.samples_excluded, 3U);
  EXPECT_EQ(all.samples_used, 297U);
  EXPECT_EQ(all.signal_figures[3].invalid_samples, 2U);
  EXPECT_TRUE(contains(all.warnings, "3 of 300 samples excluded"));
  SolveOptions without_s4;
  without_s4.signal_columns = {0, 1, 2};
  const Solution dropped = solve(trace, without_s4);
  EXPECT_EQ(dropped.samples_excluded, 1U);
}

TEST(Solver, AFlatSignalGetsNoWeight) {
  const Eigen::MatrixXd dr = training_moves(3, 200, 5.0);
  Eigen::MatrixXd ds(dr.rows(), 4);
  ds.leftCols(3) = dr * sensitivity_3x3();
  ds.col(3).setZero();  // a dead sensor that reads its nominal value throughout
  const Solution s = solve(trace_from_deltas(kXyz, dr, ds), plain());
  EXPECT_EQ(s.rank, 3U);
  EXPECT_EQ(s.jacobian.row(3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(contains(s.warnings, "signal s4 does not change"));
  EXPECT_NEAR(s.r2.minCoeff(), 1.0, 1e-9);
}

TEST(Solver, DuplicatedSignalsShareTheirWeight) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  Eigen::MatrixXd ds(dr.rows(), 4);
  ds.leftCols(3) = dr * sensitivity_3x3();
  for (Eigen::Index i = 0; i < ds.rows(); ++i) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      ds(i, c) += 0.01 * unit(rng);
    }
  }
  ds.col(3) = ds.col(0);  // the same source configured twice
  const Solution s = solve(trace_from_deltas(kXyz, dr, ds), plain());
  EXPECT_EQ(s.rank, 3U);
  EXPECT_NEAR(s.jacobian(0, 1), s.jacobian(3, 1), 1e-9);
  EXPECT_LT(s.jacobian.cwiseAbs().maxCoeff(), 1.1) << s.jacobian;
  EXPECT_TRUE(contains(s.warnings, "signals s1, s4 are linearly dependent"));
}

TEST(Solver, NoSolutionWhenEverySignalIsFlat) {
  const Eigen::MatrixXd dr = training_moves(2, 100, 5.0);
  EXPECT_THROW(solve(trace_from_deltas({Dof::X, Dof::Y}, dr, Eigen::MatrixXd::Zero(200, 3))),
               NoSolution);
}

TEST(Solver, NoSolutionWhenADofNeverMoves) {
  Eigen::MatrixXd dr = training_moves(2, 100, 5.0);
  dr.col(1).setZero();
  const Eigen::MatrixXd ds = dr * Eigen::MatrixXd::Identity(2, 2);
  try {
    solve(trace_from_deltas({Dof::X, Dof::Y}, dr, ds));
    FAIL();
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("DOF Y does not move"), std::string::npos) << e.what();
  }
}

TEST(Solver, NoSolutionWhenTwoDofsMoveTogether) {
  Eigen::MatrixXd dr = training_moves(1, 100, 5.0);
  Eigen::MatrixXd both(100, 2);
  both.col(0) = dr.col(0);
  both.col(1) = dr.col(0);
  EXPECT_THROW(solve(trace_from_deltas({Dof::X, Dof::Y}, both, both)), NoSolution);
}

TEST(Solver, NoSolutionWithFewerSamplesThanSignals) {
  Eigen::MatrixXd dr(3, 1);
  dr << -1.0, 0.0, 1.0;
  EXPECT_THROW(solve(trace_from_deltas({Dof::X}, dr, Eigen::MatrixXd::Random(3, 4))), NoSolution);
}

TEST(Solver, NoSolutionWhenEveryRowIsInvalid) {
  const Eigen::MatrixXd dr = training_moves(1, 50, 5.0);
  Trace t = trace_from_deltas({Dof::X}, dr, dr);
  t.s.setConstant(std::nan(""));
  EXPECT_THROW(solve(t), NoSolution);
}

TEST(Solver, NamesADofTheSensorsDoNotSee) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(3, 300, 5.0);
  Eigen::MatrixXd g = sensitivity_3x3();
  g.row(2).setConstant(0.0001);  // Z barely moves any signal
  Eigen::MatrixXd ds = dr * g;
  for (Eigen::Index i = 0; i < ds.size(); ++i) {
    ds.data()[i] += 0.02 * unit(rng);
  }
  const Solution s = solve(trace_from_deltas(kXyz, dr, ds), plain());
  EXPECT_FALSE(s.all_observable());
  EXPECT_FALSE(s.dof_figures[0].poorly_observable);
  ASSERT_TRUE(s.dof_figures[2].poorly_observable);
  EXPECT_LT(s.r2[2], 0.9);
  EXPECT_NE(s.dof_figures[2].reason.find("the sensors barely see Z"), std::string::npos)
      << s.dof_figures[2].reason;
  EXPECT_TRUE(contains(s.warnings, "Z: R² ="));
}

TEST(Solver, NamesDofsTheSensorsCannotTellApart) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::MatrixXd dr = training_moves(2, 400, 5.0);
  Eigen::MatrixXd g(2, 3);
  g << 1.0, 0.5, 0.2, 1.0, 0.5, 0.2;  // X and Y move every signal the same way
  Eigen::MatrixXd ds = dr * g;
  for (Eigen::Index i = 0; i < ds.size(); ++i) {
    ds.data()[i] += 0.01 * unit(rng);
  }
  const Solution s = solve(trace_from_deltas({Dof::X, Dof::Y}, dr, ds), plain());
  ASSERT_TRUE(s.dof_figures[1].poorly_observable);
  EXPECT_NE(s.dof_figures[1].reason.find("cannot be told apart"), std::string::npos)
      << s.dof_figures[1].reason;
}

TEST(Solver, RejectsBadOptions) {
  const Eigen::MatrixXd dr = training_moves(1, 50, 5.0);
  const Trace t = trace_from_deltas({Dof::X}, dr, dr);
  SolveOptions bad_signal;
  bad_signal.signal_columns = {3};
  EXPECT_THROW(solve(t, bad_signal), std::invalid_argument);
  SolveOptions twice;
  twice.dof_columns = {0, 0};
  EXPECT_THROW(solve(t, twice), std::invalid_argument);
}

}  // namespace
}  // namespace mpos
