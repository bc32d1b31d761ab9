// telemetry_test_peer: the other process of the cross-process telemetry tests.
//
//   telemetry_test_peer MODE --domain D --partition P [--count N] [--out FILE] [--reliable]
//                       [--history H] [--timeout-ms T]
//
// Every mode prints "ready" on stdout once its readers are matched to the test's writers.
//   receive        takes N cycles (a Subscriber), writes them to FILE as CSV (CycleCsvWriter,
//                  default columns) and exits 0; 3 if fewer arrived within the timeout.
//   stall          a Subscriber (cycle history H) that never takes; exits when stdin closes.
//   stall-keepall  raw DDS readers of Cycle and Status, reliable, keep-all, at most 4 samples,
//                  that never take (so they stop acknowledging); exits when stdin closes.
// Exit 2: bad arguments or DDS failure (the reason on stderr).

#include <dds/dds.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds_common.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "mpos_telemetry.h"

namespace {

using mpos::telemetry::TelemetryConfig;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string mode;
  TelemetryConfig config;
  long count = 0;
  std::string out;
  long timeout_ms = 30'000;
};

Args parse(int argc, char** argv) {
  Args a;
  a.config.interface = "lo";
  a.config.daemon_id = "test-daemon";
  if (argc < 2) {
    throw std::runtime_error("usage: telemetry_test_peer MODE [options]");
  }
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string opt = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        throw std::runtime_error(opt + " needs a value");
      }
      return argv[++i];
    };
    if (opt == "--domain") {
      a.config.domain_id = static_cast<std::uint32_t>(std::stoul(value()));
    } else if (opt == "--partition") {
      a.config.partition = value();
    } else if (opt == "--count") {
      a.count = std::stol(value());
    } else if (opt == "--out") {
      a.out = value();
    } else if (opt == "--reliable") {
      a.config.reliable_cycles = true;
    } else if (opt == "--history") {
      a.config.cycle_history = std::stoi(value());
    } else if (opt == "--timeout-ms") {
      a.timeout_ms = std::stol(value());
    } else {
      throw std::runtime_error("unknown option " + opt);
    }
  }
  return a;
}

bool wait_until(const std::function<bool()>& done, long timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (Clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void ready() {
  std::cout << "ready\n" << std::flush;  // the test waits for this line
}

void wait_for_stdin_eof() {
  char c = 0;
  while (::read(STDIN_FILENO, &c, 1) > 0) {
  }
}

int receive(const Args& a) {
  mpos::telemetry::Subscriber sub(a.config);
  if (!wait_until([&] { return sub.cycle_publishers() >= 1; }, a.timeout_ms)) {
    std::cerr << "peer: no Cycle publisher matched\n";
    return 3;
  }
  ready();
  std::vector<mpos::telemetry::CycleRecord> got;
  const auto deadline = Clock::now() + std::chrono::milliseconds(a.timeout_ms);
  while (static_cast<long>(got.size()) < a.count && Clock::now() < deadline) {
    sub.wait(std::chrono::milliseconds(100));
    sub.take_cycles(got);
  }
  std::ofstream file(a.out);
  mpos::telemetry::CycleCsvWriter csv(file);
  for (const auto& r : got) {
    csv.write(r);
  }
  file.close();
  if (static_cast<long>(got.size()) != a.count) {
    std::cerr << "peer: received " << got.size() << " of " << a.count << " cycles\n";
    return 3;
  }
  return 0;
}

int stall(const Args& a) {
  mpos::telemetry::Subscriber sub(a.config);
  if (!wait_until([&] { return sub.cycle_publishers() >= 1 && sub.status_publishers() >= 1; },
                  a.timeout_ms)) {
    std::cerr << "peer: publishers not matched\n";
    return 3;
  }
  ready();
  wait_for_stdin_eof();
  return 0;
}

std::size_t matched(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  return dds_get_subscription_matched_status(reader, &st) == DDS_RETCODE_OK ? st.current_count : 0;
}

int stall_keepall(const Args& a) {
  namespace detail = mpos::telemetry::detail;
  const detail::Participant participant(a.config);
  detail::QosPtr sub_qos(dds_create_qos());
  dds_qset_partition1(sub_qos.get(), a.config.partition.c_str());
  const dds_entity_t subscriber =
      dds_create_subscriber(participant.handle(), sub_qos.get(), nullptr);
  detail::QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(qos.get(), 4, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  const dds_entity_t cycles =
      dds_create_reader(subscriber, participant.topic(detail::Topic::kCycle), qos.get(), nullptr);
  const dds_entity_t statuses =
      dds_create_reader(subscriber, participant.topic(detail::Topic::kStatus), qos.get(), nullptr);
  if (subscriber < 0 || cycles < 0 || statuses < 0) {
    std::cerr << "peer: creating the keep-all readers failed\n";
    return 2;
  }
  if (!wait_until([&] { return matched(cycles) >= 1 && matched(statuses) >= 1; }, a.timeout_ms)) {
    std::cerr << "peer: publishers not matched\n";
    return 3;
  }
  ready();
  wait_for_stdin_eof();
  // Exit without deleting the readers: Cyclone's delivery thread keeps retrying samples into a
  // full keep-all reader, and deleting the reader would wait for it.
  std::cout.flush();
  std::_Exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.mode == "receive") {
      return receive(a);
    }
    if (a.mode == "stall") {
      return stall(a);
    }
    if (a.mode == "stall-keepall") {
      return stall_keepall(a);
    }
    std::cerr << "peer: unknown mode " << a.mode << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "peer: " << e.what() << "\n";
    return 2;
  }
}
