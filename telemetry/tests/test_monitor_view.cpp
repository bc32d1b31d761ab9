// The `mpos monitor` frame: ANSI framing, a bar per DOF against its tolerance, signals,
// latency and counters, and no line wider than asked.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "mpos/telemetry/monitor_view.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The frame's lines without the ANSI sequences.
std::vector<std::string> lines_of(const std::string& frame) {
  std::string plain;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame[i] == '\x1b') {
      i += 2;  // ESC [ X
      continue;
    }
    plain += frame[i];
  }
  std::vector<std::string> lines;
  std::istringstream in(plain);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

std::string line_with(const std::vector<std::string>& lines, const std::string& start) {
  for (const std::string& l : lines) {
    if (l.rfind(start, 0) == 0) {
      return l;
    }
  }
  return "(no line starting with '" + start + "')";
}

std::vector<CycleRecord> cycles_with_dr(double x, double b) {
  std::vector<CycleRecord> cycles(3, testing::make_cycle(1, 4));
  for (CycleRecord& c : cycles) {
    c.delta_r = {0.001, 0.0, 0.0, 0.0, 0.0, 0.0};
    c.model_variant = 0;
  }
  cycles.back().delta_r = {x, -0.02, 0.0, 0.0, b, -1.0};
  cycles.back().model_variant = 3;  // without signal 2
  cycles.back().ipoc = 4242;
  return cycles;
}

TEST(TelemetryMonitor, FrameIsAnsiFramed) {
  const std::string f = render_monitor(testing::make_status(), nullptr, {}, 0.05, 0.05, 80);
  EXPECT_EQ(f.rfind("\x1b[H", 0), 0U);
  EXPECT_EQ(f.substr(f.size() - 3), "\x1b[J");
  EXPECT_THAT(f, HasSubstr("\x1b[K\n"));
}

TEST(TelemetryMonitor, ShowsDaemonModelSignalsLatencyAndCounters) {
  const LatencyRecord latency = testing::make_latency();
  const std::string f =
      render_monitor(testing::make_status(), &latency, cycles_with_dr(0.01, 0.2), 0.05, 0.1, 100);
  const std::vector<std::string> lines = lines_of(f);
  EXPECT_THAT(lines[0], HasSubstr("daemon test-daemon"));
  EXPECT_THAT(lines[0], HasSubstr("state tracking"));
  EXPECT_THAT(lines[0], HasSubstr("robot connected"));
  EXPECT_THAT(lines[1], HasSubstr("fault: 3 detail 1"));
  EXPECT_THAT(lines[1], HasSubstr("signal s2 invalid: timeout"));
  EXPECT_THAT(lines[2], HasSubstr("model cell4-2024-05-01 v7"));
  EXPECT_THAT(lines[2], HasSubstr("without cam_x"));
  EXPECT_THAT(lines[2], HasSubstr("ipoc 4242"));

  EXPECT_THAT(line_with(lines, "  laser_left"), HasSubstr("valid"));
  EXPECT_THAT(line_with(lines, "  laser_left"), HasSubstr("in model"));
  EXPECT_THAT(line_with(lines, "  cam_x"), HasSubstr("timeout"));
  EXPECT_THAT(line_with(lines, "  cam_x"), HasSubstr("unused"));  // mask 0b1011

  const std::string answer = line_with(lines, "  answer");
  EXPECT_THAT(answer, HasSubstr("250"));
  EXPECT_THAT(answer, HasSubstr("12.0"));
  EXPECT_THAT(answer, HasSubstr("48.0"));
  EXPECT_THAT(answer, HasSubstr("90.1"));
  EXPECT_THAT(f, HasSubstr("acquisition_jitter"));

  EXPECT_THAT(f, HasSubstr("packets 1000"));
  EXPECT_THAT(f, HasSubstr("telemetry_drops 11"));
  EXPECT_THAT(f, HasSubstr("compute_overruns 9"));
}

