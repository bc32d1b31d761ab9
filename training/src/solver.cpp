// Selecting the trace columns and rows for a solve, then handing the deviations to the core.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "column_selection.hpp"
#include "mpos/training/number_text.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace_alignment.hpp"

namespace mpos {

bool Solution::all_observable() const {
  return std::none_of(dof_figures.begin(), dof_figures.end(),
                      [](const DofFigures& d) { return d.poorly_observable; });
}

namespace {

// The paper's solve of the trace's rows as they are.
Solution solve_rows(const Trace& trace, const SolveOptions& options) {
  const auto dof_cols = detail::resolve_columns(options.dof_columns, trace.dofs.size(), "DOF");
  const auto sig_cols =
      detail::resolve_columns(options.signal_columns, trace.signals.size(), "signal");
  const auto k = static_cast<Eigen::Index>(trace.samples());
  const auto m = static_cast<Eigen::Index>(dof_cols.size());
  const auto n = static_cast<Eigen::Index>(sig_cols.size());

  // A row is used only if every used signal is valid in it (invalid samples are NaN).
  std::vector<Eigen::Index> rows;
  rows.reserve(static_cast<std::size_t>(k));
  for (Eigen::Index row = 0; row < k; ++row) {
    const bool valid = std::all_of(sig_cols.begin(), sig_cols.end(), [&](std::size_t c) {
      return std::isfinite(trace.s(row, static_cast<Eigen::Index>(c)));
    });
    if (valid) {
      rows.push_back(row);
    }
  }

  const std::size_t excluded = static_cast<std::size_t>(k) - rows.size();
  std::vector<LinearRange> linear;
  std::size_t nonlinear = 0;
  if (options.linear_range_only) {
    linear = detect_linear_ranges(trace, options.linear_range, dof_cols, sig_cols);
    nonlinear = remove_nonlinear_rows(trace, dof_cols, linear, rows);
  }

  std::vector<Dof> dofs;
  Eigen::VectorXd nominal_r(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto c = static_cast<Eigen::Index>(dof_cols[static_cast<std::size_t>(j)]);
    dofs.push_back(trace.dofs[static_cast<std::size_t>(c)]);
    nominal_r[j] = trace.nominal_r[c];
  }
  std::vector<std::string> signals;
  Eigen::VectorXd nominal_s(n);
  std::vector<std::size_t> invalid(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(sig_cols[static_cast<std::size_t>(i)]);
    signals.push_back(trace.signals[static_cast<std::size_t>(c)]);
    nominal_s[i] = trace.nominal_s[c];
    invalid[static_cast<std::size_t>(i)] =
        static_cast<std::size_t>((!trace.s.col(c).array().isFinite()).count());
  }

  const auto used = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd delta_r(used, m);
  Eigen::MatrixXd delta_s(used, n);
  for (Eigen::Index u = 0; u < used; ++u) {
    const Eigen::Index row = rows[static_cast<std::size_t>(u)];
    for (Eigen::Index j = 0; j < m; ++j) {
      delta_r(u, j) =
          trace.r(row, static_cast<Eigen::Index>(dof_cols[static_cast<std::size_t>(j)])) -
          nominal_r[j];
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      delta_s(u, i) =
          trace.s(row, static_cast<Eigen::Index>(sig_cols[static_cast<std::size_t>(i)])) -
          nominal_s[i];
    }
  }

  if (used == 0) {
    throw NoSolution("no usable samples: every one of the " + std::to_string(k) +
                     " rows has an invalid value in a used signal");
  }
  Solution solution = solve_deltas(delta_s, delta_r, dofs, signals, options);
  solution.nominal_r = nominal_r;
  solution.nominal_s = nominal_s;
  solution.samples_excluded = excluded;
  solution.samples_nonlinear = nonlinear;
  solution.linear_ranges = std::move(linear);
  if (nonlinear > 0) {
    solution.warnings.insert(
        solution.warnings.begin(),
        nonlinear_rows_warning(solution.linear_ranges, nonlinear, static_cast<std::size_t>(k)));
  }
  for (std::size_t i = 0; i < signals.size(); ++i) {
    solution.signal_figures[i].invalid_samples = invalid[i];
  }
  if (excluded > 0) {
    std::string which;
    for (std::size_t i = 0; i < signals.size(); ++i) {
      if (invalid[i] > 0) {
        which += (which.empty() ? "" : ", ") + signals[i] + ": " + std::to_string(invalid[i]);
      }
    }
    solution.warnings.insert(solution.warnings.begin(),
                             std::to_string(excluded) + " of " + std::to_string(k) +
                                 " samples excluded for invalid signal values (" + which + ")");
  }
  // What reading the trace found (e.g. no end line: it may be cut) comes first.
  solution.warnings.insert(solution.warnings.begin(), trace.warnings.begin(), trace.warnings.end());
  return solution;
}

// The trace as the alignment is estimated from it: with linear_range_only, the samples beyond
// a detected linear range are marked invalid, so that a bend or a clip is not taken for delay
// or play (a noise-free clipped signal otherwise fits a play of 0.2 mm). Their poses still drive
// the play state.
Trace linear_part(const Trace& trace, const SolveOptions& options) {
  if (!options.linear_range_only) {
    return trace;
  }
  const auto dof_cols = detail::resolve_columns(options.dof_columns, trace.dofs.size(), "DOF");
  const auto sig_cols =
      detail::resolve_columns(options.signal_columns, trace.signals.size(), "signal");
  const std::vector<LinearRange> ranges =
      detect_linear_ranges(trace, options.linear_range, dof_cols, sig_cols);
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(trace.samples()));
  std::iota(rows.begin(), rows.end(), Eigen::Index{0});
  if (remove_nonlinear_rows(trace, dof_cols, ranges, rows) == 0) {
    return trace;
  }
  Trace out = trace;
  std::vector<bool> kept(static_cast<std::size_t>(trace.samples()), false);
  for (const Eigen::Index row : rows) {
    kept[static_cast<std::size_t>(row)] = true;
  }
  for (Eigen::Index row = 0; row < out.s.rows(); ++row) {
    if (!kept[static_cast<std::size_t>(row)]) {
      out.s.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return out;
}

}  // namespace

Solution solve(const Trace& trace, const SolveOptions& options) {
  if (!options.align) {
    return solve_rows(trace, options);
  }
  const auto sig_cols =
      detail::resolve_columns(options.signal_columns, trace.signals.size(), "signal");
  // Estimated once per trace by the caller when several solves share it (the drop-model
  // re-solves), so that all of them correct the trace the same way.
  const TraceAlignment alignment = options.alignment
                                       ? *options.alignment
                                       : estimate_alignment(linear_part(trace, options), sig_cols);
  Solution solution = alignment.applied ? solve_rows(align_trace(trace, alignment), options)
                                        : solve_rows(trace, options);
  solution.alignment = alignment;
  return solution;
}

}  // namespace mpos
