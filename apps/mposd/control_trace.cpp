#include "control_trace.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpos::daemon {

namespace {

// JSON has no infinity: an unknown figure is null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json per_dof(const std::vector<Dof>& dofs, const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < dofs.size() && i < static_cast<std::size_t>(v.size()); ++i) {
    j[std::string(dof_name(dofs[i]))] = finite_or_null(v[static_cast<Eigen::Index>(i)]);
  }
  return j;
}

}  // namespace

void ControlTrace::reset(const Model& model, const config::DaemonConfig& cfg) {
  model_ = model;
  model_slots_.clear();
  learners_.clear();
  learner_slots_.clear();
  reteach_.reset();
  ipoc_step_ = static_cast<std::uint64_t>(cfg.robot.cycle_ms);
  ranges_.resize(static_cast<Eigen::Index>(model.dofs.size()));
  for (std::size_t j = 0; j < model.dofs.size(); ++j) {
    ranges_[static_cast<Eigen::Index>(j)] =
        is_rotational(model.dofs[j]) ? cfg.training.range_deg : cfg.training.range_mm;
  }
  for (const std::string& name : model.signals) {
    for (std::size_t slot = 0; slot < cfg.signals.size(); ++slot) {
      if (cfg.signals[slot].name == name) {
        model_slots_.push_back(slot);
      }
    }
  }
  for (std::size_t slot = 0; slot < cfg.signals.size(); ++slot) {
    const std::string& name = cfg.signals[slot].name;
    // `model: false` keeps a signal out of every model on purpose (a derived signal's raw input).
    if (cfg.signals[slot].model &&
        std::find(model.signals.begin(), model.signals.end(), name) == model.signals.end()) {
      learners_.emplace_back(name, model.dofs, ranges_);
      learner_slots_.push_back(slot);
    }
  }
}

bool ControlTrace::valid(const rt::TrainingSample& row, std::size_t slot) const {
  return slot < row.count && row.state[slot] == SignalState::kValid &&
         std::isfinite(row.values[static_cast<Eigen::Index>(slot)]);
}

std::optional<Eigen::VectorXd> ControlTrace::delta_r(const rt::TrainingSample& row,
                                                     const Eigen::MatrixXd& jacobian,
                                                     std::optional<std::size_t> skip) const {
  Eigen::VectorXd ds = Eigen::VectorXd::Zero(jacobian.rows());
  for (std::size_t i = 0; i < model_slots_.size(); ++i) {
    if (skip && *skip == i) {
      continue;
    }
    if (!valid(row, model_slots_[i])) {
      return std::nullopt;
    }
    ds[static_cast<Eigen::Index>(i)] = row.values[static_cast<Eigen::Index>(model_slots_[i])] -
                                       model_->nominal_s[static_cast<Eigen::Index>(i)];
  }
  return Eigen::VectorXd(jacobian.transpose() * ds);
}

void ControlTrace::add(const rt::TrainingSample& row) {
  if (!model_ || model_slots_.size() != model_->signals.size()) {
    return;
  }
  const std::uint64_t cycle = row.ipoc / ipoc_step_;
  if (!learners_.empty()) {
    const std::optional<Eigen::VectorXd> dr = delta_r(row, model_->jacobian, std::nullopt);
    // Beyond the training's range the model was not made for the deviation, nor the signal
    // known to be linear.
    if (dr && (dr->cwiseAbs().array() <= ranges_.array()).all()) {
      for (std::size_t i = 0; i < learners_.size(); ++i) {
        const std::size_t slot = learner_slots_[i];
        learners_[i].add(
            *dr, valid(row, slot) ? row.values[static_cast<Eigen::Index>(slot)] : std::nan(""),
            cycle);
      }
    }
  }
  if (reteach_ && reteach_->state == "running") {
    Reteach& r = *reteach_;
    const std::size_t slot = model_slots_[r.model_index];
    const std::optional<Eigen::VectorXd> dr = delta_r(row, r.jacobian_without, r.model_index);
    if (dr && valid(row, slot)) {
      r.sum_nominal +=
          retaught_nominal(row.values[static_cast<Eigen::Index>(slot)], r.sensitivity, *dr);
      ++r.rows;
    }
  }
}

AddedSignalEstimate ControlTrace::estimate(const std::string& signal,
                                           const AddedSignalCriteria& criteria) const {
  for (const AddedSignalLearner& l : learners_) {
    if (l.name() == signal) {
      return l.estimate(criteria);
    }
  }
  std::string have;
  for (const AddedSignalLearner& l : learners_) {
    have += (have.empty() ? "" : ", ") + l.name();
  }
  throw std::invalid_argument("'" + signal + "' is not an added signal (configured signals the " +
                              "model lacks: " + (have.empty() ? "none" : have) + ")");
}

void ControlTrace::start_reteach(Reteach r) { reteach_ = std::move(r); }

nlohmann::json ControlTrace::json(const AddedSignalCriteria& criteria) const {
  nlohmann::json added = nlohmann::json::array();
  for (const AddedSignalLearner& l : learners_) {
    const AddedSignalEstimate e = l.estimate(criteria);
    nlohmann::json j = {{"signal", e.name},
                        {"state", e.determined ? "determined" : "learning"},
                        {"samples", e.samples},
                        {"runs", e.runs},
                        {"nominal", e.nominal},
                        {"sensitivity", per_dof(e.dofs, e.sensitivity)},
                        {"sensitivity_se", per_dof(e.dofs, e.sensitivity_se)},
                        {"noise_rms", e.noise_rms},
                        {"residual_rms", e.residual_rms},
                        {"r2", e.r2},
                        {"motion_condition", finite_or_null(e.motion_condition)},
                        {"worst_relative_error", finite_or_null(e.worst_relative_error)}};
    if (!e.determined) {
      j["verdict"] = e.verdict;
    }
    added.push_back(j);
  }
  nlohmann::json out = {{"added", added}};
  if (reteach_) {
    const Reteach& r = *reteach_;
    out["reteach"] = {{"signal", r.signal},
                      {"state", r.state},
                      {"rows", r.rows},
                      {"wanted", r.wanted},
                      {"old_nominal", r.old_nominal}};
    if (r.state == "done") {
      out["reteach"]["new_nominal"] = r.new_nominal;
      out["reteach"]["shift"] = r.new_nominal - r.old_nominal;
    }
    if (!r.error.empty()) {
      out["reteach"]["error"] = r.error;
    }
  }
  return out;
}

}  // namespace mpos::daemon
