// Publishing never waits: with nobody listening every write goes through; records beyond the
// IDL's bounds are refused and counted, not sent. (The stalled-subscriber cases are in
// test_cross_process.cpp.) Assertions are on counters, never on timing.

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <iostream>

#include "dds_common.hpp"
#include "mpos/telemetry/publisher.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using testing::test_config;

TEST(TelemetryNonBlocking, NoSubscriber10000PublishesOfEachTopic) {
  TelemetryConfig config = test_config(testing::kDomainNoSubscriber);
  config.reliable_cycles = true;  // the stricter case: reliable writers everywhere
  Publisher pub(config);
  EXPECT_EQ(pub.cycle_subscribers(), 0U);
  const StatusRecord status = testing::make_status();
  const LatencyRecord latency = testing::make_latency();
  const TrainingRecord training = testing::make_training();
  for (int i = 0; i < 10'000; ++i) {
    const auto u = static_cast<std::uint64_t>(i);
    EXPECT_TRUE(pub.publish_cycle(testing::make_cycle(u)));
    EXPECT_TRUE(pub.publish_status(status));
    EXPECT_TRUE(pub.publish_latency(latency));
    EXPECT_TRUE(pub.publish_fault(testing::make_fault(u)));
    if (i % 100 == 0) {
      EXPECT_TRUE(pub.publish_training(training));
    }
  }
  const PublisherCounters c = pub.counters();
  EXPECT_EQ(c.cycle, (TopicCounters{10'000, 0, 0}));
  EXPECT_EQ(c.status, (TopicCounters{10'000, 0, 0}));
  EXPECT_EQ(c.latency, (TopicCounters{10'000, 0, 0}));
  EXPECT_EQ(c.fault, (TopicCounters{10'000, 0, 0}));
  EXPECT_EQ(c.training, (TopicCounters{100, 0, 0}));
  EXPECT_EQ(c.drops(), 0U);
  EXPECT_EQ(c.last_error, 0);
}

TEST(TelemetryNonBlocking, RecordsBeyondTheBoundsAreCountedAsInvalid) {
  Publisher pub(test_config(testing::kDomainInvalidInput));
  CycleRecord cycle = testing::make_cycle(1);
  cycle.signals = kMaxSignals + 1;
  EXPECT_FALSE(pub.publish_cycle(cycle));

  StatusRecord status = testing::make_status();
  status.signals.resize(kMaxSignals + 1);
  EXPECT_FALSE(pub.publish_status(status));

  TrainingRecord training = testing::make_training();
  training.j.pop_back();  // no longer n × m
  EXPECT_FALSE(pub.publish_training(training));
  training = testing::make_training();
  training.dofs.resize(kMaxDofs + 1, "X");
  EXPECT_FALSE(pub.publish_training(training));

  LatencyRecord latency = testing::make_latency();
  latency.series.resize(kMaxLatencySeries + 1);
  EXPECT_FALSE(pub.publish_latency(latency));

  const PublisherCounters c = pub.counters();
  EXPECT_EQ(c.cycle, (TopicCounters{0, 0, 1}));
  EXPECT_EQ(c.status, (TopicCounters{0, 0, 1}));
  EXPECT_EQ(c.training, (TopicCounters{0, 0, 2}));
  EXPECT_EQ(c.latency, (TopicCounters{0, 0, 1}));
  EXPECT_EQ(c.drops(), 5U);

  // Valid records still go through afterwards.
  EXPECT_TRUE(pub.publish_cycle(testing::make_cycle(2)));
  EXPECT_EQ(pub.counters().cycle.written, 1U);
}

// A reliable keep-all reader in this process, limited to 4 samples, that never takes. Cyclone
// delivers to local readers inside dds_write; with the reader full, a reliable write would wait
// for room up to its max blocking time, which is 0: each such write fails at once with
// DDS_RETCODE_TIMEOUT and is counted.
TEST(TelemetryNonBlocking, FullLocalReaderMakesWritesFailAtOnceAndCounted) {
  TelemetryConfig config = test_config(testing::kDomainStallLocal);
  config.reliable_cycles = true;
  // Cyclone warns about every such write; keep the test's output readable.
  config.dds_config_xml =
      "<CycloneDDS><Domain><Tracing><Verbosity>severe</Verbosity></Tracing></Domain></CycloneDDS>";
  Publisher pub(config);
  const detail::Participant participant(config);
  detail::QosPtr sub_qos(dds_create_qos());
  dds_qset_partition1(sub_qos.get(), config.partition.c_str());
  const dds_entity_t subscriber =
      dds_create_subscriber(participant.handle(), sub_qos.get(), nullptr);
  ASSERT_GT(subscriber, 0);
  detail::QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(qos.get(), 4, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  for (const detail::Topic t : {detail::Topic::kCycle, detail::Topic::kStatus}) {
    ASSERT_GT(dds_create_reader(subscriber, participant.topic(t), qos.get(), nullptr), 0);
  }
  ASSERT_TRUE(testing::eventually(
      [&] { return pub.cycle_subscribers() >= 1 && pub.status_subscribers() >= 1; }));

  std::uint64_t cycle_false = 0;
  std::uint64_t status_false = 0;
  StatusRecord status = testing::make_status();
  for (int i = 0; i < 10'000; ++i) {
    if (!pub.publish_cycle(testing::make_cycle(static_cast<std::uint64_t>(i)))) {
      ++cycle_false;
    }
    status.t_ns = i;
    if (!pub.publish_status(status)) {
      ++status_false;
    }
  }
  const PublisherCounters c = pub.counters();
  EXPECT_EQ(c.cycle.written + c.cycle.failed, 10'000U);
  EXPECT_EQ(c.cycle.failed, cycle_false);
  EXPECT_EQ(c.status.written + c.status.failed, 10'000U);
  EXPECT_EQ(c.status.failed, status_false);
  EXPECT_GT(c.cycle.failed, 0U);
  EXPECT_EQ(c.last_error, DDS_RETCODE_TIMEOUT);
  std::cout << "cycles written " << c.cycle.written << " failed " << c.cycle.failed
            << "; statuses written " << c.status.written << " failed " << c.status.failed << "\n";
}

}  // namespace
}  // namespace mpos::telemetry
