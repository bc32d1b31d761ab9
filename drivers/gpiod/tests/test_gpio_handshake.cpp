// The GPIO handshake on the fake backend: levels and edges, active-low, debounce, writes only
// on a change, and the config and start errors an operator sees.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <stdexcept>
#include <string>

#include "handshake_fixture.hpp"

namespace mpos::gpiod::test {
namespace {

using ::testing::HasSubstr;

TEST(GpioHandshake, TheRequestLevelStartsAsTheWireIsAndFollowsItsEdges) {
  FakeHandshake h;
  h.fake->line("mpos-request").wire = true;
  h.fake->set_now(5 * kMs);
  h.io->start();
  EXPECT_EQ(h.io->health().state, DeviceState::kOpen);
  LineLevel level = h.request();
  EXPECT_TRUE(level.high);
  EXPECT_EQ(level.changed_ns, 5 * kMs);  // no edge yet: when we first saw it

  h.fake->drive("mpos-request", false, 7 * kMs);
  h.fake->set_now(9 * kMs);
  level = h.request();
  EXPECT_FALSE(level.high);
  EXPECT_EQ(level.changed_ns, 7 * kMs);  // the edge's timestamp, not the read's

  h.fake->drive("mpos-request", true, 10 * kMs);
  h.fake->drive("mpos-request", false, 11 * kMs);
  h.fake->drive("mpos-request", true, 12 * kMs);
  h.fake->set_now(13 * kMs);
  level = h.request();
  EXPECT_TRUE(level.high);
  EXPECT_EQ(level.changed_ns, 12 * kMs);
}

TEST(GpioHandshake, AnActiveLowRequestIsHighWhenTheWireIsLow) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kRequest).active_low = true;
  FakeHandshake h(config);
  h.fake->line("mpos-request").wire = true;
  h.io->start();
  EXPECT_FALSE(h.request().high);
  h.fake->drive("mpos-request", false, 2 * kMs);
  h.fake->set_now(3 * kMs);
  EXPECT_TRUE(h.request().high);
  EXPECT_EQ(h.request().changed_ns, 2 * kMs);
}

TEST(GpioHandshake, AnActiveLowOutputDrivesTheWireLowForHigh) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kFault).active_low = true;
  FakeHandshake h(config);
  h.io->start();
  EXPECT_TRUE(h.fake->wire("mpos-fault"));  // requested at its logical low: wire high
  h.io->write(HandshakeLine::kFault, true);
  EXPECT_FALSE(h.fake->wire("mpos-fault"));
  h.io->write(HandshakeLine::kDone, true);
  EXPECT_TRUE(h.fake->wire("mpos-done"));
}

TEST(GpioHandshake, TheRequestIsDebouncedInSoftware) {
  GpioHandshakeConfig config = all_lines_config();
  config.request_debounce_ms = 5;
  FakeHandshake h(config);
  h.fake->set_now(0);
  h.io->start();
  // A 2 ms glitch is never seen.
  h.fake->drive("mpos-request", true, 1 * kMs);
  h.fake->drive("mpos-request", false, 3 * kMs);
  h.fake->set_now(20 * kMs);
  EXPECT_FALSE(h.request().high);
  // A level that holds counts once 5 ms have passed, from its edge.
  h.fake->drive("mpos-request", true, 21 * kMs);
  h.fake->set_now(24 * kMs);
  EXPECT_FALSE(h.request().high);
  h.fake->set_now(26 * kMs);
  const LineLevel level = h.request();
  EXPECT_TRUE(level.high);
  EXPECT_EQ(level.changed_ns, 21 * kMs);
}

TEST(GpioHandshake, AnOutputIsWrittenOnlyWhenItChanges) {
  FakeHandshake h;
  h.io->start();
  const std::size_t before = h.fake->set_calls;  // the start may re-drive nothing: all low
  for (int cycle = 0; cycle < 5; ++cycle) {
    h.io->write(HandshakeLine::kDone, true);
  }
  EXPECT_EQ(h.fake->set_calls, before + 1);
  EXPECT_TRUE(h.fake->wire("mpos-done"));
  h.io->write(HandshakeLine::kDone, false);
  h.io->write(HandshakeLine::kDone, false);
  EXPECT_EQ(h.fake->set_calls, before + 2);
  EXPECT_FALSE(h.fake->wire("mpos-done"));
}

