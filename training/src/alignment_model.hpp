#pragma once
// The pieces of the alignment model (trace_alignment.hpp) that estimate and apply share: the
// reported poses at the sensors' sampling times, the play state, the weighted forward fit.

#include <Eigen/Core>
#include <vector>

#include "mpos/training/trace.hpp"

namespace mpos::detail {

// The reported poses interpolated at each row's sensor sampling time t_i − delay (t strictly
// increasing). Before the first sample the first pose holds, after the last the last: a trace
// starts and ends at rest, and dropping those rows would change the solve's sample count.
Eigen::MatrixXd poses_at_sensor_times(const Trace& trace, double delay);

// The play state h (rows x m) of each DOF along the pose sequence (see trace_alignment.hpp):
// with backlash[j] > 0 the play operator, otherwise the held direction of motion.
Eigen::MatrixXd play_state(const Eigen::MatrixXd& poses, const Eigen::VectorXd& backlash);

// The tool's pose: the play taken out of the reported poses, q = r − (b/2)·h.
Eigen::MatrixXd tool_poses(const Eigen::MatrixXd& poses, const Eigen::VectorXd& backlash);

struct ForwardFit {
  Eigen::MatrixXd coefficients;  // regressors x signals, on centred data
  double weighted_mean_square = 0.0;
  double unweighted_rms = 0.0;
};

// Least squares of the signals (rows x n, only rows with `valid`) on the regressors (rows x p)
// with an intercept; each signal's residual weighted by `weights` (1/σ²) in the mean square.
// Rank-deficient regressors (a DOF that never moves) get the minimum-norm solution.
ForwardFit fit_forward(const Eigen::MatrixXd& regressors, const Eigen::MatrixXd& signals,
                       const std::vector<bool>& valid, const Eigen::VectorXd& weights);

}  // namespace mpos::detail
