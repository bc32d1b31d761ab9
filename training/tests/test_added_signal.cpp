// The added signal's learning from a control trace, its predicted trace column, and the
// replaced sensor's re-teach (training/include/mpos/training/added_signal.hpp).

#include "mpos/training/added_signal.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mpos/training/gaussian_noise.hpp"
#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

const std::vector<Dof> kDofs = {Dof::X, Dof::Y, Dof::Z};

// Positioning runs as the loop makes them: each starts at a random offset (within ±`size` per
// DOF) and decays to zero along that one direction, then holds; the added signal is
// s0 + g·Δr + noise.
struct ControlRuns {
  Eigen::Vector3d g{0.9, -0.12, 0.03};
  double s0 = 83.25;
  double sigma = 0.006;
  GaussianNoise noise{7};
  std::uint64_t cycle = 0;

  void run(AddedSignalLearner& learner, double size, int cycles = 150) {
    cycle += 100;  // RSI was off between two positionings
    Eigen::Vector3d start;
    for (int j = 0; j < 3; ++j) {
      start[j] = size * (2.0 * noise.uniform() - 1.0);
    }
    for (int c = 0; c < cycles; ++c) {
      const Eigen::Vector3d dr = start * std::exp(-c / 15.0);
      learner.add(dr, s0 + g.dot(dr) + sigma * noise.normal(), cycle++);
    }
  }
};

AddedSignalLearner learner() {
  return AddedSignalLearner("s5", kDofs, Eigen::Vector3d(5.0, 5.0, 5.0));
}

TEST(AddedSignal, LearnsItsRowAndNominalFromPositioningRuns) {
  ControlRuns runs;
  AddedSignalLearner l = learner();
  for (int i = 0; i < 12; ++i) {
    runs.run(l, 3.0);
  }
  const AddedSignalEstimate e = l.estimate();
  ASSERT_TRUE(e.determined) << e.verdict;
  EXPECT_EQ(e.samples, 12U * 150U);
  EXPECT_NEAR(e.nominal, runs.s0, 0.001);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(e.sensitivity[j], runs.g[j], 4.0 * e.sensitivity_se[j] + 1e-9) << j;
    EXPECT_LT(e.sensitivity_se[j], 0.005);
  }
  EXPECT_NEAR(e.noise_rms, runs.sigma, 0.3 * runs.sigma);  // the motion's curvature adds a bit
  EXPECT_NEAR(e.residual_rms, runs.sigma, 0.1 * runs.sigma);
  EXPECT_GT(e.r2, 0.99);
}

TEST(AddedSignal, IsNotDeterminedByMotionsAlongOneDirection) {
  ControlRuns runs;
  AddedSignalLearner l = learner();
  for (int c = 0; c < 2000; ++c) {  // one positioning after another from the same side
    const Eigen::Vector3d dr = Eigen::Vector3d(1.0, 0.5, -0.2) * std::exp(-(c % 200) / 15.0);
    l.add(dr, runs.s0 + runs.g.dot(dr) + runs.sigma * runs.noise.normal(),
          static_cast<std::uint64_t>(c + 50 * (c / 200)));
  }
  const AddedSignalEstimate e = l.estimate();
  EXPECT_FALSE(e.determined);
  EXPECT_NE(e.verdict.find("motions"), std::string::npos) << e.verdict;
}

TEST(AddedSignal, SaysWhatIsMissing) {
  ControlRuns runs;
  AddedSignalLearner l = learner();
  EXPECT_NE(l.estimate().verdict.find("too few samples"), std::string::npos);
  runs.run(l, 3.0, 100);
  runs.run(l, 3.0, 100);
  runs.run(l, 3.0, 100);
  AddedSignalCriteria strict;
  strict.min_samples = 1000;
  EXPECT_NE(l.estimate(strict).verdict.find("300 of 1000"), std::string::npos);
  EXPECT_EQ(l.estimate().runs, 3U);
  EXPECT_NE(l.estimate().verdict.find("too few positioning runs (3 of 6)"), std::string::npos)
      << l.estimate().verdict;

  // A sensor that does not see the motion: all noise.
  AddedSignalLearner deaf = learner();
  for (int i = 0; i < 10; ++i) {
    Eigen::Vector3d start(runs.noise.uniform(), runs.noise.uniform(), runs.noise.uniform());
    for (int c = 0; c < 100; ++c) {
      deaf.add(start * std::exp(-c / 15.0), 50.0 + 0.01 * runs.noise.normal(),
               static_cast<std::uint64_t>(1000 * i + c));
    }
  }
  const AddedSignalEstimate e = deaf.estimate();
  EXPECT_FALSE(e.determined);
  EXPECT_NE(e.verdict.find("follows the motion too little"), std::string::npos) << e.verdict;
}

