// Estimating and applying the delay and backlash of a training trace (trace_alignment.hpp).

#include "mpos/training/trace_alignment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "alignment_model.hpp"
#include "column_selection.hpp"
#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_trace(const Trace& trace) {
  const auto k = static_cast<Eigen::Index>(trace.samples());
  const auto m = static_cast<Eigen::Index>(trace.dofs.size());
  const auto n = static_cast<Eigen::Index>(trace.signals.size());
  if (trace.r.rows() != k || trace.r.cols() != m || trace.s.rows() != k || trace.s.cols() != n) {
    throw std::invalid_argument(
        "trace alignment: the trace's sizes disagree (" + std::to_string(k) + " times, poses " +
        std::to_string(trace.r.rows()) + " x " + std::to_string(trace.r.cols()) + ", signals " +
        std::to_string(trace.s.rows()) + " x " + std::to_string(trace.s.cols()) + ")");
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!std::isfinite(trace.t[i])) {
      throw std::invalid_argument("trace alignment: sample time of row " + std::to_string(i + 1) +
                                  " is not a finite number");
    }
    if (i > 0 && !(trace.t[i] > trace.t[i - 1])) {
      throw std::invalid_argument("trace alignment: sample times must increase strictly, but row " +
                                  std::to_string(i + 1) + " has t = " + format_number(trace.t[i]) +
                                  " after " + format_number(trace.t[i - 1]));
    }
    if (!trace.r.row(i).allFinite()) {
      throw std::invalid_argument("trace alignment: the pose of row " + std::to_string(i + 1) +
                                  " is not finite");
    }
  }
}

double median_interval(const Eigen::VectorXd& t) {
  std::vector<double> d(static_cast<std::size_t>(t.size() - 1));
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    d[static_cast<std::size_t>(i - 1)] = t[i] - t[i - 1];
  }
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

// Each signal's weight 1/σ² from its sample-to-sample noise (second differences of valid
// neighbours over √6, as the solve's noise figure); a signal without noise or variation gets a
// floor of 1e-6 of its range, a flat one weight 0.
Eigen::VectorXd noise_weights(const Eigen::MatrixXd& s) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(s.cols());
  for (Eigen::Index c = 0; c < s.cols(); ++c) {
    double sum = 0.0;
    double count = 0.0;
    double lo = kInf;
    double hi = -kInf;
    for (Eigen::Index i = 0; i < s.rows(); ++i) {
      if (std::isfinite(s(i, c))) {
        lo = std::min(lo, s(i, c));
        hi = std::max(hi, s(i, c));
      }
      if (i >= 2) {
        const double d = s(i, c) - 2.0 * s(i - 1, c) + s(i - 2, c);
        if (std::isfinite(d)) {
          sum += d * d;
          count += 1.0;
        }
      }
    }
    const double sigma = std::max(count > 0.0 ? std::sqrt(sum / (6.0 * count)) : 0.0,
                                  hi > lo ? 1e-6 * (hi - lo) : 0.0);
    w[c] = sigma > 0.0 ? 1.0 / (sigma * sigma) : 0.0;
  }
  return w;
}

// The used signals and their validity, fixed for every candidate delay.
struct FitData {
  Eigen::MatrixXd signals;  // k x n (used columns), NaN where invalid
  std::vector<bool> valid;  // per trace row: every used signal valid
  Eigen::VectorXd weights;
};

struct Candidate {
  double delay = 0.0;
  Eigen::VectorXd backlash;
  double mean_square = kInf;
};

// b_j from the play columns' coefficients C (m x n) and the poses' G (m x n): the model makes
// C_j = −(b_j/2)·G_j for every signal, so b_j is −2 times the noise-weighted projection.
Eigen::VectorXd backlash_from(const Eigen::MatrixXd& g, const Eigen::MatrixXd& c,
                              const Eigen::VectorXd& weights) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(g.rows());
  for (Eigen::Index j = 0; j < g.rows(); ++j) {
    const double den = (g.row(j).cwiseAbs2().transpose().array() * weights.array()).sum();
    const double num =
        (g.row(j).cwiseProduct(c.row(j)).transpose().array() * weights.array()).sum();
    // A negative play does not exist: what would fit one is left to the delay and the noise.
    b[j] = den > 0.0 ? std::max(0.0, -2.0 * num / den) : 0.0;
  }
  return b;
}