TEST(GpioHandshake, AnOutputWrittenBeforeStartIsRequestedAtThatLevel) {
  FakeHandshake h;
  h.io->write(HandshakeLine::kInTolerance, true);
  h.io->start();
  EXPECT_TRUE(h.fake->wire("mpos-in-tolerance"));
  EXPECT_EQ(h.fake->set_calls, 0U);  // the request itself set it, no glitch through low
}

TEST(GpioHandshake, AnUnnamedLineIsNotUsed) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kRequest).name.clear();
  config.line(HandshakeLine::kCameraTrigger).name.clear();
  FakeHandshake h(config);
  h.io->start();
  EXPECT_FALSE(h.io->has(HandshakeLine::kRequest));
  EXPECT_TRUE(h.io->has(HandshakeLine::kDone));
  LineLevel level;
  EXPECT_FALSE(h.io->read(HandshakeLine::kRequest, level));
  h.io->write(HandshakeLine::kCameraTrigger, true);
  EXPECT_EQ(h.fake->set_calls, 0U);
  EXPECT_EQ(h.fake->line("mpos-request").consumer, "");  // not requested either
  EXPECT_EQ(h.fake->line("mpos-done").consumer, "mposd");
}

TEST(GpioHandshake, AnOutputCannotBeRead) {
  FakeHandshake h;
  h.io->start();
  LineLevel level;
  EXPECT_FALSE(h.io->read(HandshakeLine::kDone, level));
}

TEST(GpioHandshake, AFullEdgeFifoIsResolvedByReadingTheWire) {
  FakeHandshake h;
  h.io->start();
  // 17 edges: the 16-event FIFO keeps the first 16 (ending low) and drops the last (high).
  for (int k = 1; k <= 17; ++k) {
    h.fake->drive("mpos-request", k % 2 == 1, k * kMs);
  }
  h.fake->set_now(30 * kMs);
  const LineLevel level = h.request();
  EXPECT_TRUE(level.high);  // the wire's level, not the last edge kept
  EXPECT_EQ(level.changed_ns, 30 * kMs);
  EXPECT_THAT(h.io->health().last_problem.what, HasSubstr("overflowed"));
  EXPECT_EQ(h.io->health().state, DeviceState::kOpen);
}

TEST(GpioHandshake, AnEdgeStampedOnAnotherClockIsTakenAsNow) {
  FakeHandshake h;
  h.fake->set_now(10 * kMs);
  h.io->start();
  h.fake->drive("mpos-request", true, 1'700'000'000'000'000'000);  // CLOCK_REALTIME-like
  h.fake->set_now(20 * kMs);
  EXPECT_EQ(h.request().changed_ns, 20 * kMs);
  EXPECT_THAT(h.io->health().last_problem.what, HasSubstr("CLOCK_MONOTONIC"));
}

TEST(GpioHandshake, TheEventFdIsTheRequestLines) {
  FakeHandshake h;
  EXPECT_EQ(h.io->event_fd(HandshakeLine::kRequest), -1);
  h.io->start();
  EXPECT_EQ(h.io->event_fd(HandshakeLine::kRequest), 100);
  EXPECT_EQ(h.io->event_fd(HandshakeLine::kDone), -1);
}

// ---- config errors: std::invalid_argument naming the key ----

std::string config_error(const GpioHandshakeConfig& config) {
  try {
    FakeHandshake h(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GpioHandshakeConfig, ADebounceOutOfRangeNamesTheKey) {
  GpioHandshakeConfig config = all_lines_config();
  config.request_debounce_ms = -1;
  EXPECT_THAT(config_error(config), HasSubstr("handshake.gpio.request.debounce_ms: -1 is outside"));
  config.request_debounce_ms = kMaxDebounceMs + 1;
  EXPECT_THAT(config_error(config), HasSubstr("handshake.gpio.request.debounce_ms"));
  config.request_debounce_ms = kMaxDebounceMs;
  EXPECT_EQ(config_error(config), "(accepted)");
}

TEST(GpioHandshakeConfig, ADebounceWithoutARequestLineIsAMistake) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kRequest).name.clear();
  config.request_debounce_ms = 5;
  EXPECT_THAT(config_error(config), HasSubstr("handshake.gpio.request.line is not"));
}

