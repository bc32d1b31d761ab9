#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mpos/training/file_error.hpp"
#include "mpos/training/linear_range_check.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

// Two DOFs, three signals; s2 (X at 1.0) clips at X = +3 mm.
Solution clipped_solution(bool linear_range_only = true) {
  const Eigen::MatrixXd dr = testing::training_moves(2, 400, 5.0);
  Eigen::MatrixXd g(2, 3);
  g << 0.1, 1.0, 0.3, 1.0, 0.05, 0.5;
  Eigen::MatrixXd ds = dr * g;
  ds.col(1) = ds.col(1).cwiseMin(3.0);
  SolveOptions o;
  o.linear_range_only = linear_range_only;
  return solve(testing::trace_from_deltas({Dof::X, Dof::Z}, dr, ds), o);
}

ModelProvenance provenance() {
  ModelProvenance p;
  p.source_trace = "traces/cell1.csv";
  p.created = "2026-12-13T09:00:00Z";
  return p;
}

std::string parse_error(const nlohmann::json& doc) {
  try {
    parse_model(doc.dump(), "model.json");
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelLinearRanges, AreWrittenAndReadBack) {
  const Solution s = clipped_solution();
  const Model m = parse_model(format_model(s, provenance()), "model.json");
  ASSERT_EQ(m.signal_linear_ranges.size(), 3U);
  const SignalLinearRange& s2 = m.signal_linear_ranges[1];
  EXPECT_EQ(s2.signal, "s2");
  EXPECT_TRUE(s2.max_cut);
  EXPECT_FALSE(s2.min_cut);
  // s2's nominal is 70 (trace_builder); linear from X = −5 to about +3.
  EXPECT_NEAR(s2.max, 73.0, 0.3);
  EXPECT_NEAR(s2.min, 70.0 - 5.0, 0.1);
  EXPECT_FALSE(m.signal_linear_ranges[0].max_cut);
}

TEST(ModelLinearRanges, AnOlderFileOrOneSolvedOnAllSamplesHasNone) {
  nlohmann::json doc = nlohmann::json::parse(format_model(clipped_solution(), provenance()));
  doc.erase("signal_linear_ranges");
  EXPECT_TRUE(parse_model(doc.dump(), "old.json").signal_linear_ranges.empty());
  ModelProvenance p = provenance();
  p.options.linear_range_only = false;
  const nlohmann::json all = nlohmann::json::parse(format_model(clipped_solution(false), p));
  EXPECT_FALSE(all.contains("signal_linear_ranges"));
  EXPECT_EQ(all["options"]["linear_range_only"], false);
}

TEST(ModelLinearRanges, AnUnboundedEndIsNull) {
  nlohmann::json doc = nlohmann::json::parse(format_model(clipped_solution(), provenance()));
  doc["signal_linear_ranges"][0]["min"] = nullptr;
  const Model m = parse_model(doc.dump(), "model.json");
  EXPECT_EQ(m.signal_linear_ranges[0].min, -std::numeric_limits<double>::infinity());
}

TEST(ModelLinearRanges, BadContentIsAnErrorNamingTheKey) {
  const nlohmann::json good = nlohmann::json::parse(format_model(clipped_solution(), provenance()));
  const auto with = [&](const nlohmann::json& value) {
    nlohmann::json doc = good;
    doc["signal_linear_ranges"] = value;
    return parse_error(doc);
  };
  EXPECT_NE(with(3).find("key 'signal_linear_ranges'"), std::string::npos) << with(3);
  EXPECT_NE(with(R"([{"signal": "s9", "min": 1, "max": 2}])"_json).find("'s9'"), std::string::npos);
  EXPECT_NE(with(R"([{"signal": "s1", "min": 3, "max": 2}])"_json).find("min is above max"),
            std::string::npos);
  EXPECT_NE(with(R"([{"signal": "s1", "min": "low", "max": 2}])"_json).find("'min'"),
            std::string::npos);
  EXPECT_NE(with(R"([{"signal": "s1"}, {"signal": "s1"}])"_json).find("twice"), std::string::npos);
  EXPECT_NE(with(R"([{"signal": "s1", "max_cut": 1}])"_json).find("'max_cut'"), std::string::npos);
  EXPECT_NE(with(R"([{"min": 1}])"_json).find("expected"), std::string::npos);
}

Model model_with_ranges() {
  Model m;
  m.signals = {"s1", "s2", "s3"};
  m.signal_linear_ranges = {{"s1", 10.0, 20.0, false, false}, {"s2", 30.0, 40.0, false, true}};
  return m;
}

TEST(OutsideLinearRange, NamesEachSignalOutsideItsIntervalAndWhichEnd) {
  const Model m = model_with_ranges();
  EXPECT_TRUE(outside_linear_range(m, Eigen::Vector3d(15.0, 35.0, 1e6)).empty());  // s3: none
  const auto v = outside_linear_range(m, Eigen::Vector3d(9.0, 41.0, 0.0));
  ASSERT_EQ(v.size(), 2U);
  EXPECT_EQ(v[0].signal, "s1");
  EXPECT_EQ(v[0].value, 9.0);
  EXPECT_FALSE(v[0].beyond_nonlinearity);  // the training's reach
  EXPECT_EQ(v[1].signal, "s2");
  EXPECT_TRUE(v[1].beyond_nonlinearity);  // the detected saturation
  EXPECT_EQ(v[1].range.max, 40.0);
  EXPECT_NE(describe(v[1]).find("s2 = 41.0000 is above its linear range 30.0000..40.0000"),
            std::string::npos)
      << describe(v[1]);
  EXPECT_NE(describe(v[0]).find("below"), std::string::npos);
}

TEST(OutsideLinearRange, AMarginWidensAndNaNIsNeverFlagged) {
  const Model m = model_with_ranges();
  EXPECT_TRUE(outside_linear_range(m, Eigen::Vector3d(9.5, 40.4, 0.0), 0.5).empty());
  EXPECT_EQ(outside_linear_range(m, Eigen::Vector3d(9.4, 35.0, 0.0), 0.5).size(), 1U);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(outside_linear_range(m, Eigen::Vector3d(nan, nan, nan)).empty());
  EXPECT_TRUE(outside_linear_range(Model{}, Eigen::VectorXd(0)).empty());
}

TEST(OutsideLinearRange, BadInputIsAnError) {
  const Model m = model_with_ranges();
  EXPECT_THROW(outside_linear_range(m, Eigen::Vector2d(1.0, 2.0)), std::invalid_argument);
  EXPECT_THROW(outside_linear_range(m, Eigen::Vector3d::Zero(), -1.0), std::invalid_argument);
}

TEST(OutsideLinearRange, WorksOnTheModelASolveWrites) {
  const Model m = parse_model(format_model(clipped_solution(), provenance()), "model.json");
  ASSERT_EQ(m.signal_linear_ranges.size(), 3U);
  EXPECT_TRUE(outside_linear_range(m, Eigen::Vector3d(50.0, 70.0, 90.0)).empty());  // nominal
  const auto v = outside_linear_range(m, Eigen::Vector3d(50.0, 74.0, 90.0));
  ASSERT_EQ(v.size(), 1U);
  EXPECT_EQ(v[0].signal, "s2");
  EXPECT_TRUE(v[0].beyond_nonlinearity);
}

}  // namespace
}  // namespace mpos