Candidate evaluate(const Trace& trace, const FitData& data, double delay, int rounds) {
  const Eigen::MatrixXd poses = detail::poses_at_sensor_times(trace, delay);
  const Eigen::Index m = poses.cols();
  Candidate c;
  c.delay = delay;
  c.backlash = Eigen::VectorXd::Zero(m);
  Eigen::MatrixXd x(poses.rows(), 2 * m);
  x.leftCols(m) = poses;
  for (int round = 0; round < rounds; ++round) {
    x.rightCols(m) = detail::play_state(poses, c.backlash);
    const detail::ForwardFit fit = detail::fit_forward(x, data.signals, data.valid, data.weights);
    c.backlash =
        backlash_from(fit.coefficients.topRows(m), fit.coefficients.bottomRows(m), data.weights);
  }
  c.mean_square = detail::fit_forward(detail::tool_poses(poses, c.backlash), data.signals,
                                      data.valid, data.weights)
                      .weighted_mean_square;
  return c;
}

// The best of the delays centre + step·i, i = −half..half.
Candidate best_on_grid(const Trace& trace, const FitData& data, double centre, double step,
                       int half, int rounds, std::array<double, 3>& around) {
  Candidate best;
  std::vector<double> ms;
  for (int i = -half; i <= half; ++i) {
    Candidate c = evaluate(trace, data, centre + step * i, rounds);
    ms.push_back(c.mean_square);
    if (c.mean_square < best.mean_square) {
      best = std::move(c);
    }
  }
  const auto index = std::clamp<long>(std::lround((best.delay - centre) / step) + half, 0L,
                                      static_cast<long>(ms.size()) - 1);
  const auto at = static_cast<std::size_t>(index);
  around = {at > 0 ? ms[at - 1] : kInf, ms[std::min(at, ms.size() - 1)],
            at + 1 < ms.size() ? ms[at + 1] : kInf};
  return best;
}

void check_options(const TraceAlignmentOptions& o) {
  if (!(o.max_delay_cycles >= 0.0 && o.max_delay_cycles <= 1000.0)) {
    throw std::invalid_argument(
        "trace alignment: max_delay_cycles must be between 0 and 1000, not " +
        format_number(o.max_delay_cycles));
  }
  if (o.backlash_rounds < 1 || o.backlash_rounds > 100) {
    throw std::invalid_argument("trace alignment: backlash_rounds must be between 1 and 100, not " +
                                std::to_string(o.backlash_rounds));
  }
}

}  // namespace

