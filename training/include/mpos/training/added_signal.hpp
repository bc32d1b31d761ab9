#pragma once
// A signal added to the configuration after the training (paper 5.2, "control trace"): its row
// of the forward model, ∂s/∂r, and its nominal value, learnt from the motions the positioning
// loop makes anyway. Each control-trace row pairs the loop's own estimate of where the tool
// stands relative to where it should (Δr = Jᵀ·Δs of the model's signals) with the added
// signal's value; the fit s ≈ s0 + g·Δr is recursive least squares in information form (the
// sums Σxxᵀ, Σxs, Σs² of x = [1, Δr]: a fixed-size state per sample, exact at every step, with
// no forgetting, since the cell does not change while it learns).
//
// Regressing on the loop's estimate rather than the robot's pose makes every row usable: the
// part lies elsewhere for each positioning and moves while tracking, but Δr is always relative
// to the part, as a training's robot motion is relative to the reference part.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/trace.hpp"
#include "mpos/training/trace_alignment.hpp"

namespace mpos {

// When the learnt row is good enough to offer a model with it.
struct AddedSignalCriteria {
  std::size_t min_samples = 150;  // three positionings at 12 ms, twelve at 4 ms
  double min_r2 = 0.95;           // of the fit: the signal follows the motion
  // Each DOF's weight must be known to this fraction of the signal's whole response: the
  // standard error of g_j times DOF j's training range, over |g ⊙ range|.
  double max_relative_error = 0.01;
  // Of the motion covariance scaled by the training ranges: every DOF must have been moved, and
  // not only together with another (each positioning moves along one direction).
  double max_motion_condition = 1e4;
  // Runs (stretches of consecutive cycles, at least 10 long) per DOF: the rows within one
  // positioning share its direction and the errors of the model's estimate along it, so they
  // count for less than their number; on the simulated cell three runs gave a determined-looking
  // fit 20 % off in A, eight runs 2 %.
  std::size_t min_runs_per_dof = 2;
};

struct AddedSignalEstimate {
  std::string name;
  std::vector<Dof> dofs;
  std::size_t samples = 0;
  std::size_t runs = 0;            // stretches of at least 10 consecutive rows
  double nominal = 0.0;            // s0: its value with the tool where it should be
  Eigen::VectorXd sensitivity;     // g = ∂s/∂r per DOF, signal units per DOF unit
  Eigen::VectorXd sensitivity_se;  // standard error of each
  double residual_rms = 0.0;       // of the fit
  double noise_rms = 0.0;  // sample to sample: rms of second differences over √6 (as the solver)
  double r2 = 0.0;         // of the fit
  double motion_condition = 0.0;  // see AddedSignalCriteria; inf until every DOF moved
  double worst_relative_error = 0.0;
  bool determined = false;
  std::string verdict;  // what is still missing, when not determined
};

class AddedSignalLearner {
 public:
  // `ranges`: each DOF's training range (its scale for the conditioning), all > 0.
  // Throws std::invalid_argument for an empty DOF list or a bad range.
  AddedSignalLearner(std::string name, std::vector<Dof> dofs, Eigen::VectorXd ranges);

  // One row, at robot cycle `cycle` (IPOC / cycle time). A row one cycle after the previous one
  // gives a second difference for the noise; one at most kRunGap cycles after it (a packet
  // the loop skipped) continues the run. Rows with a non-finite value are ignored.
  void add(const Eigen::VectorXd& delta_r, double value, std::uint64_t cycle);
  static constexpr std::uint64_t kRunGap = 3;
  std::size_t samples() const { return n_; }
  const std::string& name() const { return name_; }

  AddedSignalEstimate estimate(const AddedSignalCriteria& criteria = {}) const;

 private:
  std::string name_;
  std::vector<Dof> dofs_;
  Eigen::VectorXd ranges_;
  Eigen::MatrixXd info_;    // Σ x·xᵀ
  Eigen::VectorXd moment_;  // Σ x·y
  double sum_sq_ = 0.0;     // Σ y²
  std::size_t n_ = 0;
  double shift_ = 0.0;  // y = s − shift (the first value): keeps the sums well conditioned
  // Noise: the last two values in a consecutive run, and the second differences seen.
  double last_[2] = {0.0, 0.0};
  int run_ = 0;
  std::uint64_t last_cycle_ = 0;
  bool has_cycle_ = false;
  double second_sq_ = 0.0;
  std::size_t seconds_ = 0;
  std::size_t run_length_ = 0;  // rows in the current stretch of consecutive ones
  std::size_t runs_ = 0;
};

// The model's training trace with the added signal's column predicted from the estimate:
// s0 + g·(r − r0) plus noise of its measured noise_rms, so the solver weighs it by its real
// noise. The noise is seeded (the same estimate gives the same column) and uncorrelated with the
// motion and the other signals in this trace, so the solve gives the expected J of a retraining
// with the signal rather than one noisy draw of it. The metadata says which column is predicted
// and from how many control-trace samples. Throws std::invalid_argument when the trace lacks one
// of the estimate's DOFs or already has the signal.
// With `alignment` (the model's, applied), the column follows the poses as the solve corrects
// them (trace_alignment.hpp), so the predicted signal shows no delay or play of its own.
Trace with_predicted_signal(const Trace& trace, const AddedSignalEstimate& estimate,
                            std::uint64_t seed, const TraceAlignment* alignment = nullptr);

// A replaced sensor of the same kind keeps its row of J; only its zero differs. Its new nominal
// value from readings taken wherever the tool stands near a part: the mean reading less what the
// tool's deviation (estimated by the other signals) accounts for, g·Δr.
double retaught_nominal(double mean_value, const Eigen::VectorXd& sensitivity,
                        const Eigen::VectorXd& mean_delta_r);

// The trace with one signal's column and nominal value moved by `shift` (the new sensor's zero
// against the old one's), so that re-solves from it still see the same deviations. Throws
// std::invalid_argument for a signal not in the trace or a non-finite shift.
Trace with_shifted_signal(const Trace& trace, const std::string& signal, double shift);

}  // namespace mpos
