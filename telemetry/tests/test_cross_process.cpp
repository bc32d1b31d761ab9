// The publisher here, a subscriber in another process (telemetry_test_peer): every cycle arrives
// exactly once and in order; a stalled subscriber never blocks the publisher.

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mpos/telemetry/publisher.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "peer_process.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using testing::eventually;
using testing::PeerProcess;
using testing::test_config;

std::vector<std::string> peer_args(const std::string& mode, const TelemetryConfig& c) {
  return {mode, "--domain", std::to_string(c.domain_id), "--partition", c.partition};
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

// Reliable Cycle QoS with a history that holds the whole run on both sides: nothing can be lost
// or overwritten, so the check is exact. A write that the writer refuses (its unacknowledged
// data above Cyclone's limit, DDS_RETCODE_TIMEOUT at once) is repeated by the test, never by the
// library.
TEST(TelemetryCrossProcess, PeerReceivesEveryCycleInOrderWithExactValues) {
  constexpr int kCount = 1000;
  TelemetryConfig config = test_config(testing::kDomainCrossProcess);
  config.reliable_cycles = true;
  config.cycle_history = kCount;
  const std::string out = ::testing::TempDir() + "mpos_telemetry_peer_" +
                          std::to_string(static_cast<long>(::getpid())) + ".csv";
  Publisher pub(config);

  std::vector<std::string> args = peer_args("receive", config);
  args.insert(args.end(), {"--count", std::to_string(kCount), "--out", out, "--reliable",
                           "--history", std::to_string(kCount)});
  PeerProcess peer(args);
  ASSERT_EQ(peer.read_line(std::chrono::seconds(30)), std::optional<std::string>("ready"));
  ASSERT_TRUE(eventually([&] { return pub.cycle_subscribers() >= 1; }));

  std::vector<CycleRecord> sent;
  std::uint64_t refused = 0;
  for (int i = 0; i < kCount; ++i) {
    // Vary the number of signals, 0 … 64.
    const auto u = static_cast<std::uint64_t>(i);
    sent.push_back(testing::make_cycle(u, static_cast<std::uint32_t>(u % (kMaxSignals + 1))));
    int attempts = 0;
    while (!pub.publish_cycle(sent.back())) {
      ++refused;
      ASSERT_LT(++attempts, 5000) << "the writer refused cycle " << i << " for 5 s";
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ASSERT_TRUE(peer.wait_exit(std::chrono::seconds(60)));
  EXPECT_EQ(peer.exit_code(), 0);

  const PublisherCounters c = pub.counters();
  EXPECT_EQ(c.cycle.written, static_cast<std::uint64_t>(kCount));
  EXPECT_EQ(c.cycle.failed, refused);
  EXPECT_EQ(c.cycle.invalid, 0U);

  // The peer wrote what it received as CSV (shortest round-trip numbers): the same file made
  // here from what was sent means the same count, order and values.
  std::ostringstream expected_text;
  CycleCsvWriter expected(expected_text);
  for (const CycleRecord& r : sent) {
    expected.write(r);
  }
  std::vector<std::string> expected_lines;
  std::istringstream lines_in(expected_text.str());
  for (std::string line; std::getline(lines_in, line);) {
    expected_lines.push_back(line);
  }
  const std::vector<std::string> got = read_lines(out);
  ASSERT_EQ(got.size(), expected_lines.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i], expected_lines[i]) << "line " << i;
  }
  std::remove(out.c_str());
}

struct StallResult {
  std::uint64_t cycle_false = 0;
  std::uint64_t status_false = 0;
};

StallResult publish_10000_each(Publisher& pub) {
  StallResult r;
  StatusRecord status = testing::make_status();
  for (int i = 0; i < 10'000; ++i) {
    if (!pub.publish_cycle(testing::make_cycle(static_cast<std::uint64_t>(i)))) {
      ++r.cycle_false;
    }
    status.t_ns = i;
    if (!pub.publish_status(status)) {
      ++r.status_false;
    }
  }
  return r;
}

void expect_counters_match(const PublisherCounters& c, const StallResult& r) {
  EXPECT_EQ(c.cycle.written + c.cycle.failed, 10'000U);
  EXPECT_EQ(c.cycle.failed, r.cycle_false);
  EXPECT_EQ(c.cycle.invalid, 0U);
  EXPECT_EQ(c.status.written + c.status.failed, 10'000U);
  EXPECT_EQ(c.status.failed, r.status_false);
  EXPECT_EQ(c.status.invalid, 0U);
  EXPECT_EQ(c.drops(), r.cycle_false + r.status_false);
  if (c.drops() > 0) {
    EXPECT_EQ(c.last_error, DDS_RETCODE_TIMEOUT);
  }
  std::cout << "cycles written " << c.cycle.written << " failed " << c.cycle.failed
            << "; statuses written " << c.status.written << " failed " << c.status.failed << "\n";
}

// A subscriber that never takes, with a history of 1: it keeps acknowledging (the newest sample
// replaces the one before), so the publisher is never held back.
TEST(TelemetryCrossProcess, StalledKeepLastSubscriberNeverBlocksThePublisher) {
  TelemetryConfig config = test_config(testing::kDomainStallKeepLast);
  config.reliable_cycles = true;
  Publisher pub(config);
  std::vector<std::string> args = peer_args("stall", config);
  args.insert(args.end(), {"--reliable", "--history", "1"});
  PeerProcess peer(args);
  ASSERT_EQ(peer.read_line(std::chrono::seconds(30)), std::optional<std::string>("ready"));
  ASSERT_TRUE(
      eventually([&] { return pub.cycle_subscribers() >= 1 && pub.status_subscribers() >= 1; }));

  const StallResult r = publish_10000_each(pub);
  expect_counters_match(pub.counters(), r);
  peer.close_stdin();
  ASSERT_TRUE(peer.wait_exit(std::chrono::seconds(30)));
  EXPECT_EQ(peer.exit_code(), 0);
}

// Reliable keep-all readers limited to 4 samples that never take, in another process, against
// a Cycle writer whose history could hold the whole run. Cyclone 0.10 goes on acknowledging the
// remote samples it cannot store (its delivery thread retries them), so the writers are not
// throttled; whatever happens, the publisher goes on and counts. (The writer that does refuse
// is in test_nonblocking.cpp: a full keep-all reader in the same process.)
TEST(TelemetryCrossProcess, StalledKeepAllSubscriberNeverBlocksThePublisher) {
  TelemetryConfig config = test_config(testing::kDomainStallKeepAll);
  config.reliable_cycles = true;
  config.cycle_history = 10'000;
  Publisher pub(config);
  PeerProcess peer(peer_args("stall-keepall", config));
  ASSERT_EQ(peer.read_line(std::chrono::seconds(30)), std::optional<std::string>("ready"));
  ASSERT_TRUE(
      eventually([&] { return pub.cycle_subscribers() >= 1 && pub.status_subscribers() >= 1; }));

  const StallResult r = publish_10000_each(pub);
  expect_counters_match(pub.counters(), r);
  peer.close_stdin();
  ASSERT_TRUE(peer.wait_exit(std::chrono::seconds(30)));
  EXPECT_EQ(peer.exit_code(), 0);
}

}  // namespace
}  // namespace mpos::telemetry
