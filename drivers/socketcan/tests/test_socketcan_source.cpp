#include <gtest/gtest.h>

#include <cerrno>

#include "can_test_frames.hpp"
#include "fake_can_port.hpp"

namespace mpos::socketcan {
namespace {

using test::FakeCanPort;

struct Rig {
  explicit Rig(SocketCanConfig config = test::three_sensor_config()) {
    auto p = std::make_unique<FakeCanPort>();
    port = p.get();
    source = std::make_unique<SocketCanSource>(std::move(config), std::move(p));
    frame.count = 3;
    frame.state.fill(SignalState::kNoData);
  }
  FakeCanPort* port;
  std::unique_ptr<SocketCanSource> source;
  SignalFrame frame;
};

TEST(SocketCanSource, DecodesEachSignalFromItsFrameWithTheKernelStamp) {
  Rig r;
  r.source->start();
  const CanSignalLayout d1 = test::distance_u16(0);
  const CanSignalLayout d2 = test::distance_u16(2);
  r.port->inbox.push_back(test::frame_with(d1, 42.17, &d2, 80.5, 5'000));
  r.port->inbox.push_back(
      test::frame_with(test::distance_s32_extended(), -12.345, nullptr, 0, 6'000));
  r.source->poll(10'000, r.frame);
  EXPECT_NEAR(r.frame.values[0], 42.17, 1e-9);
  EXPECT_NEAR(r.frame.values[1], 80.5, 1e-9);
  EXPECT_NEAR(r.frame.values[2], -12.345, 1e-9);
  EXPECT_EQ(r.frame.sample_ns[0], 5'000);
  EXPECT_EQ(r.frame.sample_ns[2], 6'000);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.frame.state[i], SignalState::kValid);
  }
  EXPECT_EQ(r.source->source_counters().received, 2U);
}

TEST(SocketCanSource, TheNewestFrameOfAPollWins) {
  Rig r;
  r.source->start();
  const CanSignalLayout d1 = test::distance_u16(0);
  r.port->inbox.push_back(test::frame_with(d1, 10.0, nullptr, 0, 1));
  r.port->inbox.push_back(test::frame_with(d1, 11.0, nullptr, 0, 2));
  r.source->poll(10, r.frame);
  EXPECT_NEAR(r.frame.values[0], 11.0, 1e-9);
  EXPECT_EQ(r.frame.sample_ns[0], 2);
}

TEST(SocketCanSource, AShortFrameInvalidatesOnlyTheSignalsItCannotHold) {
  Rig r;
  r.source->start();
  CanMessage m = test::frame_with(test::distance_u16(0), 20.0, nullptr, 0, 1);
  m.length = 3;  // byte 0..1 fit, 2..3 do not
  r.port->inbox.push_back(m);
  r.source->poll(10, r.frame);
  EXPECT_EQ(r.frame.state[0], SignalState::kValid);
  EXPECT_EQ(r.frame.state[1], SignalState::kSourceError);
  EXPECT_EQ(r.source->source_counters().malformed, 1U);
}

TEST(SocketCanSource, AnErrorFrameInvalidatesEverySignalUntilItsNextFrame) {
  Rig r;
  r.source->start();
  const CanSignalLayout d1 = test::distance_u16(0);
  const CanSignalLayout d2 = test::distance_u16(2);
  r.port->inbox.push_back(test::frame_with(d1, 30.0, &d2, 31.0));
  r.port->inbox.push_back(test::frame_with(test::distance_s32_extended(), 5.0));
  r.source->poll(10, r.frame);
  r.port->inbox.push_back(test::error_frame(CAN_ERR_PROT));
  r.source->poll(20, r.frame);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.frame.state[i], SignalState::kSourceError) << i;
  }
  EXPECT_NE(std::string(r.source->health().last_problem.what).find("protocol"), std::string::npos);
  EXPECT_EQ(r.source->health().errors, 1U);
  r.port->inbox.push_back(test::frame_with(d1, 30.1, &d2, 31.1));
  r.source->poll(30, r.frame);
  EXPECT_EQ(r.frame.state[0], SignalState::kValid);
  EXPECT_EQ(r.frame.state[1], SignalState::kValid);
  EXPECT_EQ(r.frame.state[2], SignalState::kSourceError);  // its frame has not come again
}

TEST(SocketCanSource, BusOffHoldsEverySignalInvalidUntilTheBusIsBack) {
  Rig r;
  r.source->start();
  r.port->inbox.push_back(test::error_frame(CAN_ERR_BUSOFF));
  r.source->poll(10, r.frame);
  EXPECT_TRUE(r.source->bus_off());
  EXPECT_NE(std::string(r.source->health().last_problem.what).find("bus-off"), std::string::npos);
  r.source->poll(20, r.frame);  // nothing new: still off
  EXPECT_EQ(r.frame.state[0], SignalState::kSourceError);
  r.port->inbox.push_back(test::error_frame(CAN_ERR_RESTARTED));
  r.source->poll(30, r.frame);
  EXPECT_FALSE(r.source->bus_off());
  const CanSignalLayout d1 = test::distance_u16(0);
  r.port->inbox.push_back(test::frame_with(d1, 33.0));
  r.source->poll(40, r.frame);
  EXPECT_EQ(r.frame.state[0], SignalState::kValid);
}

TEST(SocketCanSource, AFailedReadLosesTheDeviceAndServiceReopensItWithBackOff) {
  Rig r;
  r.source->start();
  r.port->fail_read = ENETDOWN;
  r.source->poll(1'000, r.frame);
  EXPECT_EQ(r.source->health().state, DeviceState::kLost);
  EXPECT_EQ(r.source->health().last_problem.error, ENETDOWN);
  EXPECT_EQ(r.frame.state[0], SignalState::kSourceError);
  // The interface is still down: the first reopen fails, the next waits for the back-off.
  r.port->fail_open = true;
  r.source->service(1'000);
  EXPECT_EQ(r.port->opens, 2);
  EXPECT_EQ(r.source->health().state, DeviceState::kClosed);
  r.source->service(1'000 + DeviceLink::kFirstRetryNs / 2);
  EXPECT_EQ(r.port->opens, 2);
  r.port->fail_open = false;
  r.source->service(1'000 + DeviceLink::kFirstRetryNs);
  EXPECT_EQ(r.port->opens, 3);
  EXPECT_EQ(r.source->health().state, DeviceState::kOpen);
  EXPECT_EQ(r.source->health().reopens, 1U);
  r.port->inbox.push_back(test::frame_with(test::distance_u16(0), 12.0));
  r.source->poll(2'000'000'000, r.frame);
  EXPECT_EQ(r.frame.state[0], SignalState::kValid);
}

TEST(SocketCanSource, AMissingInterfaceAtStartNamesTheInterfaceAndTheConfigEntry) {
  Rig r;
  r.port->fail_open = true;
  try {
    r.source->start();
    FAIL() << "start did not throw";
  } catch (const DeviceError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("signals[0] 'd1'"), std::string::npos) << text;
    EXPECT_NE(text.find("vcan9"), std::string::npos) << text;
    EXPECT_NE(text.find("down"), std::string::npos) << text;
  }
}

TEST(SocketCanSource, KernelDropsAreCountedLost) {
  Rig r;
  r.source->start();
  r.port->drops = 5;
  r.source->poll(10, r.frame);
  r.port->drops = 7;
  r.source->poll(20, r.frame);
  EXPECT_EQ(r.source->source_counters().lost, 7U);
}

TEST(SocketCanSource, RequestFramesGoOutOncePerPeriodNotInABurstAfterAStall) {
  SocketCanConfig c = test::three_sensor_config();
  CanRequest req;
  req.message.id = {0x601, false};
  req.message.length = 1;
  req.message.data[0] = 0x01;
  req.period_ns = 4'000'000;
  c.requests.push_back(req);
  Rig r(c);
  r.source->start();
  for (std::int64_t t = 0; t < 20'000'000; t += 1'000'000) {
    r.source->poll(t, r.frame);
  }
  EXPECT_EQ(r.port->sent.size(), 5U);    // at 0, 4, 8, 12, 16 ms
  r.source->poll(100'000'000, r.frame);  // a stall of 80 ms: one frame, not twenty
  r.source->poll(101'000'000, r.frame);
  EXPECT_EQ(r.port->sent.size(), 6U);
  EXPECT_EQ(r.port->sent.back().id.value, 0x601U);
}

TEST(SocketCanSource, ABadLayoutIsRefusedNamingTheEntry) {
  SocketCanConfig c = test::three_sensor_config();
  c.channels[1].layout.length = 0;
  try {
    Rig r(c);
    FAIL() << "accepted a zero-length field";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("signals[0] 'd1': length 0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpos::socketcan