TEST(TelemetryMonitor, DofBarsShowDeltaRAgainstTolerance) {
  // X +0.01 within 0.05 mm; Y -0.02 within; B 0.2 deg beyond 2 × 0.1 deg: off the scale; C -1
  // beyond to the left.
  const std::vector<std::string> lines = lines_of(
      render_monitor(testing::make_status(), nullptr, cycles_with_dr(0.01, 0.25), 0.05, 0.1, 100));
  const std::string x = line_with(lines, "  X ");
  EXPECT_THAT(x, HasSubstr("+0.01000 mm"));
  EXPECT_THAT(x, HasSubstr("max   0.01000"));
  EXPECT_THAT(x, HasSubstr("|="));
  EXPECT_THAT(x, Not(HasSubstr("#")));
  EXPECT_EQ(x.substr(x.size() - 3), " ok");

  const std::string y = line_with(lines, "  Y ");
  EXPECT_THAT(y, HasSubstr("=|"));
  EXPECT_EQ(y.substr(y.size() - 3), " ok");

  const std::string b = line_with(lines, "  B ");
  EXPECT_THAT(b, HasSubstr("deg"));
  EXPECT_THAT(b, HasSubstr("|####"));
  EXPECT_THAT(b, HasSubstr("#>]"));
  EXPECT_EQ(b.substr(b.size() - 4), " OUT");

  const std::string c = line_with(lines, "  C ");
  EXPECT_THAT(c, HasSubstr("[<#"));
  EXPECT_EQ(c.substr(c.size() - 4), " OUT");

  // Z is 0: only the centre mark, the tolerance marks and blanks.
  const std::string z = line_with(lines, "  Z ");
  const std::string bar = z.substr(z.find('['));
  EXPECT_THAT(bar, Not(HasSubstr("=")));
  EXPECT_THAT(bar, Not(HasSubstr("#")));
  EXPECT_EQ(std::count(bar.begin(), bar.end(), ':'), 2);
}

TEST(TelemetryMonitor, NoLineIsWiderThanTheWidth) {
  StatusRecord status = testing::make_status();
  status.fault_text = std::string(300, 'f');
  status.signals[0].name = "a-very-long-signal-name-\xc3\xa9\xc3\xa9\xc3\xa9";
  const LatencyRecord latency = testing::make_latency();
  for (const int width : {50, 64, 80, 132}) {
    const std::string f =
        render_monitor(status, &latency, cycles_with_dr(0.3, 0.0), 0.05, 0.05, width);
    for (const std::string& l : lines_of(f)) {
      std::size_t cols = 0;
      for (const char ch : l) {
        cols += (static_cast<unsigned char>(ch) & 0xC0U) != 0x80U ? 1 : 0;
      }
      EXPECT_LE(cols, static_cast<std::size_t>(width)) << l;
    }
  }
  // Narrower than 50 is drawn at 50.
  for (const std::string& l : lines_of(render_monitor(status, &latency, {}, 0.05, 0.05, 10))) {
    EXPECT_LE(l.size(), 50U) << l;
  }
}

TEST(TelemetryMonitor, WithoutCyclesOrLatency) {
  StatusRecord status;
  const std::string f = render_monitor(status, nullptr, {}, 0.05, 0.05, 80);
  EXPECT_THAT(f, HasSubstr("no cycles received"));
  EXPECT_THAT(f, HasSubstr("latency: none received yet"));
  EXPECT_THAT(f, HasSubstr("fault: none"));
  EXPECT_THAT(f, HasSubstr("robot not connected"));
  EXPECT_THAT(f, HasSubstr("model none"));
}

}  // namespace
TEST(TelemetryMonitor, ShowsEveryStatusCounterAndEverySourceByName) {
  const StatusRecord status = testing::make_status();
  const std::string f = render_monitor(status, nullptr, {}, 0.05, 0.05, 100);
  for (const CounterName& c : kStatusCounterNames) {
    EXPECT_THAT(f, HasSubstr(std::string(c.name) + " " + std::to_string(status.counters.*c.value)))
        << c.name;
  }
  EXPECT_THAT(f, HasSubstr("source udp: open"));
  EXPECT_THAT(f, HasSubstr("source can can0: lost (last error: CAN bus-off)"));
  EXPECT_THAT(f, HasSubstr("reopens 3"));
  EXPECT_THAT(f, HasSubstr("received 500"));
  EXPECT_THAT(f, HasSubstr("stale 3"));
}

}  // namespace mpos::telemetry
