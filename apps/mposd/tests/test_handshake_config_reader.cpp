#include <gtest/gtest.h>

#include "config_test_fixture.hpp"

namespace mpos::config {
namespace {

using Handshake = DaemonConfigTest;

const std::string kAllLines =
    "handshake:\n"
    "  source: gpio\n"
    "  gpio:\n"
    "    consumer: cell-3\n"
    "    request: {line: rq, active_low: true, debounce_ms: 7}\n"
    "    done: {line: dn}\n"
    "    fault: {line: ft, active_low: true}\n"
    "    in_tolerance: {line: it}\n"
    "    camera_trigger: {line: ct, active_low: false}\n";

TEST_F(Handshake, GpioLinesAreReadIntoTheDriversConfig) {
  const DaemonConfig c = load(control() + kAllLines);
  const HandshakeConfig& h = c.handshake;
  EXPECT_EQ(h.source, HandshakeSource::kGpio);
  EXPECT_NE(h.where.find(":3:"), std::string::npos) << h.where;
  EXPECT_EQ(h.gpio.consumer, "cell-3");
  EXPECT_EQ(h.gpio.request_debounce_ms, 7);
  EXPECT_EQ(h.gpio.line(HandshakeLine::kRequest).name, "rq");
  EXPECT_TRUE(h.gpio.line(HandshakeLine::kRequest).active_low);
  EXPECT_EQ(h.gpio.line(HandshakeLine::kDone).name, "dn");
  EXPECT_FALSE(h.gpio.line(HandshakeLine::kDone).active_low);
  EXPECT_EQ(h.gpio.line(HandshakeLine::kFault).name, "ft");
  EXPECT_TRUE(h.gpio.line(HandshakeLine::kFault).active_low);
  EXPECT_EQ(h.gpio.line(HandshakeLine::kInTolerance).name, "it");
  EXPECT_EQ(h.gpio.line(HandshakeLine::kCameraTrigger).name, "ct");
}

TEST_F(Handshake, LinesLeftOutAreNotUsedAndTheDefaultsHold) {
  const DaemonConfig c = load(control() + "handshake: {source: gpio, gpio: {done: {line: dn}}}\n");
  const gpiod::GpioHandshakeConfig defaults;
  EXPECT_EQ(c.handshake.gpio.consumer, defaults.consumer);
  EXPECT_EQ(c.handshake.gpio.request_debounce_ms, 0);
  EXPECT_TRUE(c.handshake.gpio.line(HandshakeLine::kRequest).name.empty());
  EXPECT_EQ(c.handshake.gpio.line(HandshakeLine::kDone).name, "dn");
}

TEST_F(Handshake, TheDefaultIsTheRsiHandshake) {
  EXPECT_EQ(load(control()).handshake.source, HandshakeSource::kRsi);
  EXPECT_TRUE(load(control()).handshake.where.empty());
  const DaemonConfig c = load(control() +
                              "robot: {input_tags: [In.i1], request_tag: In.i1, done_tag: Out.o1}\n"
                              "handshake: {source: rsi}\n");
  EXPECT_EQ(c.handshake.source, HandshakeSource::kRsi);
  EXPECT_EQ(c.robot.done_tag, "Out.o1");
}

TEST_F(Handshake, GpioAndRsiHandshakeTagsTogetherAreRefusedNamingBoth) {
  const std::string robot =
      "robot:\n"
      "  input_tags: [In.i1]\n"
      "  fault_tag: Out.o2\n";  // line 4, column 14
  const std::string e = expect_error(control() + robot + kAllLines, 6,
                                     "'handshake.source': gpio, but robot.fault_tag is set too");
  EXPECT_NE(e.find(":4:14)"), std::string::npos) << e;
}

TEST_F(Handshake, BadHandshakeKeysAreRefusedNamingTheKeyAndLine) {
  const std::string h = control() + "handshake: {source: gpio, gpio: ";
  expect_error(control() + "handshake: {source: can}\n", 2, "expected one of rsi, gpio");
  expect_error(control() + "handshake: {source: gpio}\n", 2, "set handshake.gpio");
  expect_error(control() + "handshake: {gpio: {done: {line: dn}}}\n", 2,
               "'handshake.gpio': only for source: gpio");
  expect_error(control() + "handshake: {source: gpio, pins: 3}\n", 2,
               "unknown key 'handshake.pins'");
  expect_error(h + "{}}\n", 2, "'handshake.gpio': no lines");
  expect_error(h + "{ready: {line: r}}}\n", 2, "unknown key 'handshake.gpio.ready'");
  expect_error(h + "{consumer: '', done: {line: dn}}}\n", 2,
               "'handshake.gpio.consumer': must not be empty");
  expect_error(h + "{done: {active_low: true}}}\n", 2, "'handshake.gpio.done.line': missing");
  expect_error(h + "{done: {line: ''}}}\n", 2, "a GPIO line name has 1..31 characters");
  expect_error(h + "{done: {line: " + std::string(32, 'a') + "}}}\n", 2, "1..31 characters");
  expect_error(h + "{done: {line: dn, debounce_ms: 5}}}\n", 2,
               "unknown key 'handshake.gpio.done.debounce_ms'");
  expect_error(h + "{request: {line: rq, debounce_ms: 1001}}}\n", 2,
               "'handshake.gpio.request.debounce_ms': 1001 is outside [0, 1000]");
  expect_error(h + "{request: {line: rq, active_low: maybe}}}\n", 2, "expected true or false");
  const std::string twice = control() +
                            "handshake:\n"
                            "  source: gpio\n"
                            "  gpio:\n"
                            "    done: {line: x1}\n"
                            "    fault: {line: x1}\n";
  const std::string e = expect_error(twice, 6, "line 'x1' is another handshake line's too");
  EXPECT_NE(e.find(":5:18)"), std::string::npos) << e;
}

}  // namespace
}  // namespace mpos::config
