#pragma once
// `mpos solve`: the training solve of a recorded trace, printed as the paper prints it.

#include <CLI/CLI.hpp>
#include <string>

namespace mpos::cli {

struct SolveArgs {
  std::string trace;
  std::string dof;
  std::string drop;
  std::string out;
  bool json = false;
  bool strict = false;
  bool no_align = false;
  bool all_samples = false;  // --all-samples: keep the samples beyond a linear range
  double min_r2 = 0.9;
  double rank_tolerance = 0.1;
};

// Registers the subcommand; `run_solve` is what it runs.
CLI::App* add_solve_command(CLI::App& app, SolveArgs& args);

// Returns the exit code (exit_codes.hpp); prints the report to stdout, errors to stderr.
int run_solve(const SolveArgs& args);

}  // namespace mpos::cli
