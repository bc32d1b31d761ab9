#include "mpos/training/added_signal.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mpos/training/gaussian_noise.hpp"
#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kRunLength = 10;  // consecutive rows that make a run

std::size_t column_of(const Trace& trace, Dof d) {
  const auto it = std::find(trace.dofs.begin(), trace.dofs.end(), d);
  if (it == trace.dofs.end()) {
    throw std::invalid_argument("the trace has no column for DOF " + std::string(dof_name(d)));
  }
  return static_cast<std::size_t>(it - trace.dofs.begin());
}

// The predicted column's noise: seeded normal draws with the part along a constant, the robot
// motion and the other signals taken out, scaled to `rms`. So the solve's normal equations are
// exactly their expectation over noise (a real sensor's noise is independent of the motion and
// of the other sensors' noise only on average): the offered J is the mean of the retrainings
// the estimate describes, not one draw of them.
Eigen::VectorXd predicted_noise(const Trace& trace, double rms, std::uint64_t seed) {
  const Eigen::Index k = trace.s.rows();
  GaussianNoise noise(seed);
  Eigen::VectorXd z(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    z[i] = noise.normal();
  }
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < k; ++i) {
    if (trace.s.row(i).allFinite()) {
      rows.push_back(i);
    }
  }
  const auto used = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index width = 1 + trace.r.cols() + trace.s.cols();
  if (used > 2 * width) {
    Eigen::MatrixXd basis(used, width);
    Eigen::VectorXd part(used);
    for (Eigen::Index i = 0; i < used; ++i) {
      const Eigen::Index row = rows[static_cast<std::size_t>(i)];
      basis(i, 0) = 1.0;
      basis.row(i).segment(1, trace.r.cols()) = trace.r.row(row) - trace.nominal_r.transpose();
      basis.row(i).tail(trace.s.cols()) = trace.s.row(row) - trace.nominal_s.transpose();
      part[i] = z[row];
    }
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(basis).householderQ() *
                              Eigen::MatrixXd::Identity(used, width);
    part -= q * (q.transpose() * part);
    for (Eigen::Index i = 0; i < used; ++i) {
      z[rows[static_cast<std::size_t>(i)]] = part[i];
    }
  }
  const double now = std::sqrt(z.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(k, 1)));
  return now > 0.0 ? Eigen::VectorXd(z * (rms / now)) : Eigen::VectorXd(z);
}

}  // namespace

AddedSignalLearner::AddedSignalLearner(std::string name, std::vector<Dof> dofs,
                                       Eigen::VectorXd ranges)
    : name_(std::move(name)), dofs_(std::move(dofs)), ranges_(std::move(ranges)) {
  if (dofs_.empty() || static_cast<std::size_t>(ranges_.size()) != dofs_.size()) {
    throw std::invalid_argument("added signal '" + name_ + "': one range per DOF is needed");
  }
  if (!ranges_.allFinite() || ranges_.minCoeff() <= 0.0) {
    throw std::invalid_argument("added signal '" + name_ + "': the DOF ranges must be > 0");
  }
  const auto p = static_cast<Eigen::Index>(dofs_.size()) + 1;
  info_ = Eigen::MatrixXd::Zero(p, p);
  moment_ = Eigen::VectorXd::Zero(p);
}

