// Every record type through a real DDS writer and reader in one process (a private domain on
// the loopback interface): what comes out is what went in.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mpos/telemetry/publisher.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using testing::eventually;
using testing::test_config;

TEST(TelemetryRoundTrip, CycleRecords) {
  const TelemetryConfig config = test_config(testing::kDomainRoundTripCycle);
  Publisher pub(config);
  Subscriber sub(config);
  ASSERT_TRUE(eventually([&] { return pub.cycle_subscribers() >= 1; }));

  std::vector<CycleRecord> sent;
  for (std::uint64_t i = 0; i < 20; ++i) {
    // 0, 1, 5 and all 64 signals.
    const std::uint32_t signals = i == 0 ? 0 : i == 1 ? 1 : i == 2 ? 64 : 5;
    sent.push_back(testing::make_cycle(i, signals));
    ASSERT_TRUE(pub.publish_cycle(sent.back()));
  }
  std::vector<CycleRecord> got;
  ASSERT_TRUE(eventually([&] {
    sub.take_cycles(got);
    return got.size() >= sent.size();
  }));
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i], sent[i]) << "cycle " << i;
  }
  EXPECT_EQ(pub.counters().cycle, (TopicCounters{20, 0, 0}));
}

TEST(TelemetryRoundTrip, StatusRecord) {
  const TelemetryConfig config = test_config(testing::kDomainRoundTripStatus);
  Publisher pub(config);
  Subscriber sub(config);
  StatusRecord got;
  EXPECT_FALSE(sub.latest_status(got));
  const StatusRecord sent = testing::make_status();
  ASSERT_TRUE(pub.publish_status(sent));
  ASSERT_TRUE(eventually([&] { return sub.latest_status(got); }));
  EXPECT_EQ(got, sent);
  // Kept across calls.
  StatusRecord again;
  ASSERT_TRUE(sub.latest_status(again));
  EXPECT_EQ(again, sent);
}

TEST(TelemetryRoundTrip, TrainingRecord) {
  const TelemetryConfig config = test_config(testing::kDomainRoundTripTraining);
  Publisher pub(config);
  Subscriber sub(config);
  const TrainingRecord sent = testing::make_training();
  ASSERT_TRUE(pub.publish_training(sent));
  TrainingRecord got;
  ASSERT_TRUE(eventually([&] { return sub.latest_training(got); }));
  EXPECT_EQ(got, sent);
}

TEST(TelemetryRoundTrip, LatencyRecord) {
  const TelemetryConfig config = test_config(testing::kDomainRoundTripLatency);
  Publisher pub(config);
  Subscriber sub(config);
  // Latency is volatile: only a reader that exists gets it (local readers match at once).
  const LatencyRecord sent = testing::make_latency();
  ASSERT_TRUE(pub.publish_latency(sent));
  LatencyRecord got;
  ASSERT_TRUE(eventually([&] { return sub.latest_latency(got); }));
  EXPECT_EQ(got, sent);
}

TEST(TelemetryRoundTrip, FaultRecords) {
  const TelemetryConfig config = test_config(testing::kDomainRoundTripFault);
  Publisher pub(config);
  Subscriber sub(config);
  std::vector<FaultRecord> sent;
  for (std::uint64_t i = 0; i < 5; ++i) {
    sent.push_back(testing::make_fault(i));
    ASSERT_TRUE(pub.publish_fault(sent.back()));
  }
  std::vector<FaultRecord> got;
  ASSERT_TRUE(eventually([&] {
    sub.take_faults(got);
    return got.size() >= sent.size();
  }));
  EXPECT_EQ(got, sent);
  // Taken means gone.
  std::vector<FaultRecord> more;
  EXPECT_EQ(sub.take_faults(more), 0U);
}

TEST(TelemetryRoundTrip, SubscriberTakesOnlyItsDaemon) {
  TelemetryConfig a = test_config(testing::kDomainDaemonFilter);
  a.daemon_id = "cell-a";
  TelemetryConfig b = a;
  b.daemon_id = "cell-b";
  TelemetryConfig any = a;
  any.daemon_id.clear();
  Publisher pub_a(a);
  Publisher pub_b(b);
  Subscriber sub_b(b);
  Subscriber sub_any(any);

  ASSERT_TRUE(pub_a.publish_status(testing::make_status(1)));
  ASSERT_TRUE(pub_b.publish_status(testing::make_status(2)));
  ASSERT_TRUE(pub_a.publish_fault(testing::make_fault(1)));
  ASSERT_TRUE(pub_b.publish_fault(testing::make_fault(2)));

  std::vector<FaultRecord> faults_b;
  std::vector<FaultRecord> faults_any;
  ASSERT_TRUE(eventually([&] {
    sub_b.take_faults(faults_b);
    sub_any.take_faults(faults_any);
    return faults_any.size() >= 2;
  }));
  ASSERT_EQ(faults_b.size(), 1U);
  EXPECT_EQ(faults_b[0].daemon, "cell-b");
  EXPECT_EQ(faults_b[0].ipoc, testing::make_fault(2).ipoc);

  StatusRecord status;
  ASSERT_TRUE(eventually([&] { return sub_b.latest_status(status); }));
  EXPECT_EQ(status.daemon, "cell-b");
  EXPECT_EQ(status.t_ns, 2);
}

TEST(TelemetryRoundTrip, LongNamesAreCutAtACharacterBoundary) {
  const TelemetryConfig config = test_config(testing::kDomainBoundsCut);
  Publisher pub(config);
  Subscriber sub(config);
  StatusRecord sent = testing::make_status();
  // 31 ASCII bytes and then a two-byte character that would end past the 32-byte bound.
  sent.signals[0].name = std::string(31, 'a') + "\xc3\xa9" + "tail";
  sent.fault_text = std::string(300, 'x');
  ASSERT_TRUE(pub.publish_status(sent));
  StatusRecord got;
  ASSERT_TRUE(eventually([&] { return sub.latest_status(got); }));
  EXPECT_EQ(got.signals[0].name, std::string(31, 'a'));
  EXPECT_EQ(got.fault_text, std::string(kMaxTextLength, 'x'));
}

TEST(TelemetryRoundTrip, DecimationPublishesEveryNthCycle) {
  TelemetryConfig config = test_config(testing::kDomainDecimation);
  config.cycle_decimation = 4;
  Publisher pub(config);
  Subscriber sub(config);
  ASSERT_TRUE(eventually([&] { return pub.cycle_subscribers() >= 1; }));
  for (std::uint64_t i = 0; i < 10; ++i) {
    ASSERT_TRUE(pub.publish_cycle(testing::make_cycle(i)));
  }
  std::vector<CycleRecord> got;
  ASSERT_TRUE(eventually([&] {
    sub.take_cycles(got);
    return got.size() >= 3;
  }));
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[0], testing::make_cycle(0));
  EXPECT_EQ(got[1], testing::make_cycle(4));
  EXPECT_EQ(got[2], testing::make_cycle(8));
  const PublisherCounters c = pub.counters();
  EXPECT_EQ(c.cycle.written, 3U);
  EXPECT_EQ(c.cycles_decimated, 7U);
}

}  // namespace
}  // namespace mpos::telemetry
