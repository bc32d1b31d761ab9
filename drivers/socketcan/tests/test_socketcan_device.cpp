// The CAN source on a real kernel: vcan0 (classic CAN) and vcan1 (CAN FD, mtu 72), as the
// kernel tier's VM sets them up (tests/kernel/). Frames go out through a second raw socket, so
// the kernel's filters, stamps, error frames and link state are the real ones. Without the
// tier every case skips, saying why.

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "can_test_frames.hpp"
#include "mpos/hal/clock.hpp"
#include "mpos/socketcan/raw_can_port.hpp"

namespace mpos::socketcan {
namespace {

using mpos::monotonic_ns;

bool have_interface(const char* name) { return if_nametoindex(name) != 0; }

#define REQUIRE_KERNEL_TIER(interface)                                                        \
  if (std::getenv("MPOS_KERNEL_TIER") == nullptr || !have_interface(interface)) {             \
    GTEST_SKIP() << "needs the kernel tier's " interface " (tests/kernel/run_tier.sh runs " \
                    "this inside a PREEMPT_RT VM)"; \
  }

void set_link_up(const char* name, bool up) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  ifreq req{};
  std::strncpy(req.ifr_name, name, IFNAMSIZ - 1);
  ASSERT_EQ(::ioctl(fd, SIOCGIFFLAGS, &req), 0);
  req.ifr_flags = static_cast<short>(up ? (req.ifr_flags | IFF_UP) : (req.ifr_flags & ~IFF_UP));
  ASSERT_EQ(::ioctl(fd, SIOCSIFFLAGS, &req), 0) << std::strerror(errno);
  ::close(fd);
}

// A sender: a raw port with no receive filter of its own.
struct Sender {
  explicit Sender(const char* name, bool fd = false) : port(name, {}, fd) {
    const char* what = "";
    int error = 0;
    opened = port.try_open(what, error);
    problem = what;
  }
  RawCanPort port;
  bool opened = false;
  std::string problem;
};

SignalFrame empty_frame(std::uint32_t count) {
  SignalFrame f;
  f.count = count;
  f.state.fill(SignalState::kNoData);
  return f;
}

std::unique_ptr<SocketCanSource> source_on(const char* name, SocketCanConfig c, bool fd = false) {
  std::vector<CanId> ids;
  for (const CanChannel& ch : c.channels) {
    ids.push_back(ch.layout.id);
  }
  return std::make_unique<SocketCanSource>(std::move(c),
                                           std::make_unique<RawCanPort>(name, ids, fd));
}

TEST(SocketCanDevice, FramesOnVcanAreDecodedWithKernelStampsAndOnlyConfiguredIdsArrive) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan0", test::three_sensor_config());
  source->start();
  Sender tx("vcan0");
  ASSERT_TRUE(tx.opened) << tx.problem;
  const CanSignalLayout d1 = test::distance_u16(0);
  const CanSignalLayout d2 = test::distance_u16(2);
  const std::int64_t before = monotonic_ns();
  CanMessage other = test::frame_with(d1, 1.0);
  other.id = {0x182, false};  // not configured: the kernel filter keeps it away
  ASSERT_EQ(tx.port.write(other), 0);
  ASSERT_EQ(tx.port.write(test::frame_with(d1, 55.55, &d2, 66.66)), 0);
  ASSERT_EQ(tx.port.write(test::frame_with(test::distance_s32_extended(), -7.25)), 0);
  SignalFrame frame = empty_frame(3);
  source->poll(monotonic_ns(), frame);
  const std::int64_t after = monotonic_ns();
  EXPECT_NEAR(frame.values[0], 55.55, 1e-9);
  EXPECT_NEAR(frame.values[1], 66.66, 1e-9);
  EXPECT_NEAR(frame.values[2], -7.25, 1e-9);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(frame.state[i], SignalState::kValid) << i;
    EXPECT_GE(frame.sample_ns[i], before - 1'000'000) << "stamp before the frame was sent";
    EXPECT_LE(frame.sample_ns[i], after) << "stamp after it was read";
  }
  EXPECT_EQ(source->source_counters().received, 2U);
  EXPECT_EQ(source->source_counters().foreign, 0U);
  source->stop();
}

TEST(SocketCanDevice, CanFdFramesCarrySignalsPastByteEight) {
  REQUIRE_KERNEL_TIER("vcan1");
  SocketCanConfig c;
  c.where = "signals[0] 'fd'";
  CanSignalLayout l;
  l.id = {0x2A0, false};
  l.byte_offset = 40;
  l.length = 4;
  l.is_signed = true;
  l.scale = 0.0001;
  c.channels = {{l, 0}};
  auto source = source_on("vcan1", c, true);
  source->start();
  Sender tx("vcan1", true);
  ASSERT_TRUE(tx.opened) << tx.problem;
  CanMessage m;
  m.id = l.id;
  m.fd = true;
  m.length = 64;
  encode(l, -3.1416, std::span<std::uint8_t>(m.data.data(), m.length));
  ASSERT_EQ(tx.port.write(m), 0);
  SignalFrame frame = empty_frame(1);
  source->poll(monotonic_ns(), frame);
  EXPECT_EQ(frame.state[0], SignalState::kValid);
  EXPECT_NEAR(frame.values[0], -3.1416, 1e-9);
}

