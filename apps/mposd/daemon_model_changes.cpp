// The model changed without a training (paper 5.2): a signal added after the training learnt
// from the control trace and accepted (`mpos model accept`), and a replaced sensor re-taught
// (`mpos model reteach`). Both write a trace and a model beside the training's and activate
// them as a training's are activated, with their drop models.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "active_model_builder.hpp"
#include "daemon.hpp"
#include "mpos/training/linear_range_check.hpp"
#include "mpos/training/model_file.hpp"

namespace mpos::daemon {

namespace {

// The same seed for the same signal, so accepting it twice gives the same model.
std::uint64_t seed_of(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : name) {
    h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  }
  return h;
}

// Re-teaching averages the readings over this long (and at least 20 rows).
constexpr double kReteachSeconds = 0.5;
// A signal this far beyond its linear range (its units) is flagged: noise at an end is not.
constexpr double kRangeMargin = 0.05;

}  // namespace

void Daemon::check_linear_range(const rt::TrainingSample& row) {
  const bool moving =
      row.loop_state == rt::LoopState::kPositioning || row.loop_state == rt::LoopState::kTracking;
  if (!moving) {
    range_checked_ = false;  // the next motion is checked again
    return;
  }
  if (range_checked_ || !model_ || !active_ || model_->signal_linear_ranges.empty()) {
    return;
  }
  // The first row of the motion with every model signal valid (just after RSI comes back, a
  // signal may still be judged a jump).
  Eigen::VectorXd values(static_cast<Eigen::Index>(model_->signals.size()));
  for (std::size_t i = 0; i < model_->signals.size(); ++i) {
    const std::size_t slot = active_->frame_index[i];
    if (slot >= row.count || row.state[slot] != SignalState::kValid) {
      return;
    }
    values[static_cast<Eigen::Index>(i)] = row.values[static_cast<Eigen::Index>(slot)];
  }
  range_checked_ = true;
  std::vector<std::string> outside;
  for (const LinearRangeViolation& v : outside_linear_range(*model_, values, kRangeMargin)) {
    outside.push_back(describe(v));
    std::cerr << "mposd: warning: IPOC " << row.ipoc << ": " << outside.back()
              << "; the correction extrapolates the model there\n";
  }
  if (!outside.empty()) {
    remember({{"event", "outside_linear_range"}, {"ipoc", row.ipoc}, {"signals", outside}});
  }
}

void Daemon::drain_trace_rows() {
  rt::TrainingSample row;
  while (pipeline_->pop_training_sample(row)) {
    if (row.loop_state == rt::LoopState::kTraining) {
      if (training_) {
        training_->add(row);
      }
    } else {
      control_trace_.add(row);
      check_linear_range(row);
    }
  }
  if (control_trace_.reteach() && control_trace_.reteach()->state == "running" &&
      control_trace_.reteach()->rows >= control_trace_.reteach()->wanted) {
    finish_reteach();
  }
}

std::string Daemon::model_request(const std::string& request) {
  std::istringstream words(request);
  std::string verb;
  std::string action;
  std::string signal;
  std::string extra;
  words >> verb >> action >> signal >> extra;
  if (action.empty()) {
    nlohmann::json j = model_json();
    j.update(control_trace_.json(added_criteria_));
    if (trace_) {
      for (nlohmann::json& added : j["added"]) {
        added["offered"] = offered_weights(added["signal"].get<std::string>());
      }
    }
    return j.dump(2);
  }
  if (signal.empty() || !extra.empty() || (action != "accept" && action != "reteach")) {
    return "error: expected 'model', 'model accept SIGNAL' or 'model reteach SIGNAL', not '" +
           request + "'";
  }
  if (!model_ || !trace_) {
    return model_ ? "error: the active model's trace is not readable (" + model_->source_trace +
                        "): nothing to solve the new model from"
                  : "error: no active model (train first)";
  }
  if (training_) {
    return "error: a training is running";
  }
  return action == "accept" ? accept_added_signal(signal) : start_reteach(signal);
}

Trace Daemon::predicted_trace(const AddedSignalEstimate& e) const {
  const TraceAlignment* alignment =
      model_->align && model_->alignment ? &*model_->alignment : nullptr;
  return with_predicted_signal(*trace_, e, seed_of(e.name), alignment);
}

SolveOptions Daemon::options_for(const Trace& trace, const std::string& added) const {
  SolveOptions o = solve_options_of(*model_);
  std::vector<std::string> signals = model_->signals;
  if (!added.empty()) {
    signals.push_back(added);
  }
  o.signal_columns = signal_columns(trace, signals);  // not the trace's `model: false` ones
  o.dof_columns = dof_columns(trace, model_->dofs);
  return o;
}

TrainingOutcome Daemon::write_model_change(Trace trace, const std::string& suffix,
                                           const std::string& added) {
  TrainingOutcome out;
  out.trace = std::move(trace);
  const std::filesystem::path dir(cfg_.training.directory);
  std::filesystem::create_directories(dir);
  const std::string stamp = file_stamp(utc_timestamp());
  out.trace_path = (dir / ("trace-" + stamp + "-" + suffix + ".csv")).string();
  out.model_path = (dir / ("model-" + stamp + "-" + suffix + ".json")).string();
  write_trace(out.trace_path, out.trace);
  out.response = model_->response;  // the robot did not change
  solve_and_write_model(out, options_for(out.trace, added), cfg_.training.min_r2);
  return out;
}

