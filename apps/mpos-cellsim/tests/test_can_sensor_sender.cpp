// --sensors can against the driver's fake port: what goes on the bus for each reading, fault and
// `can` request, read back with the driver's own decoder.

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "can_sensor_sender.hpp"
#include "commands.hpp"
#include "fake_can_port.hpp"

namespace mpos::cellsim {
namespace {

using socketcan::CanMessage;
using socketcan::test::FakeCanPort;

constexpr std::uint32_t kBase = 0x180;
constexpr std::int64_t kMs = 1'000'000;
const std::vector<std::string> kNames{"s1", "s2", "s3", "s4"};

class CanSensorSenderTest : public ::testing::Test {
 protected:
  explicit CanSensorSenderTest(bool fd = false) {
    auto port = std::make_unique<FakeCanPort>("vcan0");
    port_ = port.get();
    sender_ = std::make_unique<CanSensorSender>(std::move(port), kBase, fd, counters_);
  }

  void send(std::int64_t now_ns) { sender_->send(readings_, faults_, now_ns); }
  void request(const std::string& line) { sender_->apply(parse_command(line, kNames)); }

  // The value sensor `index` sent in frame `m`, decoded as mposd decodes it.
  static double value_of(const CanMessage& m, std::size_t index) {
    double v = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(socketcan::decode(CanSensorSender::layout(kBase, index),
                                  std::span<const std::uint8_t>(m.data.data(), m.length), v));
    return v;
  }

  std::vector<std::uint32_t> sent_ids() const {
    std::vector<std::uint32_t> ids;
    for (const CanMessage& m : port_->sent) {
      ids.push_back(m.error ? 0xFFFFFFFFU : m.id.value);
    }
    return ids;
  }

