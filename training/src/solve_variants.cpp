#include "mpos/training/solve_variants.hpp"

#include <algorithm>
#include <stdexcept>

namespace mpos {

std::vector<std::size_t> signal_columns(const Trace& trace, const std::vector<std::string>& names) {
  std::vector<std::size_t> out;
  for (const std::string& name : names) {
    const auto it = std::find(trace.signals.begin(), trace.signals.end(), name);
    if (it == trace.signals.end()) {
      throw std::invalid_argument("signal '" + name + "' is not in the trace");
    }
    out.push_back(static_cast<std::size_t>(it - trace.signals.begin()));
  }
  return out;
}

std::vector<std::size_t> dof_columns(const Trace& trace, const std::vector<Dof>& dofs) {
  std::vector<std::size_t> out;
  for (const Dof d : dofs) {
    const auto it = std::find(trace.dofs.begin(), trace.dofs.end(), d);
    if (it == trace.dofs.end()) {
      throw std::invalid_argument("DOF " + std::string(dof_name(d)) + " is not in the trace");
    }
    out.push_back(static_cast<std::size_t>(it - trace.dofs.begin()));
  }
  return out;
}

ModelVariantSolution solve_variant(const Trace& trace, const std::vector<std::string>& signals,
                                   const std::vector<Dof>& dofs,
                                   const std::vector<std::string>& dropped,
                                   const SolveOptions& options) {
  ModelVariantSolution v;
  v.dropped = dropped;
  v.jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(signals.size()),
                                     static_cast<Eigen::Index>(dofs.size()));
  std::vector<std::string> kept;
  for (const std::string& s : signals) {
    if (std::find(dropped.begin(), dropped.end(), s) == dropped.end()) {
      kept.push_back(s);
    }
  }
  for (const std::string& d : dropped) {
    if (std::find(signals.begin(), signals.end(), d) == signals.end()) {
      throw std::invalid_argument("signal '" + d + "' is not in the model");
    }
  }
  v.blind_dof = dofs.front();
  if (kept.empty()) {
    v.reason = "no signal left";
    return v;
  }
  SolveOptions o = options;
  if (o.align && !o.alignment) {
    // The model's alignment, from all of its signals, not one of the rest: every variant
    // corrects the trace as the full solve did.
    o.alignment = estimate_alignment(trace, signal_columns(trace, signals));
  }
  o.signal_columns = signal_columns(trace, kept);
  o.dof_columns = dof_columns(trace, dofs);
  Solution s;
  try {
    s = solve(trace, o);
  } catch (const NoSolution& e) {
    v.reason = e.what();
    return v;
  }
  // The blindest DOF is named: the one with the lowest R² (a DOF seen only through a signal
  // that also moves with the lost one may fall just below the minimum too).
  const DofFigures* worst = nullptr;
  for (const DofFigures& f : s.dof_figures) {
    if ((f.poorly_observable || !(f.r2 >= options.min_r2)) &&
        (worst == nullptr || !(f.r2 >= worst->r2))) {
      worst = &f;
    }
  }
  if (worst != nullptr) {
    v.blind_dof = worst->dof;
    v.reason = worst->reason.empty() ? "R² below the minimum" : worst->reason;
    return v;
  }
  v.observable = true;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(std::find(signals.begin(), signals.end(), kept[i]) -
                                               signals.begin());
    v.jacobian.row(row) = s.jacobian.row(static_cast<Eigen::Index>(i));
  }
  return v;
}

}  // namespace mpos
