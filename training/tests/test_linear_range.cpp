#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "mpos/training/linear_range.hpp"
#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

using testing::trace_from_deltas;
using testing::training_moves;

const std::vector<Dof> kXyz{Dof::X, Dof::Y, Dof::Z};
constexpr double kNoise = 0.01;

// ΔS = ΔR·G (G m x n) plus white noise and a direction-dependent offset (backlash-like
// hysteresis, ±0.05 mm of the DOF that moves), then `bend` applied to signal `bent`.
template <typename Bend>
Trace make_trace(const Eigen::MatrixXd& g, Eigen::Index bent, Bend bend, std::uint64_t seed = 3) {
  const Eigen::MatrixXd dr = training_moves(3, 900, 5.0);
  Eigen::MatrixXd moved = dr;
  for (Eigen::Index row = 1; row < dr.rows(); ++row) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double step = dr(row, j) - dr(row - 1, j);
      if (step != 0.0) {
        moved(row, j) -= std::copysign(0.05, step);
      }
    }
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd ds = moved * g;
  for (Eigen::Index row = 0; row < ds.rows(); ++row) {
    ds(row, bent) = bend(ds(row, bent));
    for (Eigen::Index i = 0; i < ds.cols(); ++i) {
      ds(row, i) += kNoise * unit(rng);
    }
  }
  return trace_from_deltas(kXyz, dr, ds);
}

// G (m x n, row j = DOF j): s1 = 0.1·X + 0.99·Y, s2 = −0.01·Y + Z, s3 = 0.99·X − 0.1·Y.
Eigen::MatrixXd sensitivity() {
  Eigen::MatrixXd per_signal(3, 3);
  per_signal << 0.1, 0.99, 0.0, 0.0, -0.01, 1.0, 0.99, -0.1, 0.002;
  return per_signal.transpose();
}

const LinearRange& find(const std::vector<LinearRange>& ranges, const std::string& signal,
                        Dof dof) {
  for (const LinearRange& r : ranges) {
    if (r.signal == signal && r.dof == dof) {
      return r;
    }
  }
  throw std::logic_error("no range for " + signal);
}

const auto kLinear = [](double v) { return v; };

TEST(LinearRange, ALinearSignalIsLinearOverTheWholeSweep) {
  const Trace t = make_trace(sensitivity(), 0, kLinear);
  const std::vector<LinearRange> ranges = detect_linear_ranges(t);
  ASSERT_EQ(ranges.size(), 9U);
  for (const LinearRange& r : ranges) {
    EXPECT_TRUE(r.determined) << r.signal << " " << dof_name(r.dof);
    EXPECT_FALSE(r.cut()) << r.signal << " " << dof_name(r.dof) << " " << r.low << ".." << r.high;
    EXPECT_NEAR(r.low, -5.0, 0.05);
    EXPECT_NEAR(r.high, 5.0, 0.05);
  }
  // s3 sees X at 0.99: its values on X span about ±4.95 around its nominal 90.
  const LinearRange& s3x = find(ranges, "s3", Dof::X);
  EXPECT_NEAR(s3x.slope, 0.99, 0.01);
  EXPECT_NEAR(s3x.signal_low, 90.0 - 4.95, 0.05);
  EXPECT_NEAR(s3x.signal_high, 90.0 + 4.95, 0.05);
}

TEST(LinearRange, FindsAClipWithinAQuarterMillimetre) {
  // s3 (X at 0.99) clips 2.5·0.99 above nominal: X = +2.5 mm.
  const Trace t = make_trace(sensitivity(), 2, [](double v) { return std::min(v, 2.475); });
  const std::vector<LinearRange> ranges = detect_linear_ranges(t);
  const LinearRange& s3x = find(ranges, "s3", Dof::X);
  EXPECT_TRUE(s3x.high_cut);
  EXPECT_FALSE(s3x.low_cut);
  EXPECT_NEAR(s3x.high, 2.5, 0.25);
  EXPECT_NEAR(s3x.low, -5.0, 0.05);
  EXPECT_FALSE(find(ranges, "s3", Dof::Y).cut());  // s3 on Y moves by ±0.5 only: no clip
  EXPECT_FALSE(find(ranges, "s1", Dof::X).cut());
  EXPECT_NEAR(s3x.signal_high, 90.0 + 0.99 * s3x.high, 0.05);
}

