#pragma once
// `mpos monitor`: a live terminal view of a running mposd from its DDS telemetry (state, fault,
// model, the newest Δr of each DOF against the tolerance, signals, latency, counters).

#include <CLI/CLI.hpp>

#include "mpos/telemetry/config.hpp"

namespace mpos::cli {

struct MonitorArgs {
  telemetry::TelemetryConfig telemetry;
  bool once = false;
  int refresh_ms = 200;
  double timeout_s = 5.0;  // --once: how long to wait for the first Status
  double tolerance_mm = 0.01;
  double tolerance_deg = 0.001;
  int width = 0;  // 0: the terminal's width (else $COLUMNS, else 80)
};

// Registers the subcommand; `run_monitor` is what it runs.
CLI::App* add_monitor_command(CLI::App& app, MonitorArgs& args);

// Redraws the frame until SIGINT/SIGTERM (exit 0). --once: one frame without terminal control
// codes, exit 0; 1 when no Status arrived within the timeout or DDS could not start.
int run_monitor(const MonitorArgs& args);

}  // namespace mpos::cli