TEST(GpioHandshakeConfig, OneLineForTwoHandshakeLinesIsRefused) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kFault).name = "mpos-done";
  EXPECT_THAT(config_error(config),
              HasSubstr("handshake.fault.name: line 'mpos-done' is already used"));
}

TEST(GpioHandshakeConfig, ANameNoKernelLineCanHaveIsRefused) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kDone).name = std::string(32, 'x');
  EXPECT_THAT(config_error(config), HasSubstr("handshake.done.name: '"));
  EXPECT_THAT(config_error(config), HasSubstr("longer than the 31 characters"));
}

TEST(GpioHandshakeConfig, AnEmptyConsumerIsRefused) {
  GpioHandshakeConfig config = all_lines_config();
  config.consumer.clear();
  EXPECT_THAT(config_error(config), HasSubstr("handshake.gpio.consumer"));
}

TEST(GpioHandshakeConfig, ABackendIsNeeded) {
  EXPECT_THROW(GpioHandshake(all_lines_config(), nullptr), std::invalid_argument);
}

// ---- start errors: DeviceError naming the key, the line and what was searched ----

std::string start_error(FakeHandshake& h) {
  try {
    h.io->start();
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "(started)";
}

TEST(GpioHandshakeStart, AMissingLineNamesTheKeyTheLineAndTheChipsSearched) {
  GpioHandshakeConfig config = all_lines_config();
  config.line(HandshakeLine::kInTolerance).name = "mpos-in-tol";
  FakeHandshake h(config);
  const std::string error = start_error(h);
  EXPECT_THAT(error, HasSubstr("handshake.in_tolerance: GPIO line 'mpos-in-tol' not found"));
  EXPECT_THAT(error, HasSubstr("chips searched: gpiochip0 [fake] 8 lines, gpiochip1 [fake] 2"));
  // Nothing stays requested after a failed start.
  EXPECT_EQ(h.fake->line("mpos-request").consumer, "");
  EXPECT_EQ(h.fake->line("mpos-done").consumer, "");
  EXPECT_EQ(h.io->health().state, DeviceState::kClosed);
  EXPECT_STREQ(h.io->health().last_problem.what, "find gpio handshake.in_tolerance");
  EXPECT_EQ(h.io->health().last_problem.error, ENOENT);
}

TEST(GpioHandshakeStart, NoChipsAtAllIsSaid) {
  FakeHandshake h;
  h.fake->unplug("gpiochip0");
  h.fake->unplug("gpiochip1");
  EXPECT_THAT(start_error(h), HasSubstr("'mpos-request' not found; no GPIO chips found"));
}

TEST(GpioHandshakeStart, ABusyLineSaysSoAndWho) {
  FakeHandshake h;
  h.fake->hold("mpos-done", "gpioset");
  const std::string error = start_error(h);
  EXPECT_THAT(error, HasSubstr("handshake.done: GPIO line 'mpos-done' (/dev/gpiochip0 line 1) "
                               "is busy: requested by 'gpioset'"));
  EXPECT_EQ(h.fake->line("mpos-request").consumer, "");  // released again
  EXPECT_EQ(h.fake->line("mpos-done").consumer, "gpioset");
}

TEST(GpioHandshakeStart, ARefusedRequestGivesTheReason) {
  FakeHandshake h;
  h.fake->fail_requests(EACCES);
  EXPECT_THAT(start_error(h), HasSubstr("handshake.request: GPIO line 'mpos-request' "
                                        "(/dev/gpiochip0 line 0) cannot be requested: Permission"));
}

}  // namespace
}  // namespace mpos::gpiod::test