TEST(LinearRange, FindsASmoothSaturationSoonAfterItsKnee) {
  // Bends from 2.475 towards a ceiling 1 higher: about u²/2 below the line after u.
  const auto knee = [](double v) { return v <= 2.475 ? v : 2.475 - std::expm1(-(v - 2.475)); };
  const auto ranges = detect_linear_ranges(make_trace(sensitivity(), 2, knee));
  const LinearRange& s3x = find(ranges, "s3", Dof::X);
  EXPECT_TRUE(s3x.high_cut);
  EXPECT_GT(s3x.high, 2.5);
  EXPECT_LT(s3x.high, 3.5);
}

TEST(LinearRange, FindsAKinkOnTheLowSideOfANegativeSlope) {
  // s2 sees Y at −0.01 and Z at 1.0; a beam off an edge below Z = −2 mm: 5 times the slope.
  Eigen::MatrixXd g = sensitivity();
  g(2, 1) = -1.0;  // Z: s2 falls as Z rises
  const auto kink = [](double v) { return v <= 2.0 ? v : 2.0 + 5.0 * (v - 2.0); };
  const std::vector<LinearRange> ranges = detect_linear_ranges(make_trace(g, 1, kink));
  const LinearRange& s2z = find(ranges, "s2", Dof::Z);
  EXPECT_TRUE(s2z.low_cut);
  EXPECT_FALSE(s2z.high_cut);
  EXPECT_NEAR(s2z.low, -2.0, 0.25);
  // In signal values the cut end is the high one.
  for (const SignalLinearRange& s : signal_linear_ranges(ranges)) {
    if (s.signal == "s2") {
      EXPECT_TRUE(s.max_cut);
      EXPECT_FALSE(s.min_cut);
      EXPECT_NEAR(s.max, 70.0 + 2.0, 0.3);
    }
  }
}

