#pragma once
// The training solve of paper 4.2: from a trace, the Jacobian J (n signals x m DOFs) that maps
// signal deviations to robot deviations, Δr = Jᵀ·Δs, as the least-squares solution of
// ΔS·J = ΔR (eq. 6) through the SVD pseudo-inverse (eq. 8), with its quality figures (eqs. 11–14).
//
// Pure computation: no I/O, no global state, so the daemon's drop-model re-solves run the very
// same code as `mpos solve`.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/linear_range.hpp"
#include "mpos/training/trace.hpp"
#include "mpos/training/trace_alignment.hpp"

namespace mpos {

struct SolveOptions {
  // Indices into Trace::dofs and Trace::signals; empty means all, in trace order.
  std::vector<std::size_t> dof_columns;
  std::vector<std::size_t> signal_columns;
  // A DOF whose R² is below this is named poorly observable (the paper's B in eq. 17).
  double min_r2 = 0.9;
  // A direction of signal space is used only if the trace varies along it by at least this
  // fraction of the signals' own noise; directions below it carry no information, and inverting
  // them is what makes a J wild. The default is far below what real, noisy signals reach, so it
  // only removes exact or near-exact linear dependencies.
  double rank_tolerance = 0.1;
  // Solve on the aligned, backlash-corrected samples (trace_alignment.hpp): each sensor row
  // paired with the pose at its own sampling time, the play taken out of the poses. Off gives
  // the paper's plain solve of the rows as recorded.
  bool align = true;
  // With align: this alignment instead of estimating one, so that re-solves of the same trace
  // (the drop-model variants) correct it exactly as the full solve did.
  std::optional<TraceAlignment> alignment;
  // Paper 5.2: detect each signal's linear range on each DOF's sweep first and leave out the
  // rows beyond it (linear_range.hpp). Whole rows: J maps all signals at once, so a row whose
  // one signal is bent would bias the fit of every DOF it touches; the solver has no way to use
  // a row's other signals alone.
  bool linear_range_only = true;
  LinearRangeOptions linear_range;
};

struct SignalFigures {
  std::string name;
  double range = 0.0;  // max − min of the signal over the used samples
  // Sample-to-sample noise: rms of the second differences along the trace over √6, which is
  // the standard deviation for white noise on a motion of constant speed.
  double noise_rms = 0.0;
  // rms residual of the forward fit Δs ≈ Δr·G: noise plus hysteresis, delay and non-linearity.
  double fit_residual_rms = 0.0;
  Eigen::VectorXd sensitivity;  // ∂s/∂r per DOF (row of the forward fit), signal units per DOF unit
  std::size_t invalid_samples = 0;  // samples of this signal marked invalid in the whole trace
};

struct DofFigures {
  Dof dof = Dof::X;
  double r2 = 0.0;         // eq. 13
  double range = 0.0;      // max − min of the DOF over the used samples
  double rms_error = 0.0;  // rms of E's column (eq. 11), in the DOF's unit
  bool poorly_observable = false;
  std::string reason;  // why, when poorly observable
};

struct Solution {
  std::vector<Dof> dofs;
  std::vector<std::string> signals;
  Eigen::VectorXd nominal_r;
  Eigen::VectorXd nominal_s;
  Eigen::MatrixXd jacobian;         // n x m; row i is signal i, column j is DOF j (eq. 10)
  Eigen::VectorXd r2;               // m, eq. 13
  double r2_total = 0.0;            // eq. 14
  Eigen::VectorXd singular_values;  // of ΔS, descending
  double condition_number = 0.0;    // σmax/σmin of ΔS (inf when σmin is 0)
  std::size_t rank = 0;             // directions of signal space used (≤ n)
  std::size_t samples_used = 0;
  std::size_t samples_excluded = 0;   // rows with an invalid value in a used signal
  std::size_t samples_nonlinear = 0;  // valid rows left out beyond a linear range
  // Per DOF and signal, DOF-major (empty when SolveOptions::linear_range_only is off).
  std::vector<LinearRange> linear_ranges;
  std::vector<SignalFigures> signal_figures;
  std::vector<DofFigures> dof_figures;
  std::vector<std::string> warnings;
  // With SolveOptions::align: the estimated delay and backlash and whether they were applied.
  std::optional<TraceAlignment> alignment;

  bool all_observable() const;
};

// Thrown when no usable solution exists (too few samples, a DOF that never moves, all signals
// flat). The message says which and why.
class NoSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws std::invalid_argument for bad options (an index out of range, a duplicate) and
// NoSolution when the data cannot give a usable J.
Solution solve(const Trace& trace, const SolveOptions& options = {});

// The core on deviations: ΔS (k x n) and ΔR (k x m), all finite, rows paired.
// Fills jacobian, r2, r2_total, singular values, rank, the per-signal and per-DOF figures.
Solution solve_deltas(const Eigen::MatrixXd& delta_s, const Eigen::MatrixXd& delta_r,
                      const std::vector<Dof>& dofs, const std::vector<std::string>& signals,
                      const SolveOptions& options);

// Eq. 13 for each column of ΔR, given the squared norms Σᵢ E_ij² of the residual E = ΔS·J − ΔR.
Eigen::VectorXd coefficient_of_determination(const Eigen::VectorXd& residual_sq,
                                             const Eigen::MatrixXd& delta_r);

}  // namespace mpos