nlohmann::json Daemon::offered_weights(const std::string& signal) const {
  const AddedSignalEstimate e = control_trace_.estimate(signal, added_criteria_);
  if (!std::isfinite(e.motion_condition)) {
    return nullptr;  // nothing to solve with yet
  }
  try {
    const Trace t = predicted_trace(e);
    const Solution s = solve(t, options_for(t, signal));
    nlohmann::json weights = nlohmann::json::object();
    const auto row = static_cast<Eigen::Index>(s.signals.size() - 1);
    for (std::size_t j = 0; j < s.dofs.size(); ++j) {
      weights[std::string(dof_name(s.dofs[j]))] = s.jacobian(row, static_cast<Eigen::Index>(j));
    }
    return {{"weights", weights}, {"r2_total", s.r2_total}, {"determined", e.determined}};
  } catch (const std::exception& ex) {
    return {{"error", ex.what()}};
  }
}

void Daemon::adopt_model_change(TrainingOutcome& out, const std::string& what) {
  if (!out.acceptable) {
    throw std::runtime_error("the new model is not good enough (" + out.verdict +
                             "); the active one stays (" + out.model_path + " written)");
  }
  activate(read_model(out.model_path), out.model_path, std::move(out.trace),
           std::move(out.without));
  remember({{"event", "model_change"}, {"what", what}, {"model", model_path_}});
}

std::string Daemon::accept_added_signal(const std::string& signal) {
  try {
    const AddedSignalEstimate e = control_trace_.estimate(signal, added_criteria_);
    if (!e.determined) {
      return "error: " + signal + " is not determined yet: " + e.verdict;
    }
    TrainingOutcome out = write_model_change(predicted_trace(e), "with-" + signal, signal);
    const auto row = static_cast<Eigen::Index>(out.solution.signals.size() - 1);
    std::ostringstream weights;
    for (Eigen::Index j = 0; j < out.solution.jacobian.cols(); ++j) {
      weights << (j == 0 ? "" : " ") << dof_name(out.solution.dofs[static_cast<std::size_t>(j)])
              << " " << out.solution.jacobian(row, j);
    }
    adopt_model_change(out, "accepted " + signal);
    std::cerr << "mposd: accepted added signal " << signal << " (" << e.samples
              << " control-trace samples; weights " << weights.str() << "): " << model_path_
              << "\n";
    return "ok: " + signal + " accepted (" + std::to_string(e.samples) +
           " control-trace samples; its weights " + weights.str() + "; R² " +
           std::to_string(out.solution.r2_total) + "): " + model_path_;
  } catch (const std::exception& e) {
    return std::string("error: accepting ") + signal + ": " + e.what();
  }
}

std::string Daemon::start_reteach(const std::string& signal) {
  const auto it = std::find(model_->signals.begin(), model_->signals.end(), signal);
  if (it == model_->signals.end()) {
    return "error: '" + signal + "' is not one of the model's signals";
  }
  if (control_trace_.reteach() && control_trace_.reteach()->state == "running") {
    return "error: re-teaching " + control_trace_.reteach()->signal + " already";
  }
  if (!pipeline_->link_connected()) {
    return "error: the robot is not sending (the signals come with its packets)";
  }
  Reteach r;
  r.signal = signal;
  r.model_index = static_cast<std::size_t>(it - model_->signals.begin());
  const ModelVariantSolution& without = without_.at(r.model_index);
  if (!without.observable) {
    return "error: without " + signal + " the other signals cannot see " +
           std::string(dof_name(without.blind_dof)) +
           ": the tool's deviation cannot be told apart from the new zero; train instead";
  }
  r.jacobian_without = without.jacobian;
  try {
    const SolveOptions options = options_for(*trace_, "");
    r.sensitivity = solve(*trace_, options).signal_figures.at(r.model_index).sensitivity;
  } catch (const std::exception& e) {
    return std::string("error: re-teaching ") + signal + ": " + e.what();
  }
  r.old_nominal = model_->nominal_s[static_cast<Eigen::Index>(r.model_index)];
  r.wanted = std::max<std::size_t>(
      20, static_cast<std::size_t>(std::lround(kReteachSeconds * 1000.0 / cfg_.robot.cycle_ms)));
  control_trace_.start_reteach(std::move(r));
  return "ok: re-teaching " + signal + " over " + std::to_string(control_trace_.reteach()->wanted) +
         " cycles";
}

void Daemon::finish_reteach() {
  Reteach r = *control_trace_.reteach();
  try {
    r.new_nominal = r.sum_nominal / static_cast<double>(r.rows);
    TrainingOutcome out =
        write_model_change(with_shifted_signal(*trace_, r.signal, r.new_nominal - r.old_nominal),
                           "reteach-" + r.signal);
    adopt_model_change(out, "re-taught " + r.signal);
    r.state = "done";
    std::cerr << "mposd: re-taught " << r.signal << ": nominal " << r.old_nominal << " → "
              << r.new_nominal << " (" << r.rows << " rows): " << model_path_ << "\n";
  } catch (const std::exception& e) {
    r.state = "failed";
    r.error = e.what();
    std::cerr << "mposd: re-teaching " << r.signal << " failed: " << e.what() << "\n";
  }
  control_trace_.start_reteach(std::move(r));  // activate() started the control trace over
}

}  // namespace mpos::daemon
