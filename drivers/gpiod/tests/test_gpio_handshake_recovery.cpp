// A GPIO chip lost while running: the RT side marks the device lost and stops touching it,
// service() requests the lines again with back-off, and outputs come back at their last level.

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "handshake_fixture.hpp"

namespace mpos::gpiod::test {
namespace {

constexpr std::int64_t kFirstRetry = DeviceLink::kFirstRetryNs;

TEST(GpioHandshakeRecovery, AReadErrorLosesTheDeviceWithTheReason) {
  FakeHandshake h;
  h.io->start();
  h.fake->fail_rt_calls(EIO);
  LineLevel level;
  EXPECT_FALSE(h.io->read(HandshakeLine::kRequest, level));
  const DeviceHealth health = h.io->health();
  EXPECT_EQ(health.state, DeviceState::kLost);
  EXPECT_STREQ(health.last_problem.what, "read gpio handshake.request");
  EXPECT_EQ(health.last_problem.error, EIO);
  // Lost: the RT side no longer touches the backend.
  const std::size_t calls = h.fake->set_calls;
  h.io->write(HandshakeLine::kDone, true);
  EXPECT_EQ(h.fake->set_calls, calls);
  EXPECT_FALSE(h.io->read(HandshakeLine::kRequest, level));
}

TEST(GpioHandshakeRecovery, AWriteErrorLosesTheDevice) {
  FakeHandshake h;
  h.io->start();
  h.fake->fail_rt_calls(ENODEV);
  h.io->write(HandshakeLine::kFault, true);
  EXPECT_EQ(h.io->health().state, DeviceState::kLost);
  EXPECT_STREQ(h.io->health().last_problem.what, "write gpio handshake.fault");
  EXPECT_EQ(h.io->health().last_problem.error, ENODEV);
}

TEST(GpioHandshakeRecovery, AnUnpluggedChipIsRequestedAgainWithBackOffWhenItReturns) {
  FakeHandshake h;
  h.fake->set_now(0);
  h.io->start();
  h.io->write(HandshakeLine::kDone, true);

  h.fake->unplug("gpiochip0");
  h.fake->set_now(10 * kMs);
  LineLevel level;
  EXPECT_FALSE(h.io->read(HandshakeLine::kRequest, level));
  EXPECT_EQ(h.io->health().state, DeviceState::kLost);
  h.io->write(HandshakeLine::kFault, true);  // while lost: remembered, not written

  // The first reopen is due at once; the chip is still gone.
  const std::size_t searches = h.fake->searches;
  h.io->service(10 * kMs);
  EXPECT_EQ(h.fake->searches, searches + 1);
  EXPECT_EQ(h.io->health().state, DeviceState::kClosed);
  EXPECT_STREQ(h.io->health().last_problem.what, "find gpio handshake.request");
  // Back-off: nothing until the first retry time has passed, then twice as long.
  h.io->service(10 * kMs + kFirstRetry - 1);
  EXPECT_EQ(h.fake->searches, searches + 1);
  h.io->service(10 * kMs + kFirstRetry);
  EXPECT_EQ(h.fake->searches, searches + 2);
  h.io->service(10 * kMs + kFirstRetry + 2 * kFirstRetry - 1);
  EXPECT_EQ(h.fake->searches, searches + 2);

  // Back: every line requested again, the outputs at their last level, the request as it is.
  h.fake->replug("gpiochip0");
  h.fake->line("mpos-done").wire = false;  // a replugged chip comes up low
  h.fake->line("mpos-fault").wire = false;
  h.fake->line("mpos-request").wire = true;
  h.fake->set_now(10 * kMs + 3 * kFirstRetry);
  h.io->service(10 * kMs + 3 * kFirstRetry);
  const DeviceHealth health = h.io->health();
  EXPECT_EQ(health.state, DeviceState::kOpen);
  EXPECT_EQ(health.reopens, 1U);
  EXPECT_TRUE(h.fake->wire("mpos-done"));
  EXPECT_TRUE(h.fake->wire("mpos-fault"));
  EXPECT_FALSE(h.fake->wire("mpos-in-tolerance"));
  ASSERT_TRUE(h.io->read(HandshakeLine::kRequest, level));
  EXPECT_TRUE(level.high);
  EXPECT_EQ(level.changed_ns, 10 * kMs + 3 * kFirstRetry);
  // And the RT side drives it again.
  h.io->write(HandshakeLine::kDone, false);
  EXPECT_FALSE(h.fake->wire("mpos-done"));
}

TEST(GpioHandshakeRecovery, ALineTakenByAnotherProcessWhileLostIsRetried) {
  FakeHandshake h;
  h.fake->set_now(0);
  h.io->start();
  h.fake->fail_rt_calls(EIO);
  h.io->write(HandshakeLine::kDone, true);
  ASSERT_EQ(h.io->health().state, DeviceState::kLost);
  h.fake->fail_rt_calls(0);
  h.fake->hold("mpos-fault", "gpioset");  // the chip came back and someone took the line first

  h.io->service(0);
  EXPECT_EQ(h.io->health().state, DeviceState::kClosed);
  EXPECT_STREQ(h.io->health().last_problem.what, "request gpio handshake.fault");
  EXPECT_EQ(h.io->health().last_problem.error, EBUSY);
  EXPECT_EQ(h.fake->line("mpos-done").consumer, "");  // a half-done reopen holds nothing

  h.fake->line("mpos-fault").consumer.clear();
  h.io->service(kFirstRetry);
  EXPECT_EQ(h.io->health().state, DeviceState::kOpen);
  EXPECT_TRUE(h.fake->wire("mpos-done"));
}

TEST(GpioHandshakeRecovery, AFailedStartIsRetriedByService) {
  FakeHandshake h;
  h.fake->set_now(0);
  h.fake->hold("mpos-camera-trigger", "gpiomon");
  EXPECT_THROW(h.io->start(), DeviceError);
  EXPECT_EQ(h.io->health().state, DeviceState::kClosed);
  EXPECT_EQ(h.io->health().last_problem.error, EBUSY);
  h.fake->line("mpos-camera-trigger").consumer.clear();
  h.io->service(kFirstRetry);
  EXPECT_EQ(h.io->health().state, DeviceState::kOpen);
  EXPECT_EQ(h.io->health().reopens, 1U);
}

TEST(GpioHandshakeRecovery, ServiceDoesNothingBeforeStartOrAfterStop) {
  FakeHandshake h;
  h.io->service(kFirstRetry * 100);
  EXPECT_EQ(h.fake->searches, 0U);
  h.io->start();
  h.io->stop();
  EXPECT_EQ(h.fake->line("mpos-done").consumer, "");
  const std::size_t searches = h.fake->searches;
  h.io->service(kFirstRetry * 200);
  EXPECT_EQ(h.fake->searches, searches);
  EXPECT_EQ(h.io->health().state, DeviceState::kClosed);
}

}  // namespace
}  // namespace mpos::gpiod::test
