// mposd: the mpos positioning daemon. See board/config/mposd.example.yaml for its configuration.

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>

#include "daemon.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/version.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int /*sig*/) { g_stop.store(true); }

int run(int argc, char** argv) {
  CLI::App app{"mposd: real-time multi-sensor positioning daemon"};
  std::string config_file;
  bool check_only = false;
  app.add_option("--config", config_file, "Configuration file (YAML)")->required();
  app.add_flag("--check", check_only, "Check the configuration and exit");
  app.set_version_flag("--version", std::string("mposd ") + mpos::kVersion);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  mpos::config::DaemonConfig cfg;
  try {
    cfg = mpos::config::load_daemon_config(config_file);
  } catch (const mpos::FileError& e) {
    std::cerr << "mposd: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // load_daemon_config reports everything as FileError; anything else is still bad input.
    std::cerr << "mposd: " << config_file << ": " << e.what() << "\n";
    return 2;
  }
  if (check_only) {
    std::cout << "mposd: " << config_file << " is valid\n";
    return 0;
  }
  // Signals are handled by the main thread only: the RT threads inherit a blocked mask.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    mpos::daemon::Daemon daemon(std::move(cfg));
    return daemon.run(g_stop);
  } catch (const std::exception& e) {
    std::cerr << "mposd: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    return 1;
  }
}
