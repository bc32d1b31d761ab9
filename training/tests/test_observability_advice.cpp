// The observability advisor (observability_advice.hpp) and the point-sensor kinematics it
// stands on (point_sensor.hpp), on traces simulated from sensor geometry.

#include "mpos/training/observability_advice.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "mpos/training/gaussian_noise.hpp"
#include "mpos/training/point_sensor.hpp"
#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

PointSensor sensor(const char* name, Eigen::Vector3d origin, Eigen::Vector3d direction,
                   double sigma) {
  PointSensor s;
  s.name = name;
  s.origin = origin;
  s.direction = direction.normalized();
  s.noise_sigma = sigma;
  return s;
}

// The paper's Fig. 4 sensor tree: s1 and s4 see Y, s2 Z, s3 X; their beams pass within a few mm
// of the TCP's Y axis, so B hardly changes them (eq. 17).
std::vector<PointSensor> fig4_sensors() {
  return {sensor("s1", {-20, 91, 0}, -Eigen::Vector3d::UnitY(), 0.012),
          sensor("s2", {0, 0, 80}, -Eigen::Vector3d::UnitZ(), 0.006),
          sensor("s3", {100, -20, -1.5}, -Eigen::Vector3d::UnitX(), 0.006),
          sensor("s4", {-150, 120, -40}, -Eigen::Vector3d::UnitY(), 0.008)};
}

// A training of `dofs` (±5 mm, ±0.5°, each in turn) seen by the sensors' kinematic rows plus
// their noise.
Trace simulated_trace(const std::vector<Dof>& dofs, const std::vector<PointSensor>& sensors,
                      std::uint64_t seed = 3) {
  const auto m = static_cast<Eigen::Index>(dofs.size());
  Eigen::MatrixXd dr = testing::training_moves(m, 600, 5.0);
  for (Eigen::Index j = 0; j < m; ++j) {
    if (is_rotational(dofs[static_cast<std::size_t>(j)])) {
      dr.col(j) *= 0.1;
    }
  }
  Eigen::MatrixXd ds(dr.rows(), static_cast<Eigen::Index>(sensors.size()));
  GaussianNoise noise(seed);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Eigen::VectorXd g = point_sensor_sensitivity(sensors[i], dofs);
    for (Eigen::Index k = 0; k < dr.rows(); ++k) {
      ds(k, static_cast<Eigen::Index>(i)) = dr.row(k).dot(g) + noise.normal(sensors[i].noise_sigma);
    }
  }
  Trace t = testing::trace_from_deltas(dofs, dr, ds);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    t.signals[i] = sensors[i].name;
  }
  return t;
}

const std::vector<Dof> kXyzb = {Dof::X, Dof::Y, Dof::Z, Dof::B};

SolveOptions plain() {
  SolveOptions o;
  o.align = false;  // the simulated traces have no delay or play
  return o;
}

// The distance along the beam to the plane through `surface_point` square to the beam at the
// nominal pose, after the tool moved by `translation` and turned by `rotation` about the TCP:
// the geometry the kinematic row must be the derivative of.
double distance_to_plane(const PointSensor& s, const Eigen::Vector3d& surface_point,
                         const Eigen::Vector3d& translation, const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d normal = -s.direction.normalized();  // faces the sensor
  const Eigen::Vector3d o = rotation * s.origin + translation;
  const Eigen::Vector3d d = rotation * s.direction.normalized();
  return (surface_point - o).dot(normal) / d.dot(normal);
}

TEST(PointSensor, RowIsTheDerivativeOfTheDistanceToASquareSurface) {
  const PointSensor s = sensor("p", {37, -52, 81}, {-0.3, 0.2, -1.0}, 0.01);
  const Eigen::Vector3d surface = s.origin + 70.0 * s.direction;
  const std::vector<Dof> all = {Dof::X, Dof::Y, Dof::Z, Dof::A, Dof::B, Dof::C};
  const Eigen::VectorXd g = point_sensor_sensitivity(s, all);
  const double h = 1e-4;
  const Eigen::Matrix3d none = Eigen::Matrix3d::Identity();
  const double at_nominal = distance_to_plane(s, surface, Eigen::Vector3d::Zero(), none);
  for (std::size_t j = 0; j < all.size(); ++j) {
    double moved = 0.0;
    if (is_rotational(all[j])) {
      // KUKA: A about Z, B about Y, C about X; h degrees.
      const Eigen::Vector3d axis = all[j] == Dof::A   ? Eigen::Vector3d::UnitZ()
                                   : all[j] == Dof::B ? Eigen::Vector3d::UnitY()
                                                      : Eigen::Vector3d::UnitX();
      moved = distance_to_plane(s, surface, Eigen::Vector3d::Zero(),
                                Eigen::AngleAxisd(h * kDeg, axis).toRotationMatrix());
    } else {
      moved = distance_to_plane(s, surface, h * Eigen::Vector3d::Unit(static_cast<int>(j)), none);
    }
    EXPECT_NEAR(g[static_cast<Eigen::Index>(j)], (moved - at_nominal) / h, 1e-4)
        << dof_name(all[j]);
  }
}

