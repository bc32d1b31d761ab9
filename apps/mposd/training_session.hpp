#pragma once
// One training run on the daemon's non-RT side (paper 4.2): the plan handed to the compute
// thread, the trace rows it records collected from the ring, and — once the motion is over —
// the trace written, solved, its single-signal drop models and the robot's response measured,
// and the model written. Activation is the daemon's decision (R² and --force).

#include <optional>
#include <string>
#include <vector>

#include "daemon_config.hpp"
#include "mpos/hal/training_plan.hpp"
#include "mpos/rt/compute_stage.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/response_fit.hpp"
#include "mpos/training/solve_variants.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::daemon {

// The plan of the configured training: each DOF over its range at the configured speed.
TrainingPlan make_training_plan(const config::TrainingConfig& t, int cycle_ms);

struct TrainingOutcome {
  Trace trace;
  std::string trace_path;
  std::string model_path;
  Solution solution;
  std::vector<ModelVariantSolution> without;  // without[i]: model signal i left out
  std::optional<RobotResponse> response;
  bool acceptable = false;  // every DOF's R² ≥ min_r2 and observable
  std::string verdict;      // why not, when not
  std::string report;       // the paper-like table of J and R²
};

// Solves `out.trace` (already written to out.trace_path) as a training does: J, its report, the
// single-signal drop models, whether it is acceptable (every DOF's R² ≥ min_r2 and observable)
// and why not; then writes the model to out.model_path with out.response. Throws what the solve
// and the writes throw.
void solve_and_write_model(TrainingOutcome& out, const SolveOptions& options, double min_r2);

// 2026-12-13T09:00:00Z → 20261213T090000Z, for file names.
std::string file_stamp(const std::string& utc);

class TrainingSession {
 public:
  TrainingSession(const config::DaemonConfig& cfg, bool force);

  const TrainingPlan& plan() const { return plan_; }
  bool force() const { return force_; }
  void add(const rt::TrainingSample& row);
  std::size_t rows() const { return rows_.size(); }

  // Builds, writes and solves the trace. Throws (FileError, NoSolution, …) with the reason.
  TrainingOutcome finish() const;

 private:
  Trace build_trace(Eigen::MatrixXd& commanded) const;

  const config::DaemonConfig& cfg_;
  TrainingPlan plan_;
  bool force_;
  std::string started_;  // UTC timestamp, also in the file names
  std::vector<rt::TrainingSample> rows_;
};

}  // namespace mpos::daemon
