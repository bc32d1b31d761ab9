#include "solve_command.hpp"

#include <cstdio>
#include <iostream>

#include "exit_codes.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/report.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"
#include "mpos/training/trace_alignment.hpp"
#include "name_lists.hpp"
#include "same_file.hpp"

namespace mpos::cli {

CLI::App* add_solve_command(CLI::App& app, SolveArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Solve a training trace (mpos-trace v1) for the Jacobian J and its quality R^2, as in "
      "section 4.2 of the paper, and optionally save the model.");
  cmd->footer(
      "Exit codes: 0 solved; 2 bad input (malformed trace, unknown name, bad option, --out "
      "naming the trace); "
      "3 no usable solution (too few samples, a DOF that does not move, no signal that "
      "varies; with --strict also a poorly observable DOF); 1 the model could not be written.\n"
      "J has one row per signal and one column per DOF; in operation dr = J^T * ds.");
  cmd->add_option("--trace", args.trace, "Training trace file (mpos-trace v1)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--dof", args.dof,
                  "Solve only these DOFs of the trace, e.g. X,Y,Z (default: all of them)");
  cmd->add_option("--drop", args.drop,
                  "Solve without these signals, e.g. s1,s4 (the recovery from a failed sensor)");
  cmd->add_option("--out", args.out,
                  "Write the model here (JSON, written atomically; not over the trace)");
  cmd->add_flag("--json", args.json, "Print the model as JSON instead of the table");
  cmd->add_flag("--strict", args.strict, "Exit 3 when any DOF is poorly observable");
  cmd->add_flag("--no-align", args.no_align,
                "Solve the rows as recorded (the paper's plain solve), without estimating and "
                "removing the sensor delay and the robot's backlash");
  cmd->add_flag("--all-samples", args.all_samples,
                "Solve on every valid sample, also those beyond a signal's detected linear range "
                "(by default they are left out, paper 5.2; this is for comparison)");
  cmd->add_option("--min-r2", args.min_r2,
                  "A DOF whose R^2 is below this is named poorly observable")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--rank-tol", args.rank_tolerance,
                  "Ignore directions of signal space along which the trace varies by less than "
                  "this fraction of the signals' noise (they would make J wild)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  return cmd;
}

int run_solve(const SolveArgs& args) {
  Trace trace;
  SolveOptions options;
  options.min_r2 = args.min_r2;
  options.rank_tolerance = args.rank_tolerance;
  options.align = !args.no_align;
  options.linear_range_only = !args.all_samples;
  if (!args.out.empty() && same_file(args.out, args.trace)) {
    std::cerr << "mpos solve: --out " << args.out << " is the trace being read (--trace "
              << args.trace << "): the model would replace it; write the model to another file\n";
    return kExitBadInput;
  }
  try {
    trace = read_trace(args.trace);
    // Shown before solving: a trace that may be cut explains a poor solve or none.
    for (const std::string& w : trace.warnings) {
      std::cerr << "mpos solve: warning: " << w << "\n";
    }
    if (!args.dof.empty()) {
      options.dof_columns = select_dofs(trace, args.dof);
    }
    if (!args.drop.empty()) {
      options.signal_columns = signals_without(trace, args.drop);
      if (options.align) {
        // The full model's alignment, from every signal, as mposd's drop models use it: both
        // give the same J for the same mask.
        options.alignment = estimate_alignment(trace);
      }
    }
  } catch (const FileError& e) {
    std::cerr << "mpos solve: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mpos solve: " << e.what() << "\n";
    return kExitBadInput;
  }

  Solution solution;
  try {
    solution = solve(trace, options);
  } catch (const NoSolution& e) {
    std::cerr << "mpos solve: no usable solution from " << args.trace << ": " << e.what() << "\n";
    return kExitNoSolution;
  } catch (const std::invalid_argument& e) {
    // The alignment's check of the trace (sample times that do not increase).
    std::cerr << "mpos solve: " << args.trace << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  ModelProvenance provenance;
  provenance.source_trace = args.trace;
  provenance.trace_digest = file_digest(args.trace);
  provenance.created = utc_timestamp();
  provenance.options = options;

  if (args.json) {
    std::cout << format_model(solution, provenance);
    // The trace's own warnings come first and were printed when it was read.
    for (std::size_t i = trace.warnings.size(); i < solution.warnings.size(); ++i) {
      std::cerr << "mpos solve: warning: " << solution.warnings[i] << "\n";
    }
  } else {
    std::cout << format_report(solution, args.trace);
  }
  if (!args.out.empty()) {
    try {
      write_model(args.out, solution, provenance);
    } catch (const std::exception& e) {
      std::cerr << "mpos solve: " << e.what() << "\n";
      return kExitFailure;
    }
    if (!args.json) {
      std::cout << "\nModel written to " << args.out << "\n";
    }
  }
  if (args.strict && !solution.all_observable()) {
    std::cerr << "mpos solve: --strict: a DOF is poorly observable\n";
    return kExitNoSolution;
  }
  return kExitOk;
}

}  // namespace mpos::cli
