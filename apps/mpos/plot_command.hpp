#pragma once
// `mpos plot trace` and `mpos plot run`: PNG figures like the paper's, drawn by
// apps/mpos/plots/mpos_plot.py with Debian's python3-matplotlib (Agg backend, no display).
//   trace: Fig. 3, each signal's Δs against the moved DOF's Δr, forward and backward moves apart
//          so the hysteresis shows; one panel per moved DOF.
//   run:   Figs. 6-7, the actuation per controlled DOF (with the ±tolerance band) and the signal
//          deviations Δs over time, from a cycles CSV of `mpos record`; state changes and faults
//          marked.
// The script reads its inputs itself and reports what is wrong with them (file:line[:column],
// exit 2); here only the outputs are checked against the inputs. The PNG and the --meta JSON
// are written through mpos's one atomic file write (training/atomic_file.hpp): the script
// writes their temporary files, which replace --out and --meta once the PNG is checked.

#include <CLI/CLI.hpp>
#include <string>

namespace mpos::cli {

struct PlotArgs {
  enum class Kind { kNone, kTrace, kRun };
  Kind kind = Kind::kNone;
  std::string input;
  std::string out;
  std::string meta;  // the script's JSON sidecar: what it plotted, point counts per series
  std::string dof;
  std::string title;
  // run only
  std::string faults;
  std::string actuation = "dr";
  double tolerance_mm = 0.01;
  double tolerance_deg = 0.001;
};

// Registers `plot` with its subcommands `trace` and `run`; `run_plot` is what they run.
CLI::App* add_plot_command(CLI::App& app, PlotArgs& args);

// 0 written; 2 bad input (malformed file, unknown DOF, nothing to plot, an output naming an
// input); 1 the plot could not be made (no python3/matplotlib, the script failed, the PNG is
// missing or empty). The script prints a trace's warnings (no end line: it may be cut).
int run_plot(const PlotArgs& args);

}  // namespace mpos::cli