void AddedSignalLearner::add(const Eigen::VectorXd& delta_r, double value, std::uint64_t cycle) {
  if (!std::isfinite(value) || delta_r.size() != ranges_.size() || !delta_r.allFinite()) {
    return;  // the next valid row judges its gap to the last valid one
  }
  const bool consecutive = has_cycle_ && cycle == last_cycle_ + 1;
  const bool same_run = has_cycle_ && cycle > last_cycle_ && cycle - last_cycle_ <= kRunGap;
  last_cycle_ = cycle;
  has_cycle_ = true;
  if (n_ == 0) {
    shift_ = value;
  }
  Eigen::VectorXd x(info_.rows());
  x[0] = 1.0;
  x.tail(delta_r.size()) = delta_r;
  const double y = value - shift_;
  info_.noalias() += x * x.transpose();
  moment_ += x * y;
  sum_sq_ += y * y;
  ++n_;

  if (!consecutive) {
    run_ = 0;
  }
  if (!same_run) {
    run_length_ = 0;
  }
  if (++run_length_ == kRunLength) {
    ++runs_;
  }
  if (run_ == 2) {
    const double d2 = value - 2.0 * last_[1] + last_[0];
    second_sq_ += d2 * d2;
    ++seconds_;
  }
  last_[0] = last_[1];
  last_[1] = value;
  run_ = std::min(run_ + 1, 2);
}

AddedSignalEstimate AddedSignalLearner::estimate(const AddedSignalCriteria& criteria) const {
  AddedSignalEstimate e;
  e.name = name_;
  e.dofs = dofs_;
  e.samples = n_;
  e.runs = runs_;
  const Eigen::Index m = ranges_.size();
  e.sensitivity = Eigen::VectorXd::Zero(m);
  e.sensitivity_se = Eigen::VectorXd::Constant(m, kInf);
  e.motion_condition = kInf;
  e.worst_relative_error = kInf;
  if (seconds_ > 0) {
    e.noise_rms = std::sqrt(second_sq_ / static_cast<double>(seconds_) / 6.0);
  }
  const auto p = static_cast<std::size_t>(m) + 1;
  if (n_ <= p) {
    e.verdict = "too few samples (" + std::to_string(n_) + ")";
    return e;
  }
  const double n = static_cast<double>(n_);

  // The motions seen, centred and scaled by the training ranges.
  const Eigen::VectorXd sum_x = info_.col(0).tail(m);
  const Eigen::MatrixXd centred =
      (info_.bottomRightCorner(m, m) - sum_x * sum_x.transpose() / n) / n;
  const Eigen::MatrixXd scaled =
      ranges_.cwiseInverse().asDiagonal() * centred * ranges_.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff();
  const double hi = eig.eigenvalues().maxCoeff();
  e.motion_condition = lo > hi * 1e-14 ? hi / lo : kInf;
  if (!std::isfinite(e.motion_condition)) {
    e.verdict = "the motions seen do not move every DOF independently yet";
    return e;
  }

  const Eigen::LDLT<Eigen::MatrixXd> ldlt(info_);
  const Eigen::VectorXd theta = ldlt.solve(moment_);
  const double rss = std::max(0.0, sum_sq_ - 2.0 * theta.dot(moment_) + theta.dot(info_ * theta));
  const double mean = moment_[0] / n;
  const double tss = std::max(0.0, sum_sq_ - n * mean * mean);
  const double sigma2 = rss / (n - static_cast<double>(p));
  e.nominal = theta[0] + shift_;
  e.sensitivity = theta.tail(m);
  e.residual_rms = std::sqrt(rss / n);
  e.r2 = tss > 0.0 ? 1.0 - rss / tss : 0.0;
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(info_.rows(), info_.cols()));
  for (Eigen::Index j = 0; j < m; ++j) {
    e.sensitivity_se[j] = std::sqrt(std::max(0.0, sigma2 * inverse(j + 1, j + 1)));
  }
  const double response = e.sensitivity.cwiseProduct(ranges_).norm();
  e.worst_relative_error =
      response > 0.0 ? (e.sensitivity_se.cwiseProduct(ranges_) / response).maxCoeff() : kInf;

  if (n_ < criteria.min_samples) {
    e.verdict = "too few samples (" + std::to_string(n_) + " of " +
                std::to_string(criteria.min_samples) + ")";
  } else if (runs_ < criteria.min_runs_per_dof * dofs_.size()) {
    e.verdict = "too few positioning runs (" + std::to_string(runs_) + " of " +
                std::to_string(criteria.min_runs_per_dof * dofs_.size()) + ")";
  } else if (!(e.r2 >= criteria.min_r2)) {
    e.verdict = "it follows the motion too little (R² " + format_significant(e.r2, 4) + " < " +
                format_significant(criteria.min_r2, 4) + ")";
  } else if (!(e.motion_condition <= criteria.max_motion_condition)) {
    e.verdict = "the motions seen are too alike (condition " +
                format_significant(e.motion_condition, 3) + " > " +
                format_significant(criteria.max_motion_condition, 3) + ")";
  } else if (!(e.worst_relative_error <= criteria.max_relative_error)) {
    e.verdict = "its weights are not known well enough yet (worst " +
                format_significant(100.0 * e.worst_relative_error, 3) + " % > " +
                format_significant(100.0 * criteria.max_relative_error, 3) + " %)";
  } else {
    e.determined = true;
  }
  return e;
}

