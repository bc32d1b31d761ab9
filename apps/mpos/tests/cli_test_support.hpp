#pragma once
// Shared by the mpos CLI tests: running the `mpos` binary (MPOS_CLI) as a child process with its
// stdout and stderr in files, a temporary directory per test, small file helpers.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

extern char** environ;

namespace mpos::cli::testing {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

using mpos::test::TempDir;

// `mpos ARGS...` with stdout and stderr going to files; killed (by its pid) if still running
// when destroyed.
class MposProcess {
 public:
  MposProcess(const std::vector<std::string>& args, fs::path out, fs::path err)
      : out_(std::move(out)), err_(std::move(err)) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> strings{MPOS_CLI};
    strings.insert(strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    argv.reserve(strings.size() + 1);
    for (std::string& s : strings) {
      argv.push_back(s.data());
    }
    argv.push_back(nullptr);
    const int rc = ::posix_spawn(&pid_, MPOS_CLI, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      throw std::runtime_error("posix_spawn " MPOS_CLI " failed");
    }
  }
  MposProcess(const MposProcess&) = delete;
  MposProcess& operator=(const MposProcess&) = delete;
  ~MposProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  // The exit code, or -1 if it did not exit within `timeout` (or died of a signal).
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (running()) {
      if (Clock::now() > deadline) {
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

  void signal(int sig) const { ::kill(pid_, sig); }
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  bool running() {
    if (reaped_) {
      return false;
    }
    const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
    }
    return !reaped_;
  }

  fs::path out_;
  fs::path err_;
  pid_t pid_ = 0;
  int status_ = 0;
  bool reaped_ = false;
};

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
  double seconds = 0.0;
};

// Runs `mpos ARGS...` to its end (at most `timeout`).
inline RunResult run_mpos(const std::vector<std::string>& args, const fs::path& dir,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  const auto start = Clock::now();
  MposProcess p(args, dir / "stdout.txt", dir / "stderr.txt");
  RunResult r;
  r.code = p.wait(timeout);
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.out = p.out();
  r.err = p.err();
  return r;
}

// True when the file starts with the PNG signature.
inline bool has_png_signature(const fs::path& path) {
  const std::string head = read_text(path).substr(0, 8);
  return head == std::string("\x89PNG\r\n\x1a\n", 8);
}

// Names of the files in `dir` that start with '.' (temporary files left behind).
inline std::vector<std::string> hidden_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!name.empty() && name[0] == '.') {
      names.push_back(name);
    }
  }
  return names;
}

}  // namespace mpos::cli::testing
