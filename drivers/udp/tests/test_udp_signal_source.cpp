// The UDP signal source over a real loopback socket.

#include <gtest/gtest.h>
#include <unistd.h>

#include "mpos/udp/udp_signal_source.hpp"

namespace mpos::udp {
namespace {

class UdpSourceTest : public ::testing::Test {
 protected:
  UdpSourceTest()
      : source_(net::make_endpoint("127.0.0.1", 0), {{0, 0}, {2, 1}},
                {net::make_endpoint("127.0.0.1", 0)}),
        sender_(net::make_endpoint("127.0.0.1", 0)) {
    frame_.count = 2;
    frame_.state.fill(SignalState::kNoData);
  }

  static void send_from(net::UdpSocket& from, const UdpSignalSource& to, std::uint64_t seq,
                        double a, double b, double c, std::uint16_t count = 3) {
    SignalDatagram d;
    d.sequence = seq;
    d.count = count;
    d.values[0] = a;
    d.values[1] = b;
    d.values[2] = c;
    std::array<char, kMaxDatagramBytes> buf{};
    const std::size_t n = encode(d, buf.data(), buf.size());
    ASSERT_TRUE(from.send_to(buf.data(), n, to.local()));
  }

  void send(std::uint64_t seq, double a, double b, double c, std::uint16_t count = 3) {
    send_from(sender_, source_, seq, a, b, c, count);
  }

  static std::uint64_t seen(const UdpSignalSource& source) {
    const StreamCounters& c = source.counters();
    return c.datagrams.load() + c.malformed.load() + c.stale.load() + c.foreign.load();
  }

  // Polls until something arrives (loopback delivery is immediate, but be patient).
  static void poll_once(UdpSignalSource& source, std::int64_t now, SignalFrame& frame) {
    for (int i = 0; i < 100; ++i) {
      const auto before = seen(source);
      source.poll(now, frame);
      if (seen(source) != before) {
        return;
      }
      ::usleep(1000);
    }
  }
  void poll_once(std::int64_t now) { poll_once(source_, now, frame_); }

