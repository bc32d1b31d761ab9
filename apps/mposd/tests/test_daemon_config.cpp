#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "config_test_fixture.hpp"
#include "daemon_config.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::config {
namespace {

TEST_F(DaemonConfigTest, TheShippedExampleLoadsWithItsValues) {
  const std::string example =
      read_file(std::string(MPOS_SOURCE_DIR) + "/board/config/mposd.example.yaml");
  ASSERT_NE(example.find("/run/mpos/mposd.sock"), std::string::npos);
  const DaemonConfig c =
      load(replace_all(example, "/run/mpos/mposd.sock", (dir_ / "mposd.sock").string()));
  EXPECT_EQ(c.robot.cycle_ms, 12);
  EXPECT_EQ(c.robot.mode, CorrectionMode::kRelative);
  EXPECT_EQ(c.robot.dofs.size(), 3U);
  ASSERT_EQ(c.signals.size(), 4U);
  EXPECT_EQ(c.signals[0].tag, "AK.A1");
  EXPECT_DOUBLE_EQ(c.signals[0].max_jump, 2.0);
  EXPECT_DOUBLE_EQ(c.signals[3].timeout_ms, 50.0);
  EXPECT_EQ(c.control.mode, 0660);
  EXPECT_EQ(c.robot.done_tag, "Out.o1");
  EXPECT_EQ(c.rt.rsi.priority, 90);
  EXPECT_EQ(c.robot.robot_port, 0);
  EXPECT_FALSE(c.robot.holdon);
  ASSERT_EQ(c.udp_stream.senders.size(), 1U);
  EXPECT_EQ(c.udp_stream.senders[0].address, "127.0.0.1");
}

// The sensor cell: four CAN distance sensors as mpos-cellsim sends them, a camera, GPIO handshake.
TEST_F(DaemonConfigTest, TheSensorCellExampleLoadsWithItsValues) {
  const std::string example =
      read_file(std::string(MPOS_SOURCE_DIR) + "/board/config/mposd.sensor-cell.example.yaml");
  ASSERT_NE(example.find("/run/mpos/mposd.sock"), std::string::npos);
  const DaemonConfig c =
      load(replace_all(example, "/run/mpos/mposd.sock", (dir_ / "mposd.sock").string()));
  ASSERT_EQ(c.signals.size(), 7U);
  for (std::size_t i = 0; i < 4; ++i) {
    const SignalConfig& d = c.signals[i];
    EXPECT_EQ(d.source, SourceKind::kCan) << d.name;
    EXPECT_EQ(d.can.interface, "vcan0") << d.name;
    EXPECT_EQ(d.can.layout.id.value, 0x180U + i) << d.name;  // as mpos-cellsim sends sensor i
    EXPECT_EQ(d.can.layout.byte_offset, 0) << d.name;
    EXPECT_EQ(d.can.layout.length, 4) << d.name;
    EXPECT_EQ(d.can.layout.order, socketcan::ByteOrder::kLittle) << d.name;
    EXPECT_TRUE(d.can.layout.is_signed) << d.name;
    EXPECT_DOUBLE_EQ(d.can.layout.scale, 0.001) << d.name;
    EXPECT_EQ(d.can.unit, "mm") << d.name;
  }
  ASSERT_EQ(c.cameras.size(), 1U);
  const v4l2::CameraConfig& cam = c.cameras[0].config;
  EXPECT_EQ(cam.capture.device, "/dev/video0");
  ASSERT_EQ(cam.features.size(), 2U);
  EXPECT_EQ(cam.features[0].kind, v4l2::FeatureKind::kBlob);
  EXPECT_EQ(cam.features[1].kind, v4l2::FeatureKind::kEdge);
  EXPECT_EQ(cam.features[0].outputs[1].frame_index, 5U);  // hole_y
  EXPECT_DOUBLE_EQ(cam.features[0].outputs[1].scale, 0.05);
  EXPECT_EQ(cam.features[1].outputs[0].frame_index, 6U);  // edge_x
  EXPECT_EQ(c.signals[4].camera.unit, "mm");
  EXPECT_EQ(c.handshake.source, HandshakeSource::kGpio);
  const gpiod::GpioHandshakeConfig& g = c.handshake.gpio;
  EXPECT_EQ(g.line(HandshakeLine::kRequest).name, "mpos-request");
  EXPECT_TRUE(g.line(HandshakeLine::kRequest).active_low);
  EXPECT_EQ(g.request_debounce_ms, 5);
  EXPECT_EQ(g.line(HandshakeLine::kDone).name, "mpos-done");
  EXPECT_EQ(g.line(HandshakeLine::kFault).name, "mpos-fault");
  EXPECT_EQ(g.line(HandshakeLine::kInTolerance).name, "mpos-in-tolerance");
  EXPECT_EQ(g.line(HandshakeLine::kCameraTrigger).name, "mpos-camera-trigger");
  EXPECT_TRUE(c.robot.request_tag.empty());
}

TEST_F(DaemonConfigTest, LeftOutKeysTakeTheDefaults) {
  const DaemonConfig c = load(control());
  EXPECT_EQ(c.robot.listen_port, 49152);
  EXPECT_EQ(c.robot.robot_port, 0);
  EXPECT_FALSE(c.robot.holdon);
  EXPECT_DOUBLE_EQ(c.controller.kp, 0.2);
  EXPECT_TRUE(c.signals.empty());
}

// The default socket is /run/mpos/mposd.sock: /run/mpos need not exist yet (systemd makes it
// for the service, start-up by hand makes it), so the config checks on any box.
TEST_F(DaemonConfigTest, AnEmptyMapTakesTheDefaultSocket) {
  EXPECT_EQ(load("{}\n").control.socket, "/run/mpos/mposd.sock");
}

TEST_F(DaemonConfigTest, RejectsUnknownKeysWithTheirLine) {
  expect_error("robot:\n  cycle_ms: 4\n  cylce: 4\n", 3, "unknown key 'robot.cylce'");
  expect_error("robto: {}\n", 1, "unknown key 'robto'");
}

TEST_F(DaemonConfigTest, RejectsBadValues) {
  expect_error("robot:\n  cycle_ms: 8\n", 2, "4 ms");
  expect_error("robot:\n  cycle_ms: fast\n", 2, "expected a whole number");
  expect_error("robot:\n  correction_mode: sideways\n", 2, "relative, absolute");
  expect_error("robot:\n  dofs: [X, Q]\n", 2, "unknown DOF 'Q'");
  expect_error("controller:\n  kp: nan\n", 2, "finite number");
  expect_error("controller:\n  kp: 3\n", 2, "outside");
  expect_error("rt:\n  lock_memory: maybe\n", 2, "true or false");
  expect_error("control:\n  mode: \"rw\"\n", 2, "octal");
}

TEST_F(DaemonConfigTest, RejectsInconsistentSignals) {
  const std::string robot = "robot:\n  input_tags: [AK.A1]\n";
  expect_error(robot + "signals:\n  - {name: s1, source: rsi, tag: AK.A9}\n", 4,
               "not one of robot.input_tags");
  expect_error(robot + "signals:\n  - {name: s1, source: rsi}\n", 4, "'signals[0].tag': missing");
  expect_error(robot + "signals:\n  - {name: s1, source: udp}\n", 4, "channel");
  expect_error(robot +
                   "signals:\n  - {name: s1, source: rsi, tag: AK.A1}\n  - "
                   "{name: s1, source: rsi, "
                   "tag: AK.A1}\n",
               5, "defined twice");
  expect_error(robot + "signals:\n  - {name: s1, source: rsi, tag: AK.A1, min: 5, max: 1}\n", 4,
               "greater than min");
  expect_error("signals:\n  - {name: s1, source: replay}\n", 2, "replay.trace");
  expect_error("signals:\n  - {name: \"s 1\", source: udp, channel: 0}\n", 2, "[A-Za-z0-9_.-]+");
}

TEST_F(DaemonConfigTest, RejectsAControllerFasterThanTheSafetyLimit) {
  expect_error("controller:\n  max_speed_mm_s: 100\n", 2, "exceeds limits.max_step_mm");
}

TEST_F(DaemonConfigTest, ReadsTheOneSideApproach) {
  const DaemonConfig c =
      load(control() + "controller:\n  approach: [+X, -Z, +A]\n  approach_overshoot_mm: 0.5\n");
  ASSERT_EQ(c.controller.approach.size(), 3U);
  EXPECT_EQ(c.controller.approach[0], std::make_pair(Dof::X, 1));
  EXPECT_EQ(c.controller.approach[1], std::make_pair(Dof::Z, -1));
  EXPECT_EQ(c.controller.approach[2], std::make_pair(Dof::A, 1));
  EXPECT_DOUBLE_EQ(c.controller.approach_overshoot_mm, 0.5);
  EXPECT_DOUBLE_EQ(c.controller.approach_overshoot_deg, 0.03);  // the default
  EXPECT_TRUE(load(control()).controller.approach.empty());
  expect_error("controller:\n  approach: [X]\n", 2, "'X' is not a DOF with the sign");
  expect_error("controller:\n  approach: [+Q]\n", 2, "'+Q' is not a DOF");
  expect_error("controller:\n  approach: [+X, -X]\n", 2, "X is listed twice");
  expect_error("controller:\n  approach_overshoot_mm: 0\n", 2, "approach_overshoot_mm");
  // The far point must leave room in the offset limit for the part's own offset.
  expect_error("controller:\n  approach: [+X]\n  approach_overshoot_mm: 3\n", 2,
               "a quarter of limits.max_offset_mm");
}

TEST_F(DaemonConfigTest, ReadsAConveyorEncoder) {
  const std::string signals =
      "signals:\n  - {name: s1, source: udp, channel: 0}\n"
      "  - {name: belt, source: udp, channel: 1, model: false}\n";
  const DaemonConfig c = load(control() + signals +
                              "controller:\n  conveyor_dofs: [X]\n"
                              "  conveyor_encoder: {signal: belt, direction: [0.5, 0, 0]}\n");
  EXPECT_EQ(c.controller.conveyor_encoder.signal, "belt");
  EXPECT_DOUBLE_EQ(c.controller.conveyor_encoder.direction[0], 0.5);
  EXPECT_TRUE(load(control()).controller.conveyor_encoder.signal.empty());
  const std::string head = signals + "controller:\n  conveyor_dofs: [X]\n  conveyor_encoder: ";
  expect_error(head + "{signal: nope, direction: [1, 0, 0]}\n", 6, "not one of the configured");
  expect_error(head + "{signal: s1, direction: [1, 0, 0]}\n", 6, "must be `model: false`");
  expect_error(head + "{signal: belt}\n", 6, "direction");
  expect_error(head + "{signal: belt, direction: [1, 0]}\n", 6, "[DX, DY, DZ]");
  expect_error(head + "{signal: belt, direction: [0, 0, 0]}\n", 6, "not all zero");
  expect_error(head + "{signal: belt, direction: [x, 0, 0]}\n", 6, "finite number");
  expect_error(signals + "controller:\n  conveyor_encoder: {signal: belt, direction: [1, 0, 0]}\n",
               5, "needs controller.conveyor_dofs");
}

TEST_F(DaemonConfigTest, ChecksTheTrainingAndPositioningKeys) {
  expect_error("robot:\n  input_tags: [AK.A1]\n  request_tag: In.i1\n", 3, "not one of");
  expect_error("training:\n  dofs: [X, B]\n", 2, "robot.dofs does not drive");
  expect_error("training:\n  speed_mm_s: 60\n", 2, "training speed exceeds");
  expect_error("training:\n  range_mm: 20\n", 2, "training range exceeds");
  expect_error("controller:\n  kind: pid\n", 2, "kind");
  expect_error("positioning:\n  tolerance_mm: -1\n", 2, "tolerance_mm");
  const DaemonConfig c = load(
      "robot:\n  input_tags: [In.i1]\n  request_tag: In.i1\npositioning:\n  "
      "hold_ms: "
      "200\ntraining:\n  dofs: [Y]\n  directory: /tmp/x\ncontroller:\n  kind: "
      "proportional\n" +
      control());
  EXPECT_EQ(c.robot.request_tag, "In.i1");
  EXPECT_DOUBLE_EQ(c.positioning.hold_ms, 200.0);
  EXPECT_EQ(c.training.dofs, std::vector<Dof>{Dof::Y});
  EXPECT_EQ(c.training.directory, "/tmp/x");
  EXPECT_EQ(c.controller.kind, ControllerKind::kProportional);
}

// yaml-cpp keeps the first of two equal keys; the second (here a limit of 1 km) was never read nor
// checked.
TEST_F(DaemonConfigTest, RejectsADuplicateKeyNamingBothPlaces) {
  const std::string what = expect_error("limits:\n  max_offset_mm: 10\n  max_offset_mm: 1e9\n", 3,
                                        "duplicate key 'limits.max_offset_mm'", 3);
  EXPECT_NE(what.find("first at " + dir_.string() + "/"), std::string::npos) << what;
  EXPECT_NE(what.find(".yaml:2:3)"), std::string::npos) << what;
  expect_error("robot: {cycle_ms: 12}\nlimits: {}\nrobot: {cycle_ms: 4}\n", 3,
               "duplicate key 'robot'", 1);
  expect_error("signals:\n  - {name: s1, source: udp, channel: 0, channel: 5}\n", 2,
               "duplicate key 'signals[0].channel'", 41);
  expect_error(
      "rt:\n  threads:\n    rsi: {priority: 90}\n    compute: {}\n    "
      "rsi: {}\n",
      5, "duplicate key 'rt.threads.rsi'", 5);
  // Equal as text, however quoted: MapReader looks keys up by their text.
  expect_error("limits:\n  max_step_mm: 0.1\n  \"max_step_mm\": 5\n", 3, "duplicate key");
}

TEST_F(DaemonConfigTest, RejectsKeysThatAreNotPlainNames) {
  expect_error("? [a, b] : 1\n", 1, "complex key");
  expect_error("robot:\n  ? [cycle_ms]\n  : 4\n", 2,
               "a complex key (a list used as a key) in 'robot'");
  expect_error("robot:\n  ? {cycle_ms: 4}\n  : 4\n", 2, "a complex key (a map used as a key)");
  expect_error("x: &k cycle_ms\nrobot:\n  *k : 4\n", 3, "an alias as a key");
  expect_error("robot:\n  ~: 4\n", 2, "an empty key");
}

TEST_F(DaemonConfigTest, RejectsASecondDocument) {
  expect_error("limits: {max_offset_mm: 10}\n---\nlimits: {max_offset_mm: 1e9}\n", 2,
               "a second YAML document");
}

TEST_F(DaemonConfigTest, RejectsADirectoryOrAHugeFileAsAWhole) {
  try {
    load_daemon_config(dir_.string());
    ADD_FAILURE() << "a directory was accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 0U);
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": is a directory, not a configuration file");
  }
  try {
    load_daemon_config("/dev/zero");  // never ends: must not be read without bound
    ADD_FAILURE() << "/dev/zero was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 16 MiB"), std::string::npos) << e.what();
  }
}