TEST(LinearRange, ANaNStretchNeitherCutsNorHidesTheClip) {
  Trace t = make_trace(sensitivity(), 2, [](double v) { return std::min(v, 2.475); });
  // s3 and s1 invalid over 60 rows of the X sweep's way up through X = 0..+1.3.
  for (Eigen::Index row = 450; row < 510; ++row) {
    t.s(row, 2) = std::numeric_limits<double>::quiet_NaN();
    t.s(row, 0) = std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<LinearRange> ranges = detect_linear_ranges(t);
  EXPECT_NEAR(find(ranges, "s3", Dof::X).high, 2.5, 0.25);
  EXPECT_FALSE(find(ranges, "s1", Dof::X).cut());
  EXPECT_EQ(find(ranges, "s1", Dof::X).samples, find(ranges, "s2", Dof::X).samples - 60U);
}

TEST(LinearRange, ASweepWithTooFewSamplesIsNotJudged) {
  // Only Y moves; X and Z never do: their sweeps are the standing rows, with no extent.
  Eigen::MatrixXd dr = Eigen::MatrixXd::Zero(300, 3);
  dr.col(1) = training_moves(1, 300, 5.0);
  const Trace t = trace_from_deltas(kXyz, dr, dr * sensitivity());
  const std::vector<LinearRange> ranges = detect_linear_ranges(t);
  EXPECT_FALSE(find(ranges, "s1", Dof::X).determined);
  EXPECT_TRUE(find(ranges, "s1", Dof::Y).determined);
  EXPECT_FALSE(find(ranges, "s1", Dof::Y).cut());
  // A sweep cut short on one side (0 → −5 → +1): not judged either.
  const Eigen::MatrixXd cut = dr.topRows(165);
  EXPECT_FALSE(
      find(detect_linear_ranges(trace_from_deltas(kXyz, cut, cut * sensitivity())), "s1", Dof::Y)
          .determined);
  // A signal judged on no DOF has no bounds, so no check flags it.
  const Trace few = trace_from_deltas(kXyz, dr.topRows(10), (dr * sensitivity()).topRows(10));
  for (const SignalLinearRange& s : signal_linear_ranges(detect_linear_ranges(few))) {
    EXPECT_FALSE(std::isfinite(s.min));
    EXPECT_FALSE(std::isfinite(s.max));
  }
}

TEST(LinearRange, BadOptionsAndColumnsAreErrors) {
  const Trace t = make_trace(sensitivity(), 0, kLinear);
  const auto message = [&](const LinearRangeOptions& o, std::vector<std::size_t> dofs = {},
                           std::vector<std::size_t> signals = {}) {
    try {
      detect_linear_ranges(t, o, dofs, signals);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LinearRangeOptions o;
  o.bins = 4;
  EXPECT_NE(message(o).find("bins"), std::string::npos);
  o = {};
  o.central_fraction = 1.0;
  EXPECT_NE(message(o).find("central_fraction"), std::string::npos);
  o = {};
  o.tolerance = -1.0;
  EXPECT_NE(message(o).find("tolerance"), std::string::npos);
  o = {};
  o.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(o).find("tolerance"), std::string::npos);
  EXPECT_NE(message({}, {3}).find("DOF index 3"), std::string::npos);
  EXPECT_NE(message({}, {}, {0, 7}).find("signal index 7"), std::string::npos);
  // And through the solve.
  SolveOptions so;
  so.linear_range.bins = 2;
  EXPECT_THROW(solve(t, so), std::invalid_argument);
}

TEST(LinearRange, RowsBeyondACutEndAreRemoved) {
  LinearRange r;
  r.signal = "s3";
  r.dof = Dof::X;
  r.determined = true;
  r.low = -5.0;
  r.high = 2.5;
  r.high_cut = true;
  const std::vector<LinearRange> ranges{r};
  const std::vector<Dof> dofs{Dof::Y, Dof::X};
  EXPECT_TRUE(inside_linear_ranges(ranges, dofs, Eigen::Vector2d(4.0, 2.5)));
  EXPECT_FALSE(inside_linear_ranges(ranges, dofs, Eigen::Vector2d(0.0, 2.6)));
  EXPECT_TRUE(inside_linear_ranges(ranges, dofs, Eigen::Vector2d(0.0, -7.0)));  // low not cut
  EXPECT_TRUE(inside_linear_ranges(ranges, {Dof::Z}, Eigen::VectorXd::Constant(1, 9.0)));
}

// The Frobenius norm of J's error against the truth, J = G⁻¹.
double jacobian_error(const Solution& s) { return (s.jacobian - sensitivity().inverse()).norm(); }

TEST(LinearRange, TheSolveOnTheLinearPartIsCloserToTheTruthAndFitsBetter) {
  const auto knee = [](double v) { return v <= 2.475 ? v : 2.475 - std::expm1(-(v - 2.475)); };
  const Trace t = make_trace(sensitivity(), 2, knee);
  SolveOptions all;
  all.linear_range_only = false;
  const Solution with = solve(t);
  const Solution without = solve(t, all);
  EXPECT_GT(with.samples_nonlinear, 100U);
  EXPECT_EQ(without.samples_nonlinear, 0U);
  EXPECT_TRUE(without.linear_ranges.empty());
  EXPECT_EQ(with.samples_used + with.samples_nonlinear, t.samples());
  EXPECT_LT(jacobian_error(with), 0.25 * jacobian_error(without))
      << jacobian_error(with) << " vs " << jacobian_error(without);
  EXPECT_GT(with.r2[0], without.r2[0]);  // X, where s3 bends
  EXPECT_GT(with.r2_total, without.r2_total);
  bool warned = false;
  for (const std::string& w : with.warnings) {
    warned = warned || w.find("s3 on X above") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  // A linear trace loses nothing and solves as before.
  const Trace linear = make_trace(sensitivity(), 2, kLinear);
  const Solution a = solve(linear);
  const Solution b = solve(linear, all);
  EXPECT_EQ(a.samples_nonlinear, 0U);
  EXPECT_EQ(a.jacobian, b.jacobian);
}

}  // namespace
}  // namespace mpos