TEST(SocketCanDevice, AClassicInterfaceIsRefusedForCanFd) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan0", test::three_sensor_config(), true);
  try {
    source->start();
    FAIL() << "vcan0 (mtu 16) accepted as CAN FD";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("not in CAN FD mode"), std::string::npos) << e.what();
  }
}

TEST(SocketCanDevice, ErrorFramesAndBusOffInvalidateTheSignals) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan0", test::three_sensor_config());
  source->start();
  Sender tx("vcan0");
  ASSERT_TRUE(tx.opened) << tx.problem;
  const CanSignalLayout d1 = test::distance_u16(0);
  ASSERT_EQ(tx.port.write(test::frame_with(d1, 40.0)), 0);
  SignalFrame frame = empty_frame(3);
  source->poll(monotonic_ns(), frame);
  ASSERT_EQ(frame.state[0], SignalState::kValid);
  ASSERT_EQ(tx.port.write(test::error_frame(CAN_ERR_PROT)), 0);
  source->poll(monotonic_ns(), frame);
  EXPECT_EQ(frame.state[0], SignalState::kSourceError);
  EXPECT_NE(std::string(source->health().last_problem.what).find("protocol"), std::string::npos);
  ASSERT_EQ(tx.port.write(test::error_frame(CAN_ERR_BUSOFF)), 0);
  source->poll(monotonic_ns(), frame);
  EXPECT_TRUE(source->bus_off());
  ASSERT_EQ(tx.port.write(test::frame_with(d1, 41.0)), 0);
  source->poll(monotonic_ns(), frame);
  EXPECT_FALSE(source->bus_off());
  EXPECT_EQ(frame.state[0], SignalState::kValid);
}

TEST(SocketCanDevice, AnInterfaceTakenDownIsLostAndReopenedWhenItIsBack) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan0", test::three_sensor_config());
  source->start();
  SignalFrame frame = empty_frame(3);
  set_link_up("vcan0", false);
  source->poll(monotonic_ns(), frame);
  EXPECT_EQ(source->health().state, DeviceState::kLost);
  EXPECT_EQ(frame.state[0], SignalState::kSourceError);
  source->service(monotonic_ns());  // still down: the reopen fails and waits
  EXPECT_NE(source->health().state, DeviceState::kOpen);
  set_link_up("vcan0", true);
  source->service(monotonic_ns() + DeviceLink::kMaxRetryNs);
  ASSERT_EQ(source->health().state, DeviceState::kOpen);
  Sender tx("vcan0");
  ASSERT_TRUE(tx.opened) << tx.problem;
  ASSERT_EQ(tx.port.write(test::frame_with(test::distance_u16(0), 44.0)), 0);
  source->poll(monotonic_ns(), frame);
  EXPECT_EQ(frame.state[0], SignalState::kValid);
  EXPECT_NEAR(frame.values[0], 44.0, 1e-9);
}

TEST(SocketCanDevice, AMissingInterfaceIsADeviceErrorNamingIt) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan7", test::three_sensor_config());
  try {
    source->start();
    FAIL() << "started on a missing interface";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("vcan7: no such interface"), std::string::npos)
        << e.what();
  }
}

// The socket's receive queue holds a few hundred frames; what it cannot take the kernel drops
// and counts, and the count rides on the next frame it does queue (SO_RXQ_OVFL). Sent in bursts
// below the device's backlog (netdev_max_backlog, 1000), so every loss is the socket's.
TEST(SocketCanDevice, EveryFrameSentIsEitherReceivedOrCountedLost) {
  REQUIRE_KERNEL_TIER("vcan0");
  auto source = source_on("vcan0", test::three_sensor_config());
  source->start();
  Sender tx("vcan0");
  ASSERT_TRUE(tx.opened) << tx.problem;
  const CanSignalLayout d1 = test::distance_u16(0);
  std::uint64_t sent = 0;
  for (int burst = 0; burst < 20; ++burst) {
    for (int i = 0; i < 100; ++i) {
      sent += tx.port.write(test::frame_with(d1, 20.0 + (i % 100) * 0.01)) == 0 ? 1U : 0U;
    }
    usleep(2000);  // the softirq delivers the burst
  }
  SignalFrame frame = empty_frame(3);
  for (int i = 0; i < 20; ++i) {
    source->poll(monotonic_ns(), frame);
  }
  ASSERT_EQ(tx.port.write(test::frame_with(d1, 21.0)), 0);  // carries the drop count
  ++sent;
  usleep(2000);
  source->poll(monotonic_ns(), frame);
  const SourceCounters k = source->source_counters();
  EXPECT_GT(k.lost, 0U) << "2000 frames unread should overflow the socket's queue";
  EXPECT_EQ(k.received + k.lost, sent) << "received " << k.received << " lost " << k.lost;
  std::printf("sent %llu frames, read late: %llu received, %llu dropped by the kernel\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(k.received),
              static_cast<unsigned long long>(k.lost));
}

}  // namespace
}  // namespace mpos::socketcan
