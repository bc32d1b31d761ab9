#pragma once
// The model file (JSON, "mpos-model v1"): what a training produced and the daemon runs on.
//
// Required keys: format, dof, signals (the ones used), nominal_r, nominal_s, jacobian (n rows of
// m numbers: row i is signal i, column j is DOF j, as eq. 10), r2 (m), r2_total,
// singular_values, samples_used, samples_excluded, source_trace, created. Also written:
// condition_number (null when ΔS is singular), rank, poorly_observable, signal_figures,
// warnings and the solve options. Optional (absent from older files, which still load):
// alignment (the estimated sensor delay and backlash per DOF, and whether the solve applied
// them; trace_alignment.hpp), response, and signal_linear_ranges, per signal the values over
// which training saw it linear ({"signal", "min", "max", "min_cut", "max_cut"}; null for an
// unbounded end), written when the solve detected linear ranges
// (SolveOptions::linear_range_only).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/response_fit.hpp"
#include "mpos/training/solver.hpp"

namespace mpos {

inline constexpr const char* kModelFormat = "mpos-model v1";

// Where a solution came from, for the file's record.
struct ModelProvenance {
  std::string source_trace;  // path of the trace as given
  std::string trace_digest;  // FNV-1a 64 of the trace file's bytes, hex; empty if unknown
  std::string created;       // ISO 8601 UTC
  SolveOptions options;
  std::optional<RobotResponse> response;  // measured by a daemon training; absent from `solve`
};

// What the daemon needs of a model file.
struct Model {
  std::vector<Dof> dofs;
  std::vector<std::string> signals;
  Eigen::VectorXd nominal_r;
  Eigen::VectorXd nominal_s;
  Eigen::MatrixXd jacobian;  // n x m
  Eigen::VectorXd r2;
  double r2_total = 0.0;
  std::size_t samples_used = 0;
  std::size_t samples_excluded = 0;
  std::string source_trace;
  std::string trace_digest;  // source_trace_fnv1a64; empty if the file had none
  double min_r2 = 0.9;       // the options the model was solved with
  double rank_tolerance = 0.1;
  // Whether the model was solved on the aligned trace (options.align; false for older files,
  // which were solved plain) and with what delay and backlash ("alignment", when written).
  bool align = false;
  std::optional<TraceAlignment> alignment;
  std::optional<RobotResponse> response;
  // From the optional key; empty for a model solved without linear ranges or an older file.
  std::vector<SignalLinearRange> signal_linear_ranges;
};

// The options a model was solved with, for solving again from its trace (its drop models, a
// re-solve for a lost mask, a model with an added or re-taught signal): the same thresholds and
// the same alignment, so that every J of one model corrects the trace alike.
SolveOptions solve_options_of(const Model& model);

std::string format_model(const Solution& solution, const ModelProvenance& provenance);

// Atomic: a reader sees the old file or the whole new one.
void write_model(const std::filesystem::path& path, const Solution& solution,
                 const ModelProvenance& provenance);

// Throws FileError naming the file, the position of a JSON syntax error, or the key at fault.
Model parse_model(std::string_view text, const std::string& source);
Model read_model(const std::filesystem::path& path);

// FNV-1a 64-bit digest of a file's bytes as 16 hex digits (a staleness check, not security).
std::string file_digest(const std::filesystem::path& path);

// The current time as ISO 8601 UTC, e.g. 2026-12-13T09:00:00Z.
std::string utc_timestamp();

}  // namespace mpos
