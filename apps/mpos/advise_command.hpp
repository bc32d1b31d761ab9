#pragma once
// `mpos advise`: for a training trace's poorly observable DOFs, the motion the signals do not
// see and a distance sensor that would see it; for each proposed --sensor, every DOF's R² as a
// training with it would give (training/observability_advice.hpp).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace mpos::cli {

struct AdviseArgs {
  std::string trace;
  std::string dof;
  std::vector<std::string> sensors;  // NAME:X,Y,Z:DX,DY,DZ[:SIGMA]
  bool json = false;
  double min_r2 = 0.9;
  double offset_mm = 100.0;
};

// Registers the subcommand; `run_advise` is what it runs.
CLI::App* add_advise_command(CLI::App& app, AdviseArgs& args);

// Returns the exit code (exit_codes.hpp); prints the advice to stdout, errors to stderr.
int run_advise(const AdviseArgs& args);

}  // namespace mpos::cli
