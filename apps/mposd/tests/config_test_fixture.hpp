#pragma once
// The fixture of the config tests: writes a configuration to a file of its own, loads it, and
// checks where a refused one fails (line, column, message, and the file named first).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon_config.hpp"
#include "mpos/training/file_error.hpp"

namespace mpos::config {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

class DaemonConfigTest : public ::testing::Test {
 protected:
  DaemonConfigTest()
      : dir_(fs::temp_directory_path() /
             ("mposd_cfg_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~DaemonConfigTest() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const fs::path p = dir_ / ("config_" + std::to_string(counter_++) + ".yaml");
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // The control socket in this test's directory: the default /run/mpos need not exist here.
  std::string control() const {
    return "control: {socket: " + (dir_ / "mposd.sock").string() + "}\n";
  }

  DaemonConfig load(const std::string& text) { return load_daemon_config(write(text)); }

  // Expects load to fail at `line` (and `column`, unless 0) with `what` in the message.
  std::string expect_error(const std::string& text, std::size_t line, const std::string& what,
                           std::size_t column = 0) {
    const std::string file = write(text);
    try {
      load_daemon_config(file);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const FileError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      if (column != 0) {
        EXPECT_EQ(e.column(), column) << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(file, 0), 0U) << e.what();
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  int counter_ = 0;
};

}  // namespace mpos::config