TraceAlignment estimate_alignment(const Trace& trace,
                                  const std::vector<std::size_t>& signal_columns,
                                  const TraceAlignmentOptions& options) {
  check_trace(trace);
  check_options(options);
  const auto cols = detail::resolve_columns(signal_columns, trace.signals.size(), "signal");
  const auto k = static_cast<Eigen::Index>(trace.samples());
  const auto m = static_cast<Eigen::Index>(trace.dofs.size());

  TraceAlignment a;
  a.dofs = trace.dofs;
  a.backlash = Eigen::VectorXd::Zero(m);
  if (k < 3 || cols.empty() || m == 0) {
    a.reason = "too few samples, signals or DOFs to estimate delay and backlash";
    return a;
  }
  a.cycle_s = median_interval(trace.t);

  FitData data;
  data.signals.resize(k, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    data.signals.col(static_cast<Eigen::Index>(c)) =
        trace.s.col(static_cast<Eigen::Index>(cols[c]));
  }
  data.valid.resize(static_cast<std::size_t>(k));
  Eigen::Index valid_rows = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    data.valid[static_cast<std::size_t>(i)] = data.signals.row(i).allFinite();
    valid_rows += data.valid[static_cast<std::size_t>(i)] ? 1 : 0;
  }
  data.weights = noise_weights(data.signals);
  if (valid_rows < 4 * m + 2) {
    a.reason =
        "too few valid samples (" + std::to_string(valid_rows) + ") to estimate delay and backlash";
    return a;
  }

  const detail::ForwardFit before =
      detail::fit_forward(trace.r, data.signals, data.valid, data.weights);
  a.mean_square_before = before.weighted_mean_square;
  a.mean_square_after = before.weighted_mean_square;

  // Whole intervals first, then quarters around the best, then the parabola's vertex.
  std::array<double, 3> around{};
  const int rounds = options.backlash_rounds;
  const int half = static_cast<int>(std::floor(options.max_delay_cycles));
  const Candidate coarse = best_on_grid(trace, data, 0.0, a.cycle_s, half, rounds, around);
  const double fine_step = 0.25 * a.cycle_s;
  Candidate best = best_on_grid(trace, data, coarse.delay, fine_step, 4, rounds, around);
  const double curvature = around[0] - 2.0 * around[1] + around[2];
  if (std::isfinite(curvature) && curvature > 0.0) {
    const double offset = std::clamp(0.5 * (around[0] - around[2]) / curvature, -1.0, 1.0);
    Candidate vertex = evaluate(trace, data, best.delay + offset * fine_step, rounds);
    if (vertex.mean_square < best.mean_square) {
      best = std::move(vertex);
    }
  }
  if (!std::isfinite(best.mean_square)) {
    a.reason = "no candidate delay leaves enough valid samples";
    return a;
  }
  a.delay_s = best.delay;
  a.delay_cycles = best.delay / a.cycle_s;
  a.backlash = best.backlash;
  a.mean_square_after = best.mean_square;

  // Schwarz's criterion: N·ln(before/after) against (m + 1)·ln N for the delay and m plays.
  double range = 0.0;
  for (Eigen::Index c = 0; c < data.signals.cols(); ++c) {
    const Eigen::VectorXd v = data.signals.col(c);
    const auto finite = v.array().isFinite();
    if (finite.any()) {
      range = std::max(range, finite.select(v.array(), -kInf).maxCoeff() -
                                  finite.select(v.array(), kInf).minCoeff());
    }
  }
  const double cells =
      static_cast<double>(valid_rows) *
      static_cast<double>(std::max<Eigen::Index>(1, (data.weights.array() > 0.0).count()));
  const double gain = cells * std::log(a.mean_square_before / a.mean_square_after);
  const double needed = static_cast<double>(m + 1) * std::log(cells);
  if (before.unweighted_rms <= 1e-9 * range) {
    a.reason = "the plain forward fit is exact already";
  } else if (!(gain > needed)) {
    a.reason = "the correction explains no more than chance (Schwarz: " + format_fixed(gain, 1) +
               " of " + format_fixed(needed, 1) + " needed)";
  } else {
    a.applied = true;
  }
  return a;
}

Trace align_trace(const Trace& trace, const TraceAlignment& alignment) {
  check_trace(trace);
  if (alignment.dofs != trace.dofs ||
      alignment.backlash.size() != static_cast<Eigen::Index>(trace.dofs.size())) {
    throw std::invalid_argument(
        "trace alignment: the alignment was estimated for other DOFs than the trace's");
  }
  if (!std::isfinite(alignment.delay_s) || !alignment.backlash.allFinite() ||
      (alignment.backlash.array() < 0.0).any()) {
    throw std::invalid_argument(
        "trace alignment: delay and backlash must be finite, backlash not negative");
  }
  Trace out = trace;
  out.r = detail::tool_poses(detail::poses_at_sensor_times(trace, alignment.delay_s),
                             alignment.backlash);
  return out;
}

}  // namespace mpos
