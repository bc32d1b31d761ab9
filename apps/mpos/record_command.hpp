#pragma once
// `mpos record`: mposd's Cycle telemetry (and optionally its fault events) to CSV files
// (telemetry/record_csv.hpp), until Ctrl-C or a number of seconds; the files appear complete
// or not at all (written to a temporary file, renamed at the end).

#include <CLI/CLI.hpp>
#include <string>

#include "mpos/telemetry/config.hpp"

namespace mpos::cli {

struct RecordArgs {
  RecordArgs() {
    telemetry.reliable_cycles = true;
    telemetry.cycle_history = 4096;
  }
  telemetry::TelemetryConfig telemetry;
  std::string out;
  std::string faults;
  std::string signals;   // signal column names; default: the Status topic's
  double seconds = 0.0;  // 0: until Ctrl-C
  bool best_effort = false;
};

// Registers the subcommand; `run_record` is what it runs.
CLI::App* add_record_command(CLI::App& app, RecordArgs& args);

// 0 when the files were written (also with no cycles: a warning says so); 1 when DDS could not
// start or a file could not be written; 2 when --out and --faults name one file.
int run_record(const RecordArgs& args);

}  // namespace mpos::cli
