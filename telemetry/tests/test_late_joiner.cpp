// Status, TrainingResult and FaultEvent are transient-local: a subscriber that starts after the
// publisher wrote still gets the last Status and TrainingResult and the recent faults.

#include <gtest/gtest.h>

#include <vector>

#include "mpos/telemetry/publisher.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using testing::eventually;
using testing::test_config;

TEST(TelemetryLateJoiner, GetsTheLastStatus) {
  const TelemetryConfig config = test_config(testing::kDomainLateStatus);
  Publisher pub(config);
  for (std::int64_t t = 1; t <= 5; ++t) {
    ASSERT_TRUE(pub.publish_status(testing::make_status(t)));
  }
  Subscriber late(config);  // after the last write
  StatusRecord got;
  ASSERT_TRUE(eventually([&] { return late.latest_status(got); }));
  EXPECT_EQ(got, testing::make_status(5));
}

TEST(TelemetryLateJoiner, GetsTheLastTrainingResult) {
  const TelemetryConfig config = test_config(testing::kDomainLateTraining);
  Publisher pub(config);
  TrainingRecord first = testing::make_training();
  first.t_ns = 1;
  ASSERT_TRUE(pub.publish_training(first));
  ASSERT_TRUE(pub.publish_training(testing::make_training()));
  Subscriber late(config);
  TrainingRecord got;
  ASSERT_TRUE(eventually([&] { return late.latest_training(got); }));
  EXPECT_EQ(got, testing::make_training());
}

TEST(TelemetryLateJoiner, GetsTheLast64Faults) {
  const TelemetryConfig config = test_config(testing::kDomainLateFaults);
  Publisher pub(config);
  for (std::uint64_t i = 0; i < 100; ++i) {
    ASSERT_TRUE(pub.publish_fault(testing::make_fault(i)));
  }
  Subscriber late(config);
  std::vector<FaultRecord> got;
  ASSERT_TRUE(eventually([&] {
    late.take_faults(got);
    return got.size() >= 64;
  }));
  ASSERT_EQ(got.size(), 64U);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k], testing::make_fault(36 + k)) << "fault " << k;
  }
}

}  // namespace
}  // namespace mpos::telemetry
