#pragma once
// How the robot answers a correction, measured from the training: the dead time (whole cycles)
// and the first-order lag between the offset mposd commanded and the deviation the sensors saw.
// The predictive controller runs on these figures (rt/stages/include/mpos/rt/controller.hpp
// uses the same response model: y ← y + α·(u[k − delay] − y), α = 1 − exp(−cycle/lag)).

#include <Eigen/Core>
#include <optional>

namespace mpos {

struct RobotResponse {
  int delay_cycles = 0;
  double lag_s = 0.0;
  double cycle_s = 0.0;
  double rms_error = 0.0;  // of the fit, in the DOFs' units
};

// `commanded` and `measured` are k x m, one row per consecutive cycle, both relative to the
// nominal pose; `measured` is Jᵀ·Δs of each row. Searches delays 0..max_delay and lags 0..0.2 s.
// Returns nothing when there are too few rows or nothing moved.
std::optional<RobotResponse> fit_robot_response(const Eigen::MatrixXd& commanded,
                                                const Eigen::MatrixXd& measured, double cycle_s,
                                                int max_delay = 30);

// The response model run over a command series (for the fit and for tests of the controller).
Eigen::MatrixXd simulate_response(const Eigen::MatrixXd& commanded, int delay_cycles, double lag_s,
                                  double cycle_s);

}  // namespace mpos
