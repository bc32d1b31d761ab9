#include "training_session.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "mpos/training/report.hpp"

namespace mpos::daemon {

namespace {

// 2026-12-13T09:00:00Z → 20261213T090000Z, for file names.
std::string compact(const std::string& stamp) {
  std::string out;
  for (const char c : stamp) {
    if (c != '-' && c != ':') {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace

TrainingPlan make_training_plan(const config::TrainingConfig& t, int cycle_ms) {
  TrainingPlan plan;
  plan.cycle_s = cycle_ms / 1000.0;
  for (const Dof d : t.dofs) {
    TrainingSweep& s = plan.sweep[plan.sweeps++];
    s.dof = d;
    s.range = is_rotational(d) ? t.range_deg : t.range_mm;
    s.duration_s = 4.0 * s.range / (is_rotational(d) ? t.speed_deg_s : t.speed_mm_s);
  }
  plan.settle_cycles = static_cast<std::uint32_t>(t.settle_cycles);
  plan.nominal_cycles = static_cast<std::uint32_t>(t.nominal_cycles);
  return plan;
}

TrainingSession::TrainingSession(const config::DaemonConfig& cfg, bool force)
    : cfg_(cfg),
      plan_(make_training_plan(cfg.training, cfg.robot.cycle_ms)),
      force_(force),
      started_(utc_timestamp()) {
  const double cycles = plan_.motion_duration() / (cfg.robot.cycle_ms / 1000.0) +
                        plan_.settle_cycles + plan_.nominal_cycles + plan_.tail_cycles;
  rows_.reserve(static_cast<std::size_t>(cycles) + 16);
}

void TrainingSession::add(const rt::TrainingSample& row) { rows_.push_back(row); }

Trace TrainingSession::build_trace(Eigen::MatrixXd& commanded) const {
  Trace trace;
  for (std::uint32_t i = 0; i < plan_.sweeps; ++i) {
    trace.dofs.push_back(plan_.sweep[i].dof);
  }
  for (const config::SignalConfig& s : cfg_.signals) {
    trace.signals.push_back(s.name);
  }
  const auto m = static_cast<Eigen::Index>(trace.dofs.size());
  const auto n = static_cast<Eigen::Index>(trace.signals.size());
  std::vector<const rt::TrainingSample*> nominal;
  std::vector<const rt::TrainingSample*> motion;
  for (const rt::TrainingSample& row : rows_) {
    (row.nominal ? nominal : motion).push_back(&row);
  }
  if (nominal.empty() || motion.size() < 10) {
    throw std::runtime_error("the training recorded " + std::to_string(nominal.size()) +
                             " rows at the nominal pose and " + std::to_string(motion.size()) +
                             " in motion: too few (was the robot sending?)");
  }
  const auto valid = [](const rt::TrainingSample& row, Eigen::Index i) {
    const auto k = static_cast<std::size_t>(i);
    return k < row.count && row.state[k] == SignalState::kValid;
  };
  trace.nominal_r = Eigen::VectorXd::Zero(m);
  trace.nominal_s = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double sum = 0.0;
    std::size_t count = 0;
    for (const rt::TrainingSample* row : nominal) {
      if (valid(*row, i)) {
        sum += row->values[i];
        ++count;
      }
    }
    if (count == 0) {
      throw std::runtime_error("signal '" + trace.signals[static_cast<std::size_t>(i)] +
                               "' was invalid throughout the nominal window");
    }
    trace.nominal_s[i] = sum / static_cast<double>(count);
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    double sum = 0.0;
    for (const rt::TrainingSample* row : nominal) {
      sum += row->pose[static_cast<Eigen::Index>(trace.dofs[static_cast<std::size_t>(j)])];
    }
    trace.nominal_r[j] = sum / static_cast<double>(nominal.size());
  }
  const auto k = static_cast<Eigen::Index>(motion.size());
  trace.t.resize(k);
  trace.r.resize(k, m);
  trace.s.resize(k, n);
  commanded.resize(k, m);
  const std::int64_t t0 = motion.front()->t_ns;
  for (Eigen::Index row = 0; row < k; ++row) {
    const rt::TrainingSample& sample = *motion[static_cast<std::size_t>(row)];
    // Rows are one robot cycle apart; time them by the cycle, as the motion was.
    trace.t[row] = static_cast<double>(row) * cfg_.robot.cycle_ms / 1000.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto d = static_cast<Eigen::Index>(trace.dofs[static_cast<std::size_t>(j)]);
      trace.r(row, j) = sample.pose[d];
      commanded(row, j) = sample.commanded[d];
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      trace.s(row, i) = valid(sample, i) ? sample.values[i] : std::nan("");
    }
  }
  trace.metadata = {
      {"source", "mposd training"},
      {"created", started_},
      {"cycle_s", std::to_string(cfg_.robot.cycle_ms / 1000.0)},
      {"config", cfg_.file},
      {"correction_mode",
       cfg_.robot.mode == config::CorrectionMode::kRelative ? "relative" : "absolute"},
      {"first_ipoc", std::to_string(motion.front()->ipoc)},
      {"duration_s", std::to_string(static_cast<double>(motion.back()->t_ns - t0) * 1e-9)}};
  return trace;
}

void solve_and_write_model(TrainingOutcome& out, const SolveOptions& options, double min_r2) {
  out.solution = solve(out.trace, options);
  out.report = format_report(out.solution, out.trace_path);
  out.without.clear();
  SolveOptions variants = options;
  variants.alignment = out.solution.alignment;  // the variants correct the trace as it did
  for (const std::string& name : out.solution.signals) {
    out.without.push_back(
        solve_variant(out.trace, out.solution.signals, out.solution.dofs, {name}, variants));
  }
  out.acceptable = out.solution.all_observable();
  out.verdict.clear();
  for (const DofFigures& f : out.solution.dof_figures) {
    if (!(f.r2 >= min_r2)) {
      out.acceptable = false;
    }
    if (f.poorly_observable || !(f.r2 >= min_r2)) {
      out.verdict += std::string(out.verdict.empty() ? "" : "; ") + std::string(dof_name(f.dof)) +
                     ": R² " + std::to_string(f.r2) + (f.reason.empty() ? "" : ", " + f.reason);
    }
  }
  ModelProvenance provenance;
  provenance.source_trace = out.trace_path;
  provenance.trace_digest = file_digest(out.trace_path);
  provenance.created = utc_timestamp();
  provenance.options = options;
  provenance.response = out.response;
  write_model(out.model_path, out.solution, provenance);
}

std::string file_stamp(const std::string& utc) { return compact(utc); }

TrainingOutcome TrainingSession::finish() const {
  TrainingOutcome out;
  Eigen::MatrixXd commanded;
  out.trace = build_trace(commanded);
  const std::filesystem::path dir(cfg_.training.directory);
  std::filesystem::create_directories(dir);
  const std::string stamp = compact(started_);
  out.trace_path = (dir / ("trace-" + stamp + ".csv")).string();
  out.model_path = (dir / ("model-" + stamp + ".json")).string();
  write_trace(out.trace_path, out.trace);

  SolveOptions options;
  options.min_r2 = cfg_.training.min_r2;
  // The trace has every configured signal; the model only those not marked `model: false`.
  std::vector<Eigen::Index> used;
  for (std::size_t i = 0; i < cfg_.signals.size(); ++i) {
    if (cfg_.signals[i].model) {
      options.signal_columns.push_back(i);
      used.push_back(static_cast<Eigen::Index>(i));
    }
  }
  // The robot's response: what the sensors saw (Jᵀ·Δs) against what was commanded, from a
  // first solve (solve_and_write_model solves again: it is cheap, and the model is one code path).
  const Eigen::MatrixXd ds =
      (out.trace.s.rowwise() - out.trace.nominal_s.transpose())(Eigen::all, used);
  if (ds.allFinite()) {
    out.response = fit_robot_response(commanded, ds * solve(out.trace, options).jacobian,
                                      cfg_.robot.cycle_ms / 1000.0);
  }
  solve_and_write_model(out, options, cfg_.training.min_r2);
  return out;
}

}  // namespace mpos::daemon
