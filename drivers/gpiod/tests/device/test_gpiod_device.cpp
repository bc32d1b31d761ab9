// The GPIO handshake on the real kernel, through libgpiod, against one gpio-sim chip
// (Documentation/admin-guide/gpio/gpio-sim.rst) whose 8 lines are named in order mpos-request,
// mpos-done, mpos-fault, mpos-in-tolerance, mpos-camera-trigger and three unnamed ones.
//   MPOS_GPIO_SIM_DIR  that chip's sysfs dir, holding sim_gpioN/pull and sim_gpioN/value
//   MPOS_GPIO_CHIP     its character device, /dev/gpiochipN
// Without them every case skips. The simulator plays the wire: writing "pull-up" or
// "pull-down" to sim_gpioN/pull moves an input (and raises its edge interrupt); sim_gpioN/value
// shows what an output drives. Runs in the PREEMPT_RT VM tier; the cases share the chip, so
// ctest runs them one at a time.

#include <poll.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "handshake_fixture.hpp"
#include "mpos/gpiod/libgpiod_backend.hpp"
#include "mpos/hal/clock.hpp"

namespace mpos::gpiod {
namespace {

using ::testing::HasSubstr;

// Offsets of the handshake lines on the simulated chip.
constexpr unsigned kRequestOffset = 0;
constexpr unsigned kDoneOffset = 1;
constexpr unsigned kFaultOffset = 2;
constexpr unsigned kInToleranceOffset = 3;

// An edge appears within this after the pull is written, or never.
constexpr int kEdgeWaitMs = 2000;

class GpiodDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("MPOS_GPIO_SIM_DIR");
    const char* chip = std::getenv("MPOS_GPIO_CHIP");
    if (dir == nullptr || chip == nullptr) {
      GTEST_SKIP() << "MPOS_GPIO_SIM_DIR and MPOS_GPIO_CHIP are not set: these cases need a "
                      "gpio-sim chip (the PREEMPT_RT VM tier sets one up)";
    }
    sim_dir_ = dir;
    chip_ = chip;
    set_pull(kRequestOffset, false);
  }

  static GpioHandshakeConfig config() {
    GpioHandshakeConfig c = test::all_lines_config();
    c.consumer = "mpos-device-test";
    return c;
  }

  std::string attr(unsigned offset, const char* name) const {
    return sim_dir_ + "/sim_gpio" + std::to_string(offset) + "/" + name;
  }

  void set_pull(unsigned offset, bool up) const {
    std::ofstream out(attr(offset, "pull"));
    out << (up ? "pull-up" : "pull-down");
    out.close();
    ASSERT_TRUE(out) << "cannot write " << attr(offset, "pull");
  }

  int sim_value(unsigned offset) const {
    std::ifstream in(attr(offset, "value"));
    int v = -1;
    in >> v;
    return v;
  }

  // The chip's name as the search lists it: gpiochipN.
  std::string chip_name() const { return chip_.substr(chip_.rfind('/') + 1); }

  // Moves the request wire with its pull and returns the edge's timestamp, checked to be the
  // kernel's, on CLOCK_MONOTONIC, between the write and the read that saw it.
  std::int64_t pull_and_see_edge(GpioHandshake& io, bool up) const {
    const std::int64_t before = monotonic_ns();
    set_pull(kRequestOffset, up);
    pollfd p{io.event_fd(HandshakeLine::kRequest), POLLIN | POLLPRI, 0};
    EXPECT_EQ(::poll(&p, 1, kEdgeWaitMs), 1) << "no edge on mpos-request after pull " << up;
    LineLevel level;
    EXPECT_TRUE(io.read(HandshakeLine::kRequest, level));
    const std::int64_t after = monotonic_ns();
    EXPECT_EQ(level.high, up);
    EXPECT_GE(level.changed_ns, before);
    EXPECT_LE(level.changed_ns, after);
    return level.changed_ns;
  }

  std::string sim_dir_;
  std::string chip_;
};

TEST_F(GpiodDevice, TheBackendFindsTheLinesOnTheSimulatedChip) {
  const auto backend = make_libgpiod_backend();
  const LineSearch search = backend->find_line("mpos-done");
  ASSERT_TRUE(search.found.has_value());
  EXPECT_EQ(search.found->chip, chip_);
  EXPECT_EQ(search.found->offset, kDoneOffset);
}

TEST_F(GpiodDevice, RequestEdgesComeWithKernelTimestampsInOrderOnTheMonotonicClock) {
  GpioHandshake io(config(), make_libgpiod_backend());
  io.start();
  LineLevel level;
  ASSERT_TRUE(io.read(HandshakeLine::kRequest, level));
  EXPECT_FALSE(level.high);

  const std::int64_t rise_ns = pull_and_see_edge(io, true);
  const std::int64_t fall_ns = pull_and_see_edge(io, false);
  EXPECT_GT(fall_ns, rise_ns);
  EXPECT_EQ(io.health().state, DeviceState::kOpen);
}

TEST_F(GpiodDevice, OutputsReadBackFromTheSimulator) {
  GpioHandshakeConfig c = config();
  c.line(HandshakeLine::kFault).active_low = true;
  GpioHandshake io(c, make_libgpiod_backend());
  io.start();
  EXPECT_EQ(sim_value(kDoneOffset), 0);
  EXPECT_EQ(sim_value(kFaultOffset), 1);  // active-low, logically low
  EXPECT_EQ(sim_value(kInToleranceOffset), 0);

  io.write(HandshakeLine::kDone, true);
  io.write(HandshakeLine::kFault, true);
  io.write(HandshakeLine::kInTolerance, true);
  EXPECT_EQ(sim_value(kDoneOffset), 1);
  EXPECT_EQ(sim_value(kFaultOffset), 0);
  EXPECT_EQ(sim_value(kInToleranceOffset), 1);

  io.write(HandshakeLine::kDone, false);
  io.write(HandshakeLine::kFault, false);
  io.write(HandshakeLine::kInTolerance, false);
  EXPECT_EQ(sim_value(kDoneOffset), 0);
  EXPECT_EQ(sim_value(kFaultOffset), 1);
  EXPECT_EQ(sim_value(kInToleranceOffset), 0);
  EXPECT_EQ(io.health().state, DeviceState::kOpen);
}

TEST_F(GpiodDevice, AMissingLineNameIsADeviceErrorListingTheChips) {
  GpioHandshakeConfig c = config();
  c.line(HandshakeLine::kRequest).name = "mpos-no-such-line";
  GpioHandshake io(c, make_libgpiod_backend());
  try {
    io.start();
    FAIL() << "started without the line";
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("handshake.request: GPIO line 'mpos-no-such-line' not found"));
    EXPECT_THAT(e.what(), HasSubstr(chip_name() + " ["));
  }
}

TEST_F(GpiodDevice, ALineHeldByAnotherRequestIsBusy) {
  GpioHandshake first(config(), make_libgpiod_backend());
  first.start();
  GpioHandshakeConfig c = config();
  c.consumer = "mpos-second";
  GpioHandshake second(c, make_libgpiod_backend());
  try {
    second.start();
    FAIL() << "requested lines another request holds";
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is busy: requested by 'mpos-device-test'"));
  }
}

}  // namespace
}  // namespace mpos::gpiod