TEST(ObservabilityAdvice, NamesTheUnseenRotationAndASensorThatSeesIt) {
  const Trace trace = simulated_trace(kXyzb, fig4_sensors());
  const Solution before = solve(trace, plain());
  ASSERT_TRUE(before.dof_figures[3].poorly_observable) << before.r2.transpose();

  const std::vector<ObservabilityAdvice> advice = advise_observability(before);
  ASSERT_EQ(advice.size(), 1U);
  const ObservabilityAdvice& a = advice[0];
  EXPECT_EQ(a.dof, Dof::B);
  EXPECT_DOUBLE_EQ(a.direction[3], 1.0);
  EXPECT_LT(a.direction.head<3>().cwiseAbs().maxCoeff(), 0.2);  // B alone (mm per deg)
  EXPECT_LT(a.response_snr, 3.0);
  EXPECT_NE(a.diagnosis.find("no signal changes with B"), std::string::npos) << a.diagnosis;
  ASSERT_FALSE(a.suggestions.empty());

  for (const SensorSuggestion& s : a.suggestions) {
    // By the kinematics, not the advisor's own row: a rotation about Y (B) moves the point p by
    // ω × p; the reading changes by the part of that along the beam, away from the surface.
    const Eigen::Vector3d d = s.sensor.direction.normalized();
    const Eigen::Vector3d p = s.sensor.origin;
    const double per_degree = -(kDeg * Eigen::Vector3d::UnitY().cross(p)).dot(d);
    EXPECT_GE(std::abs(per_degree), 1.0) << format_point_sensor(s.sensor);
    EXPECT_NEAR(s.sensitivity[3], per_degree, 1e-12);
    EXPECT_NEAR(d.y(), 0.0, 1e-12);  // beam square to the rotation axis
    EXPECT_NEAR(p.y(), 0.0, 1e-12);  // offset square to it and to the beam
    EXPECT_NEAR(p.dot(d), 0.0, 1e-9);
    EXPECT_NEAR(p.norm(), 100.0, 1e-9);
    EXPECT_FALSE(s.reference_signal.empty());
  }
  // The first one looks at s3's surface (−X), on the side s3 already stands (below the TCP).
  EXPECT_EQ(a.suggestions[0].reference_signal, "s3");
  EXPECT_TRUE(a.suggestions[0].sensor.direction.isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_LT(a.suggestions[0].sensor.origin.z(), 0.0);

  const Solution after = solve_with_sensor(trace, before, a.suggestions[0].sensor, plain());
  EXPECT_GT(after.r2[3], 0.99);
  EXPECT_TRUE(after.all_observable());
  EXPECT_NE(format_advice(advice, before.dofs).find("--sensor s_new:0,0,-100:-1,0,0:0.006"),
            std::string::npos)
      << format_advice(advice, before.dofs);
}

TEST(ObservabilityAdvice, WellObservableTraceGetsNone) {
  const std::vector<Dof> xyz = {Dof::X, Dof::Y, Dof::Z};
  const Solution s = solve(simulated_trace(xyz, fig4_sensors()), plain());
  ASSERT_TRUE(s.all_observable());
  const std::vector<ObservabilityAdvice> advice = advise_observability(s);
  EXPECT_TRUE(advice.empty());
  EXPECT_EQ(format_advice(advice, s.dofs), "");
}

TEST(ObservabilityAdvice, PredictedR2RisesOnlyForASensorThatSeesTheMissingDof) {
  const Trace trace = simulated_trace(kXyzb, fig4_sensors());
  const Solution before = solve(trace, plain());
  const PointSensor sees_b = sensor("s5", {100, 0, -100}, -Eigen::Vector3d::UnitX(), 0.006);
  const PointSensor blind = sensor("s5", {0, 0, 80}, -Eigen::Vector3d::UnitZ(), 0.006);
  const Solution with_b = solve_with_sensor(trace, before, sees_b, plain());
  const Solution with_blind = solve_with_sensor(trace, before, blind, plain());
  EXPECT_LT(before.r2[3], 0.9);
  EXPECT_GT(with_b.r2[3], 0.99);
  EXPECT_NEAR(with_blind.r2[3], before.r2[3], 0.02);
  EXPECT_TRUE(with_blind.dof_figures[3].poorly_observable);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_GT(with_b.r2[j], before.r2[j] - 1e-4) << j;
  }
  // The predicted column is the sensor's: its forward row is the kinematic one.
  EXPECT_NEAR(with_b.signal_figures.back().sensitivity[3], -100.0 * kDeg, 0.01);
}