TEST(AddedSignal, ASkippedPacketDoesNotEndARun) {
  ControlRuns runs;
  AddedSignalLearner l = learner();
  for (std::uint64_t c = 0; c < 40; ++c) {
    const Eigen::Vector3d dr =
        Eigen::Vector3d(1.0, 0.5, -0.2) * std::exp(-static_cast<double>(c) / 15.0);
    l.add(dr, runs.s0 + runs.g.dot(dr), c + c / 5);  // every fifth packet skipped
  }
  EXPECT_EQ(l.estimate().runs, 1U);
  for (std::uint64_t c = 100; c < 140; c += AddedSignalLearner::kRunGap + 1) {
    l.add(Eigen::Vector3d::Zero(), runs.s0, c);  // gaps too long: no run
  }
  EXPECT_EQ(l.estimate().runs, 1U);
}

TEST(AddedSignal, IgnoresNonFiniteRows) {
  AddedSignalLearner l = learner();
  l.add(Eigen::Vector3d(1, 2, 3), std::nan(""), 1);
  l.add(Eigen::Vector3d(1, std::nan(""), 3), 1.0, 2);
  EXPECT_EQ(l.samples(), 0U);
}

TEST(AddedSignal, RejectsBadRanges) {
  EXPECT_THROW(AddedSignalLearner("s5", kDofs, Eigen::Vector2d(1, 1)), std::invalid_argument);
  EXPECT_THROW(AddedSignalLearner("s5", kDofs, Eigen::Vector3d(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(AddedSignalLearner("s5", {}, Eigen::VectorXd()), std::invalid_argument);
}

// Training traces of five signals, as trainings with the fifth would record them.
struct FiveSignalCell {
  Eigen::MatrixXd dr = testing::training_moves(3, 400, 5.0);
  Eigen::MatrixXd g{
      {0.1, 0.0, 1.0, 0.0, 0.95}, {1.0, 0.02, 0.1, 1.0, 0.1}, {0.0, 1.0, 0.0, 0.05, 0.0}};
  Eigen::VectorXd sigma{{0.012, 0.006, 0.006, 0.008, 0.006}};

  Trace training(std::uint64_t seed) const {
    GaussianNoise noise(seed);
    Eigen::MatrixXd ds = dr * g;
    for (Eigen::Index i = 0; i < ds.rows(); ++i) {
      for (Eigen::Index c = 0; c < ds.cols(); ++c) {
        ds(i, c) += sigma[c] * noise.normal();
      }
    }
    return testing::trace_from_deltas(kDofs, dr, ds);
  }
};

// A training without the fifth signal, and the fifth predicted from its true row and noise: the
// offered weights are those of a retraining with it, within 5 % of the mean of retrainings (one
// retraining's own draw of the noise moves them by about as much).
TEST(AddedSignal, PredictedColumnGivesTheWeightsOfARetraining) {
  const FiveSignalCell cell;
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(3);
  constexpr int kRetrainings = 16;
  for (int seed = 100; seed < 100 + kRetrainings; ++seed) {
    mean += solve(cell.training(static_cast<std::uint64_t>(seed))).jacobian.row(4);
  }
  mean /= kRetrainings;

  const Trace full = cell.training(3);
  Trace four = full;
  four.signals.pop_back();
  four.s.conservativeResize(Eigen::NoChange, 4);
  four.nominal_s.conservativeResize(4);
  AddedSignalEstimate e;
  e.name = "s5";
  e.dofs = kDofs;
  e.samples = 1000;
  e.nominal = full.nominal_s[4];
  e.sensitivity = cell.g.col(4);
  e.noise_rms = cell.sigma[4];
  const Trace predicted = with_predicted_signal(four, e, 11);
  ASSERT_EQ(predicted.signals.size(), 5U);
  EXPECT_EQ(predicted.signals.back(), "s5");
  EXPECT_DOUBLE_EQ(predicted.nominal_s[4], e.nominal);
  const Eigen::VectorXd residual =
      (predicted.s.col(4).array() - e.nominal).matrix() - cell.dr * cell.g.col(4);
  EXPECT_NEAR(std::sqrt(residual.squaredNorm() / static_cast<double>(residual.size())),
              cell.sigma[4], 1e-9);
  EXPECT_LT(std::abs(residual.dot(cell.dr.col(0))), 1e-6);       // uncorrelated with the motion
  EXPECT_EQ(with_predicted_signal(four, e, 11).s, predicted.s);  // seeded: reproducible

  const Solution offered = solve(predicted);
  const Eigen::RowVectorXd got = offered.jacobian.row(4);
  EXPECT_LT((got - mean).norm() / mean.norm(), 0.05) << got << " vs " << mean;
  EXPECT_GT(offered.r2_total, 0.99);
}

TEST(AddedSignal, PredictionNeedsTheDofsAndANewName) {
  const Eigen::MatrixXd dr = testing::training_moves(2, 50, 5.0);
  const Trace xy = testing::trace_from_deltas({Dof::X, Dof::Y}, dr, dr);
  AddedSignalEstimate e;
  e.name = "s9";
  e.dofs = kDofs;
  e.sensitivity = Eigen::Vector3d(1, 0, 0);
  EXPECT_THROW(with_predicted_signal(xy, e, 1), std::invalid_argument);  // no Z
  e.name = "s1";
  e.dofs = {Dof::X, Dof::Y};
  e.sensitivity = Eigen::Vector2d(1, 0);
  EXPECT_THROW(with_predicted_signal(xy, e, 1), std::invalid_argument);  // s1 exists
}

TEST(AddedSignal, ReteachesANominalWhereverTheToolStands) {
  // The tool stands 0.2 mm off in X; the replaced sensor reads 1 mm more than the old one did.
  const Eigen::Vector3d g(0.95, 0.1, 0.0);
  const Eigen::Vector3d off(0.2, 0.0, 0.0);
  const double old_nominal = 70.0;
  const double reading = old_nominal + 1.0 + g.dot(off);
  EXPECT_NEAR(retaught_nominal(reading, g, off), old_nominal + 1.0, 1e-12);
  EXPECT_THROW(retaught_nominal(1.0, g, Eigen::Vector2d(0, 0)), std::invalid_argument);
}

TEST(AddedSignal, ShiftsOneSignalsColumnAndNominal) {
  const Eigen::MatrixXd dr = testing::training_moves(2, 50, 5.0);
  Trace t = testing::trace_from_deltas({Dof::X, Dof::Y}, dr, dr);
  t.s(3, 1) = std::nan("");
  const Trace shifted = with_shifted_signal(t, "s2", 1.0);
  EXPECT_DOUBLE_EQ(shifted.nominal_s[1], t.nominal_s[1] + 1.0);
  EXPECT_DOUBLE_EQ(shifted.s(5, 1), t.s(5, 1) + 1.0);
  EXPECT_DOUBLE_EQ(shifted.s(5, 0), t.s(5, 0));
  EXPECT_TRUE(std::isnan(shifted.s(3, 1)));
  const Solution a = solve(t);
  const Solution b = solve(shifted);
  EXPECT_TRUE(a.jacobian.isApprox(b.jacobian, 1e-9));  // deviations unchanged
  EXPECT_THROW(with_shifted_signal(t, "s7", 1.0), std::invalid_argument);
  EXPECT_THROW(with_shifted_signal(t, "s1", std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace mpos
