#include <gtest/gtest.h>

#include "mpos/training/response_fit.hpp"
#include "mpos/training/solve_variants.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {
namespace {

Trace example() {
  return read_trace(std::string(MPOS_SOURCE_DIR) + "/training/examples/xyz.trace.csv");
}

TEST(SolveVariant, DroppingARedundantSignalGivesTheSameJAsSolvingWithoutIt) {
  const Trace t = example();
  const std::vector<Dof> dofs{Dof::X, Dof::Y, Dof::Z};
  const ModelVariantSolution v = solve_variant(t, t.signals, dofs, {"s1"}, SolveOptions{});
  ASSERT_TRUE(v.observable) << v.reason;
  SolveOptions direct;
  direct.signal_columns = {1, 2, 3};
  direct.alignment = solve(t).alignment;  // the variant corrects the trace as the full solve
  const Solution s = solve(t, direct);
  EXPECT_EQ(v.jacobian.row(0).norm(), 0.0);  // s1's row
  EXPECT_LT((v.jacobian.bottomRows(3) - s.jacobian).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(SolveVariant, DroppingTheOnlySignalThatSeesADofNamesIt) {
  const Trace t = example();
  const ModelVariantSolution v =
      solve_variant(t, t.signals, {Dof::X, Dof::Y, Dof::Z}, {"s2"}, SolveOptions{});
  EXPECT_FALSE(v.observable);
  EXPECT_EQ(v.blind_dof, Dof::Z);  // s2 alone looks at the top face
  EXPECT_FALSE(v.reason.empty());
}

TEST(SolveVariant, RejectsNamesNotInTheModel) {
  const Trace t = example();
  EXPECT_THROW(solve_variant(t, t.signals, {Dof::X}, {"s9"}, SolveOptions{}),
               std::invalid_argument);
}

TEST(RobotResponse, TheFitFindsTheDeadTimeAndLagItWasMadeWith) {
  Eigen::MatrixXd u(600, 2);
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const double t = static_cast<double>(k) * 0.004;
    u(k, 0) = 2.0 * std::sin(t * 3.0);         // a smooth sweep
    u(k, 1) = (k / 100) % 2 == 0 ? 0.0 : 1.0;  // steps
  }
  Eigen::MatrixXd y = simulate_response(u, 5, 0.02, 0.004);
  y.array() += 0.3;  // a constant error the fit must ignore
  const auto r = fit_robot_response(u, y, 0.004);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->delay_cycles, 5);
  EXPECT_NEAR(r->lag_s, 0.02, 0.0021);
  EXPECT_LT(r->rms_error, 1e-2);
}

TEST(RobotResponse, NothingMovedGivesNoFit) {
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(500, 3);
  EXPECT_FALSE(fit_robot_response(zero, zero, 0.012).has_value());
}

}  // namespace
}  // namespace mpos
