// `mpos monitor --once` and `mpos record` against a telemetry Publisher in this process, over DDS
// on lo. Each test has its own domain (80-89) and a partition named after this process, so
// parallel runs do not see each other.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_support.hpp"
#include "mpos/telemetry/config.hpp"
#include "mpos/telemetry/publisher.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "mpos/telemetry/records.hpp"
#include "test_lease.hpp"

namespace mpos::cli::testing {
namespace {

using telemetry::CycleRecord;
using telemetry::FaultRecord;
using telemetry::Publisher;
using telemetry::StatusRecord;

// What each test uses a DDS domain for; config() and dds_args() lease a free id for each
// (tests/support/test_lease.hpp).
enum Domain : std::uint32_t {
  kDomainMonitorNobody = 80,
  kDomainRecord = 81,
  kDomainMonitorOnce = 82,
  kDomainRecordSigint = 83,
  kDomainRecordSameFile = 84,
};

const std::string kDaemon = "cli-test";

std::string partition() { return "mpos-cli-test-" + std::to_string(static_cast<long>(::getpid())); }

telemetry::TelemetryConfig config(Domain purpose) {
  telemetry::TelemetryConfig c;
  c.domain_id = mpos::test::domain_for(static_cast<int>(purpose));
  c.interface = "lo";
  c.partition = partition();
  c.daemon_id = kDaemon;
  return c;
}

std::vector<std::string> dds_args(Domain purpose) {
  return {"--domain",    std::to_string(mpos::test::domain_for(static_cast<int>(purpose))),
          "--interface", "lo",
          "--partition", partition(),
          "--daemon",    kDaemon};
}

bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

StatusRecord status() {
  StatusRecord s;
  s.t_ns = 1'000;
  s.state = 1;
  s.state_name = "positioning";
  s.model_id = "cell4-test-model";
  s.model_version = 3;
  s.signal_mask = 0b11111;
  double value = 0.0;
  for (const char* name : {"s1", "s2", "s3", "s4", "s5"}) {
    value += 0.5;
    s.signals.push_back({name, value, 0});
  }
  s.robot_connected = true;
  return s;
}

CycleRecord cycle(std::uint64_t i) {
  CycleRecord c;
  c.ipoc = 9'000'000 + i;
  c.t_ns = 40'000'000'000 + static_cast<std::int64_t>(i) * 4'000'000;
  c.packet_received_ns = c.t_ns - 123'457;
  c.answer_sent_ns = c.t_ns + 17'001;
  c.signals = 5;
  for (std::uint32_t k = 0; k < 5; ++k) {
    c.delta_s[k] = 1.0 / 3.0 - 0.01 * k + 1e-6 * static_cast<double>(i);
    c.validity[k] = static_cast<std::uint8_t>((i + k) % 3 == 0 ? 1 : 0);
  }
  for (std::size_t j = 0; j < kMaxDofs; ++j) {
    c.delta_r[j] = 0.003 * static_cast<double>(j + 1) - 1e-5 * static_cast<double>(i);
    c.correction_sent[j] = 0.2 * c.delta_r[j];
    c.offset[j] = 0.1 * static_cast<double>(j) + 1e-7 * static_cast<double>(i);
  }
  c.state = 1;
  c.model_variant = static_cast<std::uint8_t>(i % 2);
  return c;
}

TEST(Monitor, OnceWithNoPublisherExits1WithinItsTimeout) {
  const TempDir dir;
  std::vector<std::string> args{"monitor", "--once", "--timeout", "2"};
  for (const std::string& a : dds_args(kDomainMonitorNobody)) {
    args.push_back(a);
  }
  const RunResult r = run_mpos(args, dir.path(), std::chrono::seconds(20));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_GE(r.seconds, 1.9);
  EXPECT_LT(r.seconds, 8.0);  // the 2 s timeout, plus starting DDS
  EXPECT_NE(r.err.find("no status received within 2 s"), std::string::npos) << r.err;
  EXPECT_NE(
      r.err.find("DDS domain " + std::to_string(mpos::test::domain_for(kDomainMonitorNobody))),
      std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Monitor, OncePrintsOnePlainFrameOfThePublishedStatus) {
  const TempDir dir;
  Publisher pub(config(kDomainMonitorOnce));
  ASSERT_TRUE(pub.publish_status(status()));
  std::vector<std::string> args{"monitor", "--once", "--timeout", "10", "--width", "100"};
  for (const std::string& a : dds_args(kDomainMonitorOnce)) {
    args.push_back(a);
  }
  MposProcess p(args, dir / "out.txt", dir / "err.txt");
  // Cycles while the monitor runs (volatile: only those after it matched reach it).
  std::atomic<bool> done{false};
  std::thread cycles([&] {
    for (std::uint64_t i = 0; !done; ++i) {
      pub.publish_cycle(cycle(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  });
  const int code = p.wait(std::chrono::seconds(30));
  done = true;
  cycles.join();
  const std::string out = p.out();
  ASSERT_EQ(code, 0) << p.err();
  EXPECT_NE(out.find("positioning"), std::string::npos) << out;
  EXPECT_NE(out.find("cell4-test-model"), std::string::npos) << out;
  EXPECT_NE(out.find("s5"), std::string::npos) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << "terminal control codes in --once output";
  for (const std::string& line : read_lines(dir / "out.txt")) {
    EXPECT_LE(line.size(), 100U) << line;
  }
}

// N cycles published (reliable) while `mpos record --seconds 2` runs must all be in the CSV, in
// order, with exact values (the same text the record_csv writer makes of what was sent); the
// fault events likewise.
TEST(Record, TakesEveryPublishedCycleInOrder) {
  constexpr std::uint64_t kCycles = 300;
  const TempDir dir;
  telemetry::TelemetryConfig pub_config = config(kDomainRecord);
  pub_config.reliable_cycles = true;
  pub_config.cycle_history = 1024;
  Publisher pub(pub_config);
  ASSERT_TRUE(pub.publish_status(status()));

  std::vector<std::string> args{"record",
                                "--seconds",
                                "2",
                                "--out",
                                (dir / "cycles.csv").string(),
                                "--faults",
                                (dir / "faults.csv").string()};
  for (const std::string& a : dds_args(kDomainRecord)) {
    args.push_back(a);
  }
  MposProcess p(args, dir / "out.txt", dir / "err.txt");
  ASSERT_TRUE(eventually(
      [&] {
        return pub.cycle_subscribers() >= 1 && pub.status_subscribers() >= 1 &&
               p.err().find("cycle publisher matched") != std::string::npos;
      },
      std::chrono::milliseconds(1500)))
      << "mpos record did not match within 1.5 s: " << p.err();

  std::vector<CycleRecord> sent;
  for (std::uint64_t i = 0; i < kCycles; ++i) {
    sent.push_back(cycle(i));
    // A reliable write the writer refuses (history full of unacknowledged cycles) is repeated.
    ASSERT_TRUE(
        eventually([&] { return pub.publish_cycle(sent.back()); }, std::chrono::milliseconds(500)));
  }
  std::vector<FaultRecord> faults;
  for (std::uint64_t i = 0; i < 3; ++i) {
    FaultRecord f;
    f.t_ns = sent[100 * i].t_ns;
    f.ipoc = sent[100 * i].ipoc;
    f.code = static_cast<std::uint32_t>(2 + i);
    f.detail = i;
    f.text = "fault " + std::to_string(i) + ", with a comma";
    ASSERT_TRUE(pub.publish_fault(f));
    f.daemon = kDaemon;  // set on receipt
    faults.push_back(f);
  }

  ASSERT_EQ(p.wait(std::chrono::seconds(20)), 0) << p.err();
  EXPECT_NE(p.out().find(std::to_string(kCycles) + " cycles, 5 signal columns"), std::string::npos)
      << p.out();
  EXPECT_NE(p.out().find("3 fault events"), std::string::npos) << p.out();

  const std::vector<std::string> lines = read_lines(dir / "cycles.csv");
  ASSERT_EQ(lines.size(), kCycles + 1) << p.err();
  EXPECT_EQ(lines[0], telemetry::cycle_csv_header({"s1", "s2", "s3", "s4", "s5"}));
  for (std::uint64_t i = 0; i < kCycles; ++i) {
    ASSERT_EQ(lines[i + 1], telemetry::cycle_csv_row(sent[i], 5)) << "row " << i;
  }
  const std::vector<std::string> fault_lines = read_lines(dir / "faults.csv");
  ASSERT_EQ(fault_lines.size(), faults.size() + 1);
  EXPECT_EQ(fault_lines[0], telemetry::fault_csv_header());
  for (std::size_t i = 0; i < faults.size(); ++i) {
    EXPECT_EQ(fault_lines[i + 1], telemetry::fault_csv_row(faults[i]));
  }
  EXPECT_TRUE(hidden_files(dir.path()).empty());
}

// Ctrl-C ends a recording without --seconds, and the file is still written whole.
TEST(Record, SigintEndsTheRecordingAndWritesTheFile) {
  const TempDir dir;
  std::vector<std::string> args{"record", "--out", (dir / "cycles.csv").string(), "--signals",
                                "a,b"};
  for (const std::string& a : dds_args(kDomainRecordSigint)) {
    args.push_back(a);
  }
  MposProcess p(args, dir / "out.txt", dir / "err.txt");
  ASSERT_TRUE(eventually([&] { return p.err().find("Ctrl-C stops") != std::string::npos; },
                         std::chrono::seconds(10)))
      << p.err();
  p.signal(SIGINT);
  ASSERT_EQ(p.wait(std::chrono::seconds(10)), 0) << p.err();
  EXPECT_NE(p.out().find("0 cycles, 2 signal columns"), std::string::npos) << p.out();
  EXPECT_NE(p.err().find("no cycles received"), std::string::npos) << p.err();
  const std::vector<std::string> lines = read_lines(dir / "cycles.csv");
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0], telemetry::cycle_csv_header({"a", "b"}));
  EXPECT_TRUE(hidden_files(dir.path()).empty());
}

// --out and --faults naming one file: one recording would be renamed over the other.
TEST(Record, OutAndFaultsNamingOneFileExits2) {
  const TempDir dir;
  std::vector<std::string> args{"record",
                                "--seconds",
                                "0.5",
                                "--out",
                                (dir / "run.csv").string(),
                                "--faults",
                                (dir / "." / "run.csv").string()};
  for (const std::string& a : dds_args(kDomainRecordSameFile)) {
    args.push_back(a);
  }
  const RunResult r = run_mpos(args, dir.path(), std::chrono::seconds(20));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run.csv"));
}

}  // namespace
}  // namespace mpos::cli::testing
