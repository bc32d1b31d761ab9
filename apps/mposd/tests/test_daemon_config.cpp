#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "daemon_config.hpp"
#include "mpos/training/file_error.hpp"

namespace mpos::config {
namespace {

class DaemonConfigTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() / ("mposd_cfg_" + std::to_string(::getpid()) +
                                                      "_" + std::to_string(counter_++) + ".yaml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // Expects load to fail at `line` with `what` in the message.
  void expect_error(const std::string& text, std::size_t line, const std::string& what) {
    const std::string file = write(text);
    try {
      load_daemon_config(file);
      FAIL() << "accepted: " << what;
    } catch (const FileError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(file, 0), 0U) << e.what();
    }
  }

  std::filesystem::path path_;
  int counter_ = 0;
};

TEST_F(DaemonConfigTest, TheShippedExampleLoadsWithItsValues) {
  const DaemonConfig c =
      load_daemon_config(std::string(MPOS_SOURCE_DIR) + "/board/config/mposd.example.yaml");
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
}

TEST_F(DaemonConfigTest, AnEmptyMapTakesTheDefaults) {
  const DaemonConfig c = load_daemon_config(write("{}\n"));
  EXPECT_EQ(c.robot.listen_port, 49152);
  EXPECT_DOUBLE_EQ(c.controller.kp, 0.2);
  EXPECT_TRUE(c.signals.empty());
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
                   "signals:\n  - {name: s1, source: rsi, tag: AK.A1}\n  - {name: s1, source: rsi, "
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

TEST_F(DaemonConfigTest, ChecksTheTrainingAndPositioningKeys) {
  expect_error("robot:\n  input_tags: [AK.A1]\n  request_tag: In.i1\n", 3, "not one of");
  expect_error("training:\n  dofs: [X, B]\n", 2, "robot.dofs does not drive");
  expect_error("training:\n  speed_mm_s: 60\n", 2, "training speed exceeds");
  expect_error("training:\n  range_mm: 20\n", 2, "training range exceeds");
  expect_error("controller:\n  kind: pid\n", 2, "kind");
  expect_error("positioning:\n  tolerance_mm: -1\n", 2, "tolerance_mm");
  const DaemonConfig c = load_daemon_config(
      write("robot:\n  input_tags: [In.i1]\n  request_tag: In.i1\npositioning:\n  hold_ms: "
            "200\ntraining:\n  dofs: [Y]\n  directory: /tmp/x\ncontroller:\n  kind: "
            "proportional\n"));
  EXPECT_EQ(c.robot.request_tag, "In.i1");
  EXPECT_DOUBLE_EQ(c.positioning.hold_ms, 200.0);
  EXPECT_EQ(c.training.dofs, std::vector<Dof>{Dof::Y});
  EXPECT_EQ(c.training.directory, "/tmp/x");
  EXPECT_EQ(c.controller.kind, ControllerKind::kProportional);
}

TEST_F(DaemonConfigTest, ReportsSyntaxErrorsAndMissingFiles) {
  expect_error("robot: [\n", 2, "not valid YAML");
  EXPECT_THROW(load_daemon_config("/nonexistent/mposd.yaml"), FileError);
}

}  // namespace
}  // namespace mpos::config