Trace with_predicted_signal(const Trace& trace, const AddedSignalEstimate& estimate,
                            std::uint64_t seed, const TraceAlignment* alignment) {
  if (std::find(trace.signals.begin(), trace.signals.end(), estimate.name) != trace.signals.end()) {
    throw std::invalid_argument("the trace already has signal '" + estimate.name + "'");
  }
  if (static_cast<std::size_t>(estimate.sensitivity.size()) != estimate.dofs.size()) {
    throw std::invalid_argument("added signal '" + estimate.name + "': no sensitivity per DOF");
  }
  std::vector<std::size_t> columns;
  for (const Dof d : estimate.dofs) {
    columns.push_back(column_of(trace, d));
  }
  // The poses the solve will pair the signals with.
  const Eigen::MatrixXd poses =
      alignment != nullptr && alignment->applied ? align_trace(trace, *alignment).r : trace.r;
  Trace out = trace;
  const Eigen::Index k = trace.s.rows();
  const Eigen::Index n = trace.s.cols();
  out.s.conservativeResize(k, n + 1);
  for (Eigen::Index i = 0; i < k; ++i) {
    double value = estimate.nominal;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const auto c = static_cast<Eigen::Index>(columns[j]);
      value +=
          estimate.sensitivity[static_cast<Eigen::Index>(j)] * (poses(i, c) - trace.nominal_r[c]);
    }
    out.s(i, n) = value;
  }
  out.s.col(n) += predicted_noise(trace, estimate.noise_rms, seed);
  out.signals.push_back(estimate.name);
  out.nominal_s.conservativeResize(n + 1);
  out.nominal_s[n] = estimate.nominal;
  out.metadata.emplace_back(
      "predicted_signal",
      estimate.name + " from " + std::to_string(estimate.samples) +
          " control-trace samples (its forward row and noise; not measured in this trace)");
  out.warnings.clear();
  return out;
}

double retaught_nominal(double mean_value, const Eigen::VectorXd& sensitivity,
                        const Eigen::VectorXd& mean_delta_r) {
  if (sensitivity.size() != mean_delta_r.size()) {
    throw std::invalid_argument("re-teach: one sensitivity per DOF of the deviation is needed");
  }
  return mean_value - sensitivity.dot(mean_delta_r);
}

Trace with_shifted_signal(const Trace& trace, const std::string& signal, double shift) {
  const auto it = std::find(trace.signals.begin(), trace.signals.end(), signal);
  if (it == trace.signals.end()) {
    throw std::invalid_argument("signal '" + signal + "' is not in the trace");
  }
  if (!std::isfinite(shift)) {
    throw std::invalid_argument("signal '" + signal + "': the zero shift is not finite");
  }
  const auto i = static_cast<Eigen::Index>(it - trace.signals.begin());
  Trace out = trace;
  out.s.col(i).array() += shift;  // NaN (an invalid sample) stays NaN
  out.nominal_s[i] += shift;
  out.metadata.emplace_back(
      "shifted_signal", signal + " by " + format_number(shift) + " (a replaced sensor's new zero)");
  out.warnings.clear();
  return out;
}

}  // namespace mpos