  UdpSignalSource source_;
  net::UdpSocket sender_;
  SignalFrame frame_;
};

TEST_F(UdpSourceTest, MapsChannelsToFrameSlots) {
  send(1, 10.0, 20.0, 30.0);
  poll_once(5);
  EXPECT_EQ(frame_.state[0], SignalState::kValid);
  EXPECT_DOUBLE_EQ(frame_.values[0], 10.0);
  EXPECT_DOUBLE_EQ(frame_.values[1], 30.0);  // channel 2 → slot 1
  EXPECT_EQ(frame_.sample_ns[1], 5);
}

TEST_F(UdpSourceTest, CountsGapsAndDropsOlderDatagrams) {
  send(1, 1.0, 0.0, 1.0);
  poll_once(1);
  send(4, 4.0, 0.0, 4.0);  // 2 and 3 lost
  poll_once(2);
  EXPECT_EQ(source_.counters().lost.load(), 2U);
  send(3, 3.0, 0.0, 3.0);  // late: older than what we have
  poll_once(3);
  EXPECT_EQ(source_.counters().stale.load(), 1U);
  EXPECT_DOUBLE_EQ(frame_.values[0], 4.0);
}

TEST_F(UdpSourceTest, ASenderRestartIsAccepted) {
  send(5000, 1.0, 0.0, 1.0);
  poll_once(1);
  send(1, 2.0, 0.0, 2.0);
  poll_once(2);
  EXPECT_DOUBLE_EQ(frame_.values[0], 2.0);
  EXPECT_EQ(source_.counters().stale.load(), 0U);
}

TEST_F(UdpSourceTest, RejectsMalformedAndTooShortDatagrams) {
  ASSERT_TRUE(sender_.send_to("hello", 5, source_.local()));
  poll_once(1);
  send(1, 1.0, 2.0, 3.0, 2);  // channel 2 is missing from a 2-value datagram
  poll_once(2);
  EXPECT_EQ(source_.counters().malformed.load(), 2U);
  EXPECT_EQ(frame_.state[0], SignalState::kNoData);
}

// Any host that could reach the port used to feed the signals; now only the configured senders
// do (loopback takes every 127.x address, so 127.0.0.2 is another host here).
TEST_F(UdpSourceTest, DropsAndCountsDatagramsFromOtherSenders) {
  net::UdpSocket stranger(net::make_endpoint("127.0.0.2", 0));
  send_from(stranger, source_, 1, 99.0, 0.0, 99.0);
  poll_once(1);
  EXPECT_EQ(source_.counters().foreign.load(), 1U);
  EXPECT_EQ(source_.counters().datagrams.load(), 0U);
  EXPECT_EQ(frame_.state[0], SignalState::kNoData);
  send(1, 10.0, 0.0, 30.0);
  poll_once(2);
  EXPECT_EQ(source_.counters().datagrams.load(), 1U);
  EXPECT_DOUBLE_EQ(frame_.values[0], 10.0);
  // A stranger's later sequence number does not make the sender's datagrams look stale.
  send_from(stranger, source_, 100, 99.0, 0.0, 99.0);
  poll_once(3);
  send(2, 11.0, 0.0, 31.0);
  poll_once(4);
  EXPECT_EQ(source_.counters().foreign.load(), 2U);
  EXPECT_EQ(source_.counters().stale.load(), 0U);
  EXPECT_EQ(source_.counters().lost.load(), 0U);
  EXPECT_DOUBLE_EQ(frame_.values[0], 11.0);
}

TEST_F(UdpSourceTest, ASenderWithAPortAllowsOnlyThatPort) {
  net::UdpSocket allowed(net::make_endpoint("127.0.0.1", 0));
  net::UdpSocket other(net::make_endpoint("127.0.0.1", 0));
  UdpSignalSource source(net::make_endpoint("127.0.0.1", 0), {{0, 0}},
                         {net::make_endpoint("127.0.0.2", 0), allowed.local()});
  SignalFrame frame;
  frame.count = 1;
  frame.state.fill(SignalState::kNoData);
  send_from(other, source, 1, 5.0, 0.0, 0.0);
  poll_once(source, 1, frame);
  EXPECT_EQ(source.counters().foreign.load(), 1U);
  EXPECT_EQ(frame.state[0], SignalState::kNoData);
  send_from(allowed, source, 1, 6.0, 0.0, 0.0);
  poll_once(source, 2, frame);
  EXPECT_EQ(source.counters().datagrams.load(), 1U);
  EXPECT_DOUBLE_EQ(frame.values[0], 6.0);
  net::UdpSocket second_host(net::make_endpoint("127.0.0.2", 0));  // any port of it
  send_from(second_host, source, 2, 7.0, 0.0, 0.0);
  poll_once(source, 3, frame);
  EXPECT_DOUBLE_EQ(frame.values[0], 7.0);
}

TEST(UdpSource, NeedsOneToSixteenSenders) {
  const auto local = net::make_endpoint("127.0.0.1", 0);
  EXPECT_THROW(UdpSignalSource(local, {{0, 0}}, {}), std::invalid_argument);
  EXPECT_THROW(UdpSignalSource(local, {{0, 0}}, std::vector<net::Endpoint>(17, local)),
               std::invalid_argument);
}

TEST(UdpSource, BindFailureNamesTheAddress) {
  const std::vector<net::Endpoint> senders{net::make_endpoint("127.0.0.1", 0)};
  const UdpSignalSource first(net::make_endpoint("127.0.0.1", 0), {{0, 0}}, senders);
  try {
    const UdpSignalSource second(first.local(), {{0, 0}}, senders);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind 127.0.0.1:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(net::make_endpoint("localhost", 1), std::invalid_argument);
}

}  // namespace
}  // namespace mpos::udp
