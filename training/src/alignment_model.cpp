#include "alignment_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace mpos::detail {

Eigen::MatrixXd poses_at_sensor_times(const Trace& trace, double delay) {
  const Eigen::Index k = trace.t.size();
  Eigen::MatrixXd poses(k, trace.r.cols());
  Eigen::Index left = 0;  // the interval [t_left, t_left+1] that holds the shifted time
  for (Eigen::Index i = 0; i < k; ++i) {
    const double u = trace.t[i] - delay;
    while (left + 2 < k && trace.t[left + 1] <= u) {
      ++left;
    }
    if (k == 1 || u <= trace.t[0]) {
      poses.row(i) = trace.r.row(0);
    } else if (u >= trace.t[k - 1]) {
      poses.row(i) = trace.r.row(k - 1);
    } else {
      const double w = (u - trace.t[left]) / (trace.t[left + 1] - trace.t[left]);
      poses.row(i) = (1.0 - w) * trace.r.row(left) + w * trace.r.row(left + 1);
    }
  }
  return poses;
}

Eigen::MatrixXd play_state(const Eigen::MatrixXd& poses, const Eigen::VectorXd& backlash) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(poses.rows(), poses.cols());
  if (poses.rows() == 0) {
    return h;
  }
  for (Eigen::Index j = 0; j < poses.cols(); ++j) {
    const double half = 0.5 * backlash[j];
    if (half > 0.0) {
      // The play operator: the tool stays put until the reported pose has moved half the play
      // away from it, then is dragged along at that distance. It starts in the middle.
      double engaged = poses(0, j);
      for (Eigen::Index i = 0; i < poses.rows(); ++i) {
        const double r = poses(i, j);
        engaged = std::clamp(engaged, r - half, r + half);
        h(i, j) = (r - engaged) / half;
      }
    } else {
      double direction = 0.0;
      for (Eigen::Index i = 1; i < poses.rows(); ++i) {
        const double step = poses(i, j) - poses(i - 1, j);
        if (step != 0.0) {
          direction = step > 0.0 ? 1.0 : -1.0;
        }
        h(i, j) = direction;
      }
    }
  }
  return h;
}

Eigen::MatrixXd tool_poses(const Eigen::MatrixXd& poses, const Eigen::VectorXd& backlash) {
  return poses - play_state(poses, backlash) * (0.5 * backlash).asDiagonal();
}

ForwardFit fit_forward(const Eigen::MatrixXd& regressors, const Eigen::MatrixXd& signals,
                       const std::vector<bool>& valid, const Eigen::VectorXd& weights) {
  const Eigen::Index p = regressors.cols();
  const Eigen::Index n = signals.cols();
  Eigen::Index used = 0;
  Eigen::RowVectorXd mean_x = Eigen::RowVectorXd::Zero(p);
  Eigen::RowVectorXd mean_s = Eigen::RowVectorXd::Zero(n);
  for (Eigen::Index i = 0; i < regressors.rows(); ++i) {
    if (valid[static_cast<std::size_t>(i)]) {
      mean_x += regressors.row(i);
      mean_s += signals.row(i);
      ++used;
    }
  }
  ForwardFit fit;
  fit.coefficients = Eigen::MatrixXd::Zero(p, n);
  if (used == 0) {
    return fit;
  }
  mean_x /= static_cast<double>(used);
  mean_s /= static_cast<double>(used);
  // Normal equations on centred data: p is at most 12, and the centring keeps them as well
  // conditioned as the motion itself (absolute poses near 1000 mm would not be).
  Eigen::MatrixXd xx = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd xs = Eigen::MatrixXd::Zero(p, n);
  for (Eigen::Index i = 0; i < regressors.rows(); ++i) {
    if (valid[static_cast<std::size_t>(i)]) {
      const Eigen::RowVectorXd x = regressors.row(i) - mean_x;
      xx.noalias() += x.transpose() * x;
      xs.noalias() += x.transpose() * (signals.row(i) - mean_s);
    }
  }
  fit.coefficients = xx.completeOrthogonalDecomposition().solve(xs);
  double weighted = 0.0;
  double plain = 0.0;
  for (Eigen::Index i = 0; i < regressors.rows(); ++i) {
    if (valid[static_cast<std::size_t>(i)]) {
      const Eigen::RowVectorXd e =
          (signals.row(i) - mean_s) - (regressors.row(i) - mean_x) * fit.coefficients;
      weighted += e.cwiseAbs2().dot(weights.transpose());
      plain += e.squaredNorm();
    }
  }
  // Signals of weight 0 (flat ones) carry nothing and do not count in the weighted mean.
  const auto weighted_signals =
      static_cast<double>(std::max<Eigen::Index>(1, (weights.array() > 0.0).count()));
  fit.weighted_mean_square = weighted / (static_cast<double>(used) * weighted_signals);
  fit.unweighted_rms = std::sqrt(plain / (static_cast<double>(used) * static_cast<double>(n)));
  return fit;
}

}  // namespace mpos::detail
