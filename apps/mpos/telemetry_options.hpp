#pragma once
// Shared by `mpos monitor` and `mpos record`: the options that say where the telemetry comes from
// (DDS domain, interface, partition, daemon) and a Ctrl-C that ends the command cleanly.

#include <CLI/CLI.hpp>
#include <csignal>
#include <string>

#include "mpos/telemetry/config.hpp"

namespace mpos::cli {

// --domain, --interface, --partition, --daemon, --dds-config, bound to `config`.
void add_telemetry_options(CLI::App* cmd, telemetry::TelemetryConfig& config);

// "DDS domain 0, interface lo, default partition, daemon 'mposd'", for messages.
std::string describe_telemetry(const telemetry::TelemetryConfig& config);

// While it lives, SIGINT and SIGTERM only set a flag (the previous handlers come back when it is
// destroyed), so a loop can finish its work and exit with its own code. One at a time.
class StopOnSignal {
 public:
  StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  ~StopOnSignal();

  static bool requested() noexcept;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace mpos::cli