TEST(ObservabilityAdvice, TwoDofsSeenOnlyTogetherAreOneMissingDirection) {
  // X and B reach the signals through one sensor alone (s3, 100 mm below the TCP): one reading
  // for two unknowns. X's R² stays high only because its range dwarfs B's; at min_r2 0.99 both
  // are flagged, and the advice is one direction of both.
  std::vector<PointSensor> sensors = fig4_sensors();
  sensors[2].origin = {100, -20, -100};
  const Trace trace = simulated_trace(kXyzb, sensors);
  SolveOptions strict = plain();
  strict.min_r2 = 0.99;
  const Solution before = solve(trace, strict);
  ASSERT_TRUE(before.dof_figures[0].poorly_observable) << before.r2.transpose();
  ASSERT_TRUE(before.dof_figures[3].poorly_observable);
  const std::vector<ObservabilityAdvice> advice = advise_observability(before);
  ASSERT_EQ(advice.size(), 1U);
  const ObservabilityAdvice& a = advice[0];
  // s3 reads X − 1.745 mm/deg · B: it cannot tell X = 1.745 mm per degree of B from nothing.
  const double x_per_b = a.dof == Dof::B ? a.direction[0] : 1.0 / a.direction[3];
  EXPECT_NEAR(x_per_b, 100.0 * kDeg, 0.05);
  EXPECT_NE(a.diagnosis.find("as they do to"), std::string::npos) << a.diagnosis;
  ASSERT_FALSE(a.suggestions.empty());
  EXPECT_GE(a.suggestions[0].response_snr, 3.0);
  const Solution after = solve_with_sensor(trace, before, a.suggestions[0].sensor, strict);
  EXPECT_TRUE(after.all_observable()) << after.r2.transpose();
}

TEST(PointSensor, ParsesAndFormatsTheSpec) {
  const PointSensor s = parse_point_sensor("s5:100,0,-100:-2,0,0:0.01");
  EXPECT_EQ(s.name, "s5");
  EXPECT_EQ(s.origin, Eigen::Vector3d(100, 0, -100));
  EXPECT_EQ(s.direction, Eigen::Vector3d(-1, 0, 0));  // normalised
  EXPECT_DOUBLE_EQ(s.noise_sigma, 0.01);
  EXPECT_EQ(format_point_sensor(s), "s5:100,0,-100:-1,0,0:0.01");
  EXPECT_DOUBLE_EQ(parse_point_sensor("t:1,2,3:0,0,1").noise_sigma, PointSensor{}.noise_sigma);
}

TEST(PointSensor, BadSpecsNameWhatIsWrong) {
  const auto message = [](const char* spec) {
    try {
      parse_point_sensor(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("s5:1,2:0,0,1").find("the origin '1,2' is not three numbers"),
            std::string::npos);
  EXPECT_NE(message("s5:1,2,3:0,0,x").find("the beam direction '0,0,x'"), std::string::npos);
  EXPECT_NE(message("s5:1,2,3:0,0,0").find("the beam direction is zero"), std::string::npos);
  EXPECT_NE(message("s5:1,2,3:0,0,1:-1").find("noise sigma '-1'"), std::string::npos);
  EXPECT_NE(message("s5:1,2,3:0,0,1:nan").find("noise sigma 'nan'"), std::string::npos);
  EXPECT_NE(message("bad name:1,2,3:0,0,1").find("the name 'bad name'"), std::string::npos);
  EXPECT_NE(message("s5:1,2,3").find("2 ':'-separated parts"), std::string::npos);
  EXPECT_NE(message("s5:1,2,3:0,0,1:1:2").find("5 ':'-separated parts"), std::string::npos);
  EXPECT_NE(message("s5:1,inf,3:0,0,1").find("the origin"), std::string::npos);
}

TEST(ObservabilityAdvice, BadInputIsRefused) {
  const Trace trace = simulated_trace(kXyzb, fig4_sensors());
  const Solution before = solve(trace, plain());
  AdviceOptions o;
  o.offset_mm = 0.0;
  EXPECT_THROW(advise_observability(before, o), std::invalid_argument);
  o = {};
  o.noise_sigma = -1.0;
  EXPECT_THROW(advise_observability(before, o), std::invalid_argument);
  Solution bare = before;
  bare.signal_figures.clear();
  EXPECT_THROW(advise_observability(bare), std::invalid_argument);
  // A sensor named like a signal of the trace.
  EXPECT_THROW(solve_with_sensor(trace, before, fig4_sensors()[0], plain()), std::invalid_argument);
}

}  // namespace
}  // namespace mpos