  Counters counters_;
  FakeCanPort* port_ = nullptr;
  std::unique_ptr<CanSensorSender> sender_;
  std::array<double, 4> readings_{52.3456, 61.25, -1.5, 88.0};
  std::array<sim::SensorFault, 4> faults_{};
};

TEST_F(CanSensorSenderTest, OpensThePortAtOnce) {
  EXPECT_EQ(port_->opens, 1);
  EXPECT_TRUE(port_->is_open);
}

TEST(CanSensorSender, AnInterfaceThatDoesNotOpenIsAnErrorNamingIt) {
  auto port = std::make_unique<FakeCanPort>("vcan7");
  port->fail_open = true;
  Counters counters;
  try {
    CanSensorSender sender(std::move(port), kBase, false, counters);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--can-interface vcan7"), std::string::npos) << what;
    EXPECT_NE(what.find("the interface is down"), std::string::npos) << what;
  }
}

TEST_F(CanSensorSenderTest, EachSensorSendsItsOwnIdWithTheValueInMicrometres) {
  send(0);
  ASSERT_EQ(port_->sent.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    const CanMessage& m = port_->sent[i];
    EXPECT_EQ(m.id.value, kBase + i);
    EXPECT_FALSE(m.id.extended);
    EXPECT_FALSE(m.error);
    EXPECT_FALSE(m.fd);
    EXPECT_EQ(m.length, 8);
    EXPECT_NEAR(value_of(m, i), readings_[i], 0.0005);
  }
  // Bytes 0..3 little-endian signed: 52.3456 mm is 52346 µm = 0x0000CC7A, −1.5 mm is −1500 µm.
  EXPECT_EQ(port_->sent[0].data[0], 0x7A);
  EXPECT_EQ(port_->sent[0].data[1], 0xCC);
  EXPECT_EQ(port_->sent[0].data[2], 0x00);
  EXPECT_EQ(port_->sent[0].data[3], 0x00);
  EXPECT_EQ(port_->sent[2].data[0], 0x24);
  EXPECT_EQ(port_->sent[2].data[1], 0xFA);
  EXPECT_EQ(port_->sent[2].data[2], 0xFF);
  EXPECT_EQ(port_->sent[2].data[3], 0xFF);
  EXPECT_EQ(port_->sent[0].data[4], 0x00);  // the rest of the frame stays zero
  EXPECT_EQ(counters_.can_frames, 4U);
}

TEST_F(CanSensorSenderTest, ADeadSensorIsSilentAndAFrozenOneKeepsSending) {
  faults_[1] = sim::SensorFault::kDead;
  readings_[1] = 0.0;  // what the cell reads for a dead sensor
  faults_[3] = sim::SensorFault::kFrozen;
  send(0);
  EXPECT_EQ(sent_ids(), (std::vector<std::uint32_t>{kBase, kBase + 2, kBase + 3}));
  EXPECT_EQ(counters_.can_frames, 3U);
  EXPECT_EQ(counters_.can_unencodable, 0U);
}

TEST_F(CanSensorSenderTest, AReadingThatDoesNotEncodeIsNotSent) {
  readings_[0] = std::numeric_limits<double>::quiet_NaN();
  readings_[1] = 3.0e6;  // beyond an int32 of µm (±2147 m): would saturate
  readings_[2] = -std::numeric_limits<double>::infinity();
  send(0);
  EXPECT_EQ(sent_ids(), (std::vector<std::uint32_t>{kBase + 3}));
  EXPECT_EQ(counters_.can_unencodable, 3U);
  EXPECT_EQ(counters_.can_frames, 1U);
}

TEST_F(CanSensorSenderTest, AFailedWriteCountsAsASendError) {
  port_->write_error = ENOBUFS;
  send(0);
  EXPECT_EQ(counters_.send_errors, 4U);
  EXPECT_EQ(counters_.can_frames, 0U);
}

TEST_F(CanSensorSenderTest, CanErrorReplacesTheNextPeriodsWithAnErrorFrame) {
  request("can error 2");
  EXPECT_EQ(sender_->error_periods_left(), 2);
  send(0);
  send(4 * kMs);
  ASSERT_EQ(port_->sent.size(), 2U);
  for (const CanMessage& m : port_->sent) {
    EXPECT_TRUE(m.error);
    EXPECT_FALSE(m.fd);
    EXPECT_EQ(m.length, CAN_ERR_DLC);
    EXPECT_NE(m.error_class & CAN_ERR_PROT, 0U);
    EXPECT_NE(m.error_class & CAN_ERR_BUSERROR, 0U);
    EXPECT_EQ(m.error_class & CAN_ERR_BUSOFF, 0U);
  }
  send(8 * kMs);
  EXPECT_EQ(port_->sent.size(), 6U);  // data again
  EXPECT_FALSE(port_->sent[2].error);
  EXPECT_EQ(counters_.can_error_frames, 2U);
  EXPECT_EQ(sender_->error_periods_left(), 0);
}

TEST_F(CanSensorSenderTest, BusOffIsSilenceBetweenTheBusOffAndRestartedFrames) {
  request("can busoff 100");
  EXPECT_TRUE(sender_->bus_off());
  send(1000 * kMs);
  ASSERT_EQ(port_->sent.size(), 1U);
  EXPECT_TRUE(port_->sent[0].error);
  EXPECT_NE(port_->sent[0].error_class & CAN_ERR_BUSOFF, 0U);
  for (std::int64_t t = 1004; t < 1100; t += 4) {
    send(t * kMs);
  }
  EXPECT_EQ(port_->sent.size(), 1U) << "nothing goes out while the bus is off";
  EXPECT_TRUE(sender_->bus_off());
  send(1100 * kMs);
  ASSERT_EQ(port_->sent.size(), 6U);
  EXPECT_TRUE(port_->sent[1].error);
  EXPECT_NE(port_->sent[1].error_class & CAN_ERR_RESTARTED, 0U);
  EXPECT_EQ(port_->sent[2].id.value, kBase);
  EXPECT_FALSE(sender_->bus_off());
  EXPECT_EQ(counters_.can_error_frames, 2U);
}

class CanFdSensorSenderTest : public CanSensorSenderTest {
 protected:
  CanFdSensorSenderTest() : CanSensorSenderTest(true) {}
};

TEST_F(CanFdSensorSenderTest, SendsCanFdFramesButClassicErrorFrames) {
  send(0);
  ASSERT_EQ(port_->sent.size(), 4U);
  EXPECT_TRUE(port_->sent[0].fd);
  EXPECT_NEAR(value_of(port_->sent[1], 1), readings_[1], 0.0005);
  request("can error 1");
  send(4 * kMs);
  ASSERT_EQ(port_->sent.size(), 5U);
  EXPECT_TRUE(port_->sent[4].error);
  EXPECT_FALSE(port_->sent[4].fd);
}

TEST(CanCommands, ParseAndRefuseBadCounts) {
  Command c = parse_command("can error 3", kNames);
  EXPECT_EQ(c.kind, CommandKind::kCanError);
  EXPECT_EQ(c.count, 3);
  c = parse_command("can busoff 250", kNames);
  EXPECT_EQ(c.kind, CommandKind::kCanBusOff);
  EXPECT_EQ(c.delay_ms, 250);
  EXPECT_THROW(parse_command("can error 0", kNames), std::invalid_argument);
  EXPECT_THROW(parse_command("can busoff", kNames), std::invalid_argument);
  EXPECT_THROW(parse_command("can melt", kNames), std::invalid_argument);
}

}  // namespace
}  // namespace mpos::cellsim