// mposd itself: bad input is exit status 2 with the reason on stderr.
TEST_F(DaemonConfigTest, MposdCheckExitsTwoWithTheReason) {
  const auto run = [&](const std::string& config, std::string& err) {
    const fs::path out = dir_ / "stderr.txt";
    const std::string cmd = std::string(MPOS_MPOSD) + " --check --config '" + config + "' 2>'" +
                            out.string() + "' >/dev/null";
    const int status = std::system(cmd.c_str());
    err = read_file(out);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string err;
  const std::string complex = write("? [a, b] : 1\n");
  EXPECT_EQ(run(complex, err), 2);
  EXPECT_NE(err.find(complex + ":1:3: a complex key"), std::string::npos) << err;
  EXPECT_EQ(run(dir_.string(), err), 2);
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
  const std::string dup = write("limits:\n  max_offset_mm: 10\n  max_offset_mm: 1e9\n");
  EXPECT_EQ(run(dup, err), 2);
  EXPECT_NE(err.find(dup + ":3:3: duplicate key"), std::string::npos) << err;
  EXPECT_EQ(run(write(control()), err), 0) << err;
}

// read_string_list compared each name with all before it: 200 000 tags took more than 20 s.
TEST_F(DaemonConfigTest, ChecksLongListsForDuplicatesInLinearTime) {
  std::string tags;
  for (int i = 0; i < 200000; ++i) {
    tags += (i == 0 ? "t" : ", t") + std::to_string(i);
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string what =
      expect_error("robot:\n  input_tags: [" + tags + ", t7]\n", 2, "'t7' is listed twice");
  EXPECT_NE(what.find(".yaml:2:44)"), std::string::npos) << what;  // first at: the first t7
  expect_error("robot:\n  input_tags: [" + tags + "]\n", 2, "200000 tags; RSI carries at most 32");
  std::cout << "two configurations of 200 000 tags checked in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  expect_error("training:\n  dofs: [X, Y, X]\n", 2, "'X' is listed twice");
  // Signals are counted before each is read and compared.
  std::string signals;
  for (int i = 0; i < 100000; ++i) {
    signals +=
        (i == 0 ? "{name: s" : ", {name: s") + std::to_string(i) + ", source: udp, channel: 0}";
  }
  expect_error("signals: [" + signals + "]\n", 1, "100000 signals; at most 64");
}

TEST_F(DaemonConfigTest, RejectsAddressesTheSocketsDoNotTake) {
  expect_error("robot:\n  listen_address: 300.1.1.1\n", 2,
               "'robot.listen_address': '300.1.1.1' is not an IPv4 address", 19);
  expect_error("robot:\n  robot_address: localhost\n", 2,
               "'robot.robot_address': 'localhost' is not an IPv4");
  expect_error("udp_stream:\n  listen_address: \"::1\"\n", 2,
               "'udp_stream.listen_address': '::1' is not an IPv4");
  const DaemonConfig c =
      load("robot: {listen_address: 127.0.0.1, robot_address: 10.0.0.2}\n" + control());
  EXPECT_EQ(c.robot.robot_address, "10.0.0.2");
}

TEST_F(DaemonConfigTest, RejectsInputTagsTheRsiLinkRefuses) {
  std::string tags;
  for (int i = 0; i < 32; ++i) {
    tags += (i == 0 ? "t" : ", t") + std::to_string(i);
  }
  EXPECT_EQ(load("robot:\n  input_tags: [" + tags + "]\n" + control()).robot.input_tags.size(),
            32U);
  expect_error("robot:\n  input_tags: [" + tags + ", t32]\n", 2, "33 tags; RSI carries at most 32");
  expect_error("robot:\n  input_tags: [AK.A1, 1x]\n", 2, "'robot.input_tags': RSI tag \"1x\"", 23);
  expect_error("robot:\n  input_tags:\n    - DiL\n    - DiL.x\n", 4, "both as a text element");
  expect_error("robot:\n  input_tags: [A.b.c]\n", 2, "more than one '.'");
  expect_error("robot:\n  input_tags: [" + std::string(32, 'a') + "]\n", 2, "longer than 31");
}

TEST_F(DaemonConfigTest, RejectsASensorTypeTheReplyCannotCarry) {
  for (const std::string& bad :
       std::vector<std::string>{"'a\"b'", "\"a<b\"", "\"a>b\"", "\"a&b\"", "\"a'b\"", "\"é\"",
                                "\"\"", "\"a\\tb\"", std::string(32, 'x')}) {
    expect_error("robot:\n  sensor_type: " + bad + "\n", 2, "'robot.sensor_type': RSI sensor Type",
                 16);
  }
  EXPECT_EQ(
      load("robot:\n  sensor_type: " + std::string(31, 'x') + "\n" + control()).robot.sensor_type,
      std::string(31, 'x'));
  // 5 MB: refused, and the message stays short.
  const std::string what =
      expect_error("robot:\n  sensor_type: " + std::string(5'000'000, 'x') + "\n", 2,
                   "longer than 31 characters");
  EXPECT_LT(what.size(), 1000U);
}

TEST_F(DaemonConfigTest, RejectsOutputTagsTheReplyCannotCarry) {
  expect_error("robot:\n  status_tag: DiO\n  done_tag: DiO\n", 3,
               "'robot.done_tag': RSI tag \"DiO\": listed twice");
  expect_error("robot:\n  status_tag: RKorr.X\n", 2,
               "'robot.status_tag': RSI output tag \"RKorr\": that element is "
               "written by mpos itself");
  expect_error("robot:\n  fault_tag: IPOC\n", 2, "'robot.fault_tag'");
  expect_error("robot:\n  done_tag: Out.9\n", 2, "'robot.done_tag': RSI tag \"Out.9\"");
  expect_error("robot:\n  status_tag: Out\n  fault_tag: Out.o2\n", 3, "both as a text element");
}

TEST_F(DaemonConfigTest, RejectsUdpChannelsBeyondTheDatagram) {
  expect_error("signals:\n  - {name: s1, source: udp, channel: 64}\n", 2, "64 is outside [0, 63]");
  EXPECT_EQ(
      load("signals:\n  - {name: s1, source: udp, channel: 63}\n" + control()).signals[0].channel,
      63);
}

TEST_F(DaemonConfigTest, RejectsTheUdpStreamOnTheRobotsPort) {
  const std::string udp = "signals:\n  - {name: s1, source: udp, channel: 0}\n";
  expect_error(udp + "udp_stream: {port: 49152}\n", 3, "is robot.listen_port too");
  expect_error(udp +
                   "robot: {listen_address: 127.0.0.1, listen_port: "
                   "49300}\nudp_stream: {port: 49300}\n",
               4, "is robot.listen_port too");
  // Different addresses of the host may share a port.
  load(udp +
       "robot: {listen_address: 127.0.0.2, listen_port: 49300}\nudp_stream: "
       "{port: 49300}\n" +
       control());
}

TEST_F(DaemonConfigTest, RejectsAModelThatDoesNotLoadOrFit) {
  const std::string signals =
      "signals:\n  - {name: s1, source: udp, channel: "
      "0}\n  - {name: s2, source: udp, channel: "
      "1}\n  - {name: s3, source: udp, channel: 2}\n";
  const std::string s4 = "  - {name: s4, source: udp, channel: 3}\n";
  // A model as a training or `mpos solve` writes it, from the shipped example trace.
  const fs::path trace = dir_ / "xyz.trace.csv";
  fs::copy_file(std::string(MPOS_SOURCE_DIR) + "/training/examples/xyz.trace.csv", trace);
  const auto model_of = [&](const fs::path& from, const std::string& name) {
    ModelProvenance p;
    p.source_trace = from.string();
    p.trace_digest = file_digest(from);
    p.created = "2026-01-01T00:00:00Z";
    write_model(dir_ / name, solve(read_trace(from)), p);
    return (dir_ / name).string();
  };
  const std::string model = model_of(trace, "model.json");
  EXPECT_EQ(load(signals + s4 + "model: " + model + "\n" + control()).model, model);

  expect_error(
      signals + s4 + "model: " + (dir_ / "missing.json").string() + "\n" + control(), 6,
      "'model': the model does not load: " + (dir_ / "missing.json").string() + ": cannot open");
  std::ofstream(dir_ / "broken.json") << "{\"format\": ";
  expect_error(signals + s4 + "model: " + (dir_ / "broken.json").string() + "\n" + control(), 6,
               "not valid JSON");
  expect_error(signals + "model: " + model + "\n" + control(), 5,
               "'model': the model does not fit this configuration: the model "
               "uses signal 's4'");
  expect_error(signals + s4 + "robot: {dofs: [X, Y]}\ntraining: {dofs: [X, Y]}\nmodel: " + model +
                   "\n" + control(),
               8, "the model controls Z, which robot.dofs does not drive");
  // Start-up reads the model's trace for the drop models: a broken one stops it.
  const fs::path broken = dir_ / "broken.trace.csv";
  fs::copy_file(trace, broken);
  std::ofstream(broken, std::ios::app) << "not,a,row\n";
  const std::string on_broken = model_of(trace, "on_broken.json");
  std::string text = read_file(on_broken);
  text = replace_all(text, trace.string(), broken.string());
  text = replace_all(text, file_digest(trace), file_digest(broken));
  std::ofstream(on_broken, std::ios::trunc) << text;
  expect_error(signals + s4 + "model: " + on_broken + "\n" + control(), 6,
               "'model': the model does not load: " + broken.string() + ":");
}

TEST_F(DaemonConfigTest, RejectsAReplayTraceThatDoesNotLoad) {
  const std::string example = std::string(MPOS_SOURCE_DIR) + "/training/examples/xyz.trace.csv";
  EXPECT_EQ(load("replay: {trace: " + example + "}\nsignals:\n  - {name: s2, source: replay}\n" +
                 control())
                .signals[0]
                .column,
            "s2");
  expect_error(
      "replay: {trace: /nonexistent.csv}\nsignals:\n  - {name: s2, source: "
      "replay}\n",
      1, "'replay.trace': the trace does not load: /nonexistent.csv: cannot open");
  expect_error("replay: {trace: " + example +
                   "}\nsignals:\n  - {name: s1, source: replay}\n  - {name: x, "
                   "source: replay, "
                   "column: s9}\n",
               4, "'signals[1].column': the replay trace " + example + " has no signal 's9'");
}

TEST_F(DaemonConfigTest, RejectsAControlSocketStartUpCannotCreate) {
  expect_error("control:\n  socket: /tmp/" + std::string(120, 'x') + "\n", 2,
               "'control.socket': control socket path '/tmp/xxx", 11);
  expect_error("control:\n  socket: " + (dir_ / "missing" / "deeper" / "s.sock").string() + "\n", 2,
               "directory " + (dir_ / "missing" / "deeper").string() +
                   ": No such file or directory (only the last directory is created)");
  std::ofstream(dir_ / "file") << "x";
  expect_error("control:\n  socket: " + (dir_ / "file" / "s.sock").string() + "\n", 2,
               (dir_ / "file").string() + " is not a directory");
  expect_error("control:\n  socket: " + (dir_ / "file").string() + "\n", 2,
               (dir_ / "file").string() + " holds a regular file, not a socket");
  expect_error("control:\n  socket: " + dir_.string() + "\n", 2, "holds a directory, not a socket");
  fs::create_symlink(dir_ / "gone", dir_ / "link");
  expect_error("control:\n  socket: " + (dir_ / "link").string() + "\n", 2,
               "holds a symbolic link");
  EXPECT_TRUE(fs::exists(dir_ / "file"));
}

TEST_F(DaemonConfigTest, ReadsTheRobotPortAndHoldon) {
  const DaemonConfig c = load("robot:\n  robot_port: 49153\n  holdon: true\n" + control());
  EXPECT_EQ(c.robot.robot_port, 49153);
  EXPECT_TRUE(c.robot.holdon);
  EXPECT_EQ(load("robot: {robot_port: 65535, holdon: false}\n" + control()).robot.robot_port,
            65535);
  expect_error("robot:\n  robot_port: 65536\n", 2,
               "'robot.robot_port': 65536 is outside [0, 65535]");
  expect_error("robot:\n  robot_port: -1\n", 2, "outside [0, 65535]");
  expect_error("robot:\n  robot_port: any\n", 2, "expected a whole number");
  expect_error("robot:\n  holdon: sometimes\n", 2, "'robot.holdon': expected true or false");
}

TEST_F(DaemonConfigTest, ReadsTheUdpStreamsSenders) {
  const std::string udp = "signals:\n  - {name: s1, source: udp, channel: 0}\n";
  const DaemonConfig d = load(udp + control());
  ASSERT_EQ(d.udp_stream.senders.size(), 1U);
  EXPECT_EQ(d.udp_stream.senders[0].address, "127.0.0.1");
  EXPECT_EQ(d.udp_stream.senders[0].port, 0);
  const DaemonConfig c = load(udp +
                              "udp_stream:\n  listen_address: 0.0.0.0\n  "
                              "senders: [10.0.0.5, 10.0.0.6:5000]\n" +
                              control());
  ASSERT_EQ(c.udp_stream.senders.size(), 2U);
  EXPECT_EQ(c.udp_stream.senders[0].address, "10.0.0.5");
  EXPECT_EQ(c.udp_stream.senders[0].port, 0);
  EXPECT_EQ(c.udp_stream.senders[1].address, "10.0.0.6");
  EXPECT_EQ(c.udp_stream.senders[1].port, 5000);
  expect_error("udp_stream:\n  senders: [127.0.0.1, host.local]\n", 2,
               "'udp_stream.senders': 'host.local' is not an IPv4 address", 24);
  expect_error("udp_stream:\n  senders: [\"127.0.0.1:0\"]\n", 2,
               "'127.0.0.1:0': the port must be 1..65535");
  expect_error("udp_stream:\n  senders: [\"127.0.0.1:99999\"]\n", 2, "the port must be 1..65535");
  expect_error("udp_stream:\n  senders: [\"127.0.0.1:\"]\n", 2, "the port must be 1..65535");
  expect_error("udp_stream:\n  senders: []\n", 2, "at least one sender");
  expect_error("udp_stream:\n  senders: [127.0.0.1, 127.0.0.1]\n", 2, "listed twice");
  std::string many;
  for (int i = 1; i <= 17; ++i) {
    many += (i == 1 ? "10.0.0." : ", 10.0.0.") + std::to_string(i);
  }
  expect_error("udp_stream:\n  senders: [" + many + "]\n", 2, "17 senders; at most 16");
  // Open to the network, the stream must name its senders: the default takes local ones only.
  expect_error(udp + "udp_stream:\n  listen_address: 0.0.0.0\n", 4,
               "list the sensors in udp_stream.senders");
  load(udp + "udp_stream:\n  listen_address: 127.0.0.2\n" + control());
}

TEST_F(DaemonConfigTest, ReportsSyntaxErrorsAndMissingFiles) {
  expect_error("robot: [\n", 2, "not valid YAML");
  EXPECT_THROW(load_daemon_config("/nonexistent/mposd.yaml"), FileError);
}

TEST_F(DaemonConfigTest, ACanSignalReadsItsFrameLayoutAndRequest) {
  const DaemonConfig c = load(control() +
                              "signals:\n"
                              "  - {name: d1, source: can, interface: vcan0, id: 0x181, byte: 2,\n"
                              "     bytes: 4, byte_order: big, signed: true, scale: 0.001,\n"
                              "     offset: -5, unit: mm, request: {id: 0x601, data: \"01 a0\",\n"
                              "     period_ms: 4}}\n"
                              "  - {name: d2, source: can, interface: can1, id: 0x18FF0010,\n"
                              "     extended: true, fd: true, byte: 40}\n");
  ASSERT_EQ(c.signals.size(), 2U);
  const CanSignalConfig& a = c.signals[0].can;
  EXPECT_EQ(c.signals[0].source, SourceKind::kCan);
  EXPECT_EQ(a.interface, "vcan0");
  EXPECT_EQ(a.layout.id.value, 0x181U);
  EXPECT_FALSE(a.layout.id.extended);
  EXPECT_EQ(a.layout.byte_offset, 2);
  EXPECT_EQ(a.layout.length, 4);
  EXPECT_EQ(a.layout.order, socketcan::ByteOrder::kBig);
  EXPECT_TRUE(a.layout.is_signed);
  EXPECT_DOUBLE_EQ(a.layout.scale, 0.001);
  EXPECT_DOUBLE_EQ(a.layout.offset, -5.0);
  EXPECT_EQ(a.unit, "mm");
  ASSERT_TRUE(a.has_request);
  EXPECT_EQ(a.request.id.value, 0x601U);
  EXPECT_EQ(a.request.length, 2);
  EXPECT_EQ(a.request.data[1], 0xA0);
  EXPECT_DOUBLE_EQ(a.request_period_ms, 4.0);
  const CanSignalConfig& b = c.signals[1].can;
  EXPECT_TRUE(b.layout.id.extended);
  EXPECT_EQ(b.layout.id.value, 0x18FF0010U);
  EXPECT_TRUE(b.fd);
  EXPECT_EQ(b.layout.byte_offset, 40);
  EXPECT_NE(c.signals[1].where.find(":5:"), std::string::npos) << c.signals[1].where;
  EXPECT_NE(c.signals[1].where.find("signals[1] 'd2'"), std::string::npos) << c.signals[1].where;
}

// Each CAN interface is a signal source of its own; the acquisition stage takes 8.
TEST_F(DaemonConfigTest, RefusesMoreSignalSourcesThanTheAcquisitionTakes) {
  std::string signals = control() + "signals:\n";
  for (int i = 0; i < 8; ++i) {
    signals += "  - {name: d" + std::to_string(i) + ", source: can, interface: can" +
               std::to_string(i) + ", id: 1}\n";
  }
  EXPECT_EQ(load(signals).signals.size(), 8U);
  expect_error(signals + "  - {name: d8, source: can, interface: can8, id: 1}\n", 3,
               "'signals': they need 9 signal sources");
}

TEST_F(DaemonConfigTest, BadCanSignalsAreRefusedNamingTheKeyAndLine) {
  const std::string head = control() + "signals:\n";
  expect_error(head + "  - {name: d1, source: can, id: 0x181}\n", 3, "'signals[0].interface'");
  expect_error(head + "  - {name: d1, source: can, interface: can0}\n", 3, "CAN id");
  expect_error(head + "  - {name: d1, source: can, interface: can0, id: 0x800}\n", 3,
               "is above 2047");
  expect_error(head + "  - {name: d1, source: can, interface: can0, id: 0x18g}\n", 3,
               "is not a number");
  expect_error(head + "  - {name: d1, source: can, interface: can0, id: 1, byte: 6, bytes: 4}\n", 3,
               "do not fit a 8-byte frame (fd: true for CAN FD)");
  expect_error(head + "  - {name: d1, source: can, interface: can0, id: 1, scale: 0}\n", 3,
               "must not be 0");
  expect_error(head +
                   "  - {name: d1, source: can, interface: can0, id: 1,\n"
                   "     request: {id: 2, data: \"123\", period_ms: 4}}\n",
               4, "bytes in hexadecimal");
  expect_error(head + "  - {name: d1, source: can, interface: can0, id: 1, request: {id: 2}}\n", 3,
               "period_ms");
  expect_error(head + "  - {name: d1, source: udp, channel: 0, id: 0x181}\n", 3,
               "'signals[0].id': only for source: can");
}

}  // namespace
}  // namespace mpos::config
