#include "mpos/training/response_fit.hpp"

#include <cmath>
#include <limits>

namespace mpos {

Eigen::MatrixXd simulate_response(const Eigen::MatrixXd& commanded, int delay_cycles, double lag_s,
                                  double cycle_s) {
  const double alpha = lag_s > 0.0 ? 1.0 - std::exp(-cycle_s / lag_s) : 1.0;
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(commanded.rows(), commanded.cols());
  Eigen::RowVectorXd state = Eigen::RowVectorXd::Zero(commanded.cols());
  for (Eigen::Index k = 0; k < commanded.rows(); ++k) {
    const Eigen::Index from = k - delay_cycles;
    const Eigen::RowVectorXd arriving =
        from >= 0 ? commanded.row(from).eval() : Eigen::RowVectorXd::Zero(commanded.cols());
    state += alpha * (arriving - state);
    y.row(k) = state;
  }
  return y;
}

std::optional<RobotResponse> fit_robot_response(const Eigen::MatrixXd& commanded,
                                                const Eigen::MatrixXd& measured, double cycle_s,
                                                int max_delay) {
  if (commanded.rows() != measured.rows() || commanded.cols() != measured.cols() ||
      commanded.rows() < Eigen::Index{4} * (max_delay + 1) || !(cycle_s > 0.0)) {
    return std::nullopt;
  }
  if (commanded.cwiseAbs().maxCoeff() == 0.0) {
    return std::nullopt;
  }
  // The measurement carries a constant error (s0's averaging, backlash); remove each column's
  // mean from both so only the dynamics are compared.
  const auto centred = [](const Eigen::MatrixXd& m) {
    return (m.rowwise() - m.colwise().mean()).eval();
  };
  const Eigen::MatrixXd target = centred(measured);
  RobotResponse best;
  double best_sse = std::numeric_limits<double>::infinity();
  constexpr int kLagSteps = 100;  // 0 … 0.2 s in 2 ms steps
  for (int delay = 0; delay <= max_delay; ++delay) {
    for (int l = 0; l <= kLagSteps; ++l) {
      const double lag = 0.002 * l;
      const double sse =
          (centred(simulate_response(commanded, delay, lag, cycle_s)) - target).squaredNorm();
      if (sse < best_sse) {
        best_sse = sse;
        best.delay_cycles = delay;
        best.lag_s = lag;
      }
    }
  }
  best.cycle_s = cycle_s;
  best.rms_error = std::sqrt(best_sse / static_cast<double>(target.size()));
  return best;
}

}  // namespace mpos
