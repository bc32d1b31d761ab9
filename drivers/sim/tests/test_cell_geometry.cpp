#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "mpos/sim/cell_geometry.hpp"

namespace mpos::sim {
namespace {

const Eigen::Vector3d kSize{10.0, 20.0, 30.0};

TEST(RayBox, HitsTheNearFace) {
  // From x = +5 looking along −x at the face x = 0.
  EXPECT_DOUBLE_EQ(ray_box_distance({5.0, -10.0, -15.0}, {-1.0, 0.0, 0.0}, kSize), 5.0);
  // From below looking up at the face z = −30.
  EXPECT_DOUBLE_EQ(ray_box_distance({-5.0, -10.0, -40.0}, {0.0, 0.0, 1.0}, kSize), 10.0);
}

TEST(RayBox, OblightBeamsTravelFurther) {
  const Eigen::Vector3d dir = Eigen::Vector3d(-1.0, -1.0, 0.0).normalized();
  EXPECT_NEAR(ray_box_distance({5.0, -5.0, -15.0}, dir, kSize), 5.0 * std::sqrt(2.0), 1e-12);
}

TEST(RayBox, MissesGiveNaN) {
  EXPECT_TRUE(std::isnan(ray_box_distance({5.0, 5.0, -15.0}, {-1.0, 0.0, 0.0}, kSize)));
  EXPECT_TRUE(std::isnan(ray_box_distance({5.0, -10.0, -15.0}, {1.0, 0.0, 0.0}, kSize)));
  EXPECT_TRUE(std::isnan(ray_box_distance({-5.0, -10.0, -15.0}, {-1.0, 0.0, 0.0}, kSize)));
}

TEST(PaperCell, SeesTheBoxAtTheNominalPose) {
  const CellGeometry cell = CellGeometry::paper_fig4();
  const Eigen::VectorXd s = cell.ideal_readings(cell.nominal_tool_pose);
  ASSERT_EQ(s.size(), 4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(s[i])) << i;
    EXPECT_GT(s[i], 40.0);
    EXPECT_LT(s[i], 100.0);
  }
}

TEST(PaperCell, EveryDistanceGrowsWhenTheRobotMovesPositive) {
  // The sign convention the paper states for Fig. 4 (section 4.2).
  const CellGeometry cell = CellGeometry::paper_fig4();
  const Eigen::VectorXd s0 = cell.ideal_readings(cell.nominal_tool_pose);
  const auto moved = [&](Dof d, double by) {
    PoseVector p = cell.nominal_tool_pose;
    p[static_cast<Eigen::Index>(d)] += by;
    return (cell.ideal_readings(p) - s0).eval();
  };
  const Eigen::VectorXd dx = moved(Dof::X, 1.0);
  const Eigen::VectorXd dy = moved(Dof::Y, 1.0);
  const Eigen::VectorXd dz = moved(Dof::Z, 1.0);
  EXPECT_GT(dx[2], 0.95);         // s3 sees X
  EXPECT_GT(dy[0], 0.95);         // s1 sees Y
  EXPECT_GT(dy[3], 0.95);         // s4 sees Y too
  EXPECT_GT(dz[1], 0.95);         // s2 sees Z
  EXPECT_NEAR(dx[0], 0.1, 0.02);  // the box's turn about Z: s1 sees a tenth of X
  EXPECT_NEAR(dy[2], -0.1, 0.02);
}

TEST(PaperCell, RotationAboutYIsHardlySeen) {
  // Paper eq. 17: B is nearly unobservable with this sensor tree.
  const CellGeometry cell = CellGeometry::paper_fig4();
  const Eigen::VectorXd s0 = cell.ideal_readings(cell.nominal_tool_pose);
  PoseVector p = cell.nominal_tool_pose;
  p[static_cast<Eigen::Index>(Dof::B)] += 0.5;
  EXPECT_LT((cell.ideal_readings(p) - s0).cwiseAbs().maxCoeff(), 0.05);
  PoseVector q = cell.nominal_tool_pose;
  q[static_cast<Eigen::Index>(Dof::A)] += 0.5;  // but A turns s1 and s4 apart
  const Eigen::VectorXd da = cell.ideal_readings(q) - s0;
  EXPECT_GT(std::abs(da[3] - da[0]), 0.5);
}

TEST(PaperCell, OutOfRangeReadsNaN) {
  CellGeometry cell = CellGeometry::paper_fig4();
  PoseVector far = cell.nominal_tool_pose;
  far[1] += 200.0;  // beyond every sensor's range
  const Eigen::VectorXd s = cell.ideal_readings(far);
  EXPECT_TRUE(std::isnan(s[0]));
  EXPECT_TRUE(std::isnan(s[3]));
}

TEST(DistanceSensorOutput, IsTheDistanceUpToTheSaturationThenBendsBelowItsCeiling) {
  DistanceSensor s;
  EXPECT_DOUBLE_EQ(s.output(123.4), 123.4);  // ideal by default
  s.saturation_start = 50.0;
  s.saturation_width = 2.0;
  EXPECT_DOUBLE_EQ(s.output(49.0), 49.0);
  EXPECT_DOUBLE_EQ(s.output(50.0), 50.0);
  EXPECT_NEAR(s.output(50.1), 50.1 - 0.01 / 4.0, 1e-4);  // about u²/(2·width) below
  EXPECT_LT(s.output(80.0), 52.0);
  EXPECT_GT(s.output(80.0), s.output(60.0));
  s.saturation_width = 0.0;  // a hard clip
  EXPECT_DOUBLE_EQ(s.output(55.0), 50.0);
}

PoseVector moved_along_x(const CellGeometry& cell, double by) {
  PoseVector p = cell.nominal_tool_pose;
  p[0] += by;
  return p;
}

TEST(NonLinearCells, SaturatingS3BendsAboveXPlus2point5AndMatchesFig4Below) {
  const CellGeometry fig4 = CellGeometry::paper_fig4();
  const CellGeometry cell = CellGeometry::saturating_sensor();
  for (double x = -5.0; x <= 2.45; x += 0.5) {
    EXPECT_EQ(cell.ideal_readings(moved_along_x(cell, x)),
              fig4.ideal_readings(moved_along_x(fig4, x)))
        << x;
  }
  const double at_knee = cell.ideal_readings(moved_along_x(cell, 2.5))[2];
  const double beyond = cell.ideal_readings(moved_along_x(cell, 5.0))[2];
  EXPECT_NEAR(at_knee, fig4.ideal_readings(moved_along_x(fig4, 2.5))[2], 1e-9);
  EXPECT_LT(beyond - at_knee, 1.0);  // a linear s3 would have grown by 2.5 mm
  EXPECT_GT(beyond - at_knee, 0.8);
}

TEST(NonLinearCells, EdgeS1KinksAtXPlus2point5) {
  const CellGeometry cell = CellGeometry::edge_sensor();
  const auto slope = [&](double x) {
    return (cell.ideal_readings(moved_along_x(cell, x + 0.01))[0] -
            cell.ideal_readings(moved_along_x(cell, x))[0]) /
           0.01;
  };
  EXPECT_NEAR(slope(-4.0), 0.1, 0.02);
  EXPECT_NEAR(slope(2.45), 0.1, 0.02);
  EXPECT_GT(slope(2.56), 5.0);
  EXPECT_GT(slope(4.5), 5.0);
  // Y, Z and the other sensors are the paper cell's.
  const CellGeometry fig4 = CellGeometry::paper_fig4();
  EXPECT_EQ(cell.ideal_readings(cell.nominal_tool_pose).tail(3),
            fig4.ideal_readings(fig4.nominal_tool_pose).tail(3));
}

TEST(NonLinearCells, AreChosenByName) {
  EXPECT_EQ(CellGeometry::by_name("fig4").sensors[2].saturation_start,
            CellGeometry::paper_fig4().sensors[2].saturation_start);
  EXPECT_TRUE(std::isfinite(CellGeometry::by_name("saturating").sensors[2].saturation_start));
  EXPECT_EQ(CellGeometry::by_name("edge").sensors[0].origin,
            CellGeometry::edge_sensor().sensors[0].origin);
  try {
    CellGeometry::by_name("fig5");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fig5'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("saturating"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpos::sim
