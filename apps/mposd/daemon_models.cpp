// The daemon's model management on the non-RT side: loading a model with its drop models,
// running a training, and re-solving J when several signals are lost at once.

#include <bit>
#include <cmath>
#include <iostream>

#include "active_model_builder.hpp"
#include "daemon.hpp"
#include "mpos/hal/clock.hpp"
#include "mpos/training/model_file.hpp"

namespace mpos::daemon {

namespace {

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      row.push_back(m(i, j));
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json variant_json(const ModelVariantSolution& v) {
  nlohmann::json j = {{"dropped", v.dropped}, {"observable", v.observable}};
  if (v.observable) {
    j["jacobian"] = matrix_json(v.jacobian);
  } else {
    j["blind_dof"] = std::string(dof_name(v.blind_dof));
    j["reason"] = v.reason;
  }
  return j;
}

std::vector<ModelVariantSolution> solve_single_drops(const Trace& trace, const Model& model) {
  const SolveOptions options = solve_options_of(model);
  std::vector<ModelVariantSolution> out;
  for (const std::string& name : model.signals) {
    out.push_back(solve_variant(trace, model.signals, model.dofs, {name}, options));
  }
  return out;
}

}  // namespace

void Daemon::activate(const Model& model, const std::string& path, std::optional<Trace> trace,
                      std::vector<ModelVariantSolution> without) {
  auto next = std::make_unique<rt::ActiveModel>();
  build_active_model(model, cfg_, ++model_version_, without, *next);
  pipeline_->publish_model(*next);
  active_ = std::move(next);
  model_ = model;
  trace_ = std::move(trace);
  without_ = std::move(without);
  mask_solution_.reset();
  model_path_ = path;
  control_trace_.reset(model, cfg_);
  std::size_t blind = 0;
  for (const ModelVariantSolution& v : without_) {
    blind += v.observable ? 0 : 1;
  }
  std::cerr << "mposd: model " << path << " active (" << model.signals.size() << " signals, "
            << model.dofs.size() << " DOFs, R² " << model.r2_total << "; " << without_.size()
            << " drop models, " << blind << " of them blind; controller delay "
            << active_->params.delay_cycles << " cycles, lag " << active_->params.lag_s * 1000.0
            << " ms)\n";
}

void Daemon::load_model(const std::string& path) {
  // The drop models come from the model's own trace; without it, losing a signal stops safely.
  ModelFiles files = read_model_files(path);
  std::vector<ModelVariantSolution> without;
  if (files.trace) {
    for (const std::string& w : files.trace->warnings) {
      std::cerr << "mposd: warning: the model's trace: " << w << "\n";
    }
    without = solve_single_drops(*files.trace, files.model);
  } else {
    std::cerr << "mposd: warning: " << files.note << "\n";
  }
  activate(files.model, path, std::move(files.trace), std::move(without));
}

std::string Daemon::start_training(bool force) {
  if (training_) {
    return "error: a training is already running";
  }
  const rt::CorrectionCommand cmd = pipeline_->last_command();
  if (cmd.state == rt::LoopState::kPositioning || cmd.state == rt::LoopState::kTracking) {
    return "error: stop the motion first (mpos stop)";
  }
  if (!pipeline_->link_connected()) {
    return "error: the robot is not sending (start RSI on the controller first)";
  }
  auto session = std::make_unique<TrainingSession>(cfg_, force);
  rt::ControlRequest r;
  r.kind = rt::LoopRequest::kTrain;
  r.plan = session->plan();
  trainings_done_ = cmd.trainings_done;
  training_requested_at_ = cmd.sequence;
  if (!pipeline_->request(r)) {
    return "error: request queue full, try again";
  }
  const double seconds =
      r.plan.motion_duration() +
      static_cast<double>(r.plan.settle_cycles + r.plan.nominal_cycles + r.plan.tail_cycles) *
          cfg_.robot.cycle_ms / 1000.0;
  training_ = std::move(session);
  training_drops_at_start_ = pipeline_->training_drops();
  training_status_ = {{"state", "running"}, {"expected_s", seconds}, {"force", force}};
  std::cerr << "mposd: training started (" << seconds << " s)\n";
  return "ok: training started, about " + std::to_string(std::lround(seconds)) + " s";
}

void Daemon::poll_training() {
  if (!training_) {
    return;
  }
  const rt::CorrectionCommand cmd = pipeline_->last_command();
  training_status_["rows"] = training_->rows();
  if (cmd.trainings_done > trainings_done_) {
    drain_trace_rows();  // the training's last rows
    finish_training();
  } else if (cmd.state == rt::LoopState::kFault || cmd.state == rt::LoopState::kIdle) {
    // A command made before the request reached the compute thread says nothing about this
    // training (an old fault, say): the request is taken at the step after the next one made
    // since it was sent.
    if (cmd.sequence < training_requested_at_ + 2 ||
        (cmd.state == rt::LoopState::kIdle && cmd.training_cycles == 0)) {
      return;
    }
    if (cmd.state == rt::LoopState::kFault) {
      training_status_ = {
          {"state", "failed"},
          {"error", std::string("the motion stopped: ") + rt::to_string(cmd.fault)}};
      std::cerr << "mposd: training failed: " << rt::to_string(cmd.fault) << "\n";
      training_.reset();
    }
  }
}

void Daemon::finish_training() {
  const std::unique_ptr<TrainingSession> session = std::move(training_);
  if (pipeline_->training_drops() != training_drops_at_start_) {
    training_status_ = {{"state", "failed"},
                        {"error", "trace rows were dropped on the way from the RT side"}};
    return;
  }
  try {
    const std::int64_t solve_from = monotonic_ns();
    TrainingOutcome out = session->finish();
    std::cerr << "mposd: training solved and written in "
              << (monotonic_ns() - solve_from) / 1'000'000 << " ms\n";
    const bool activate_it = out.acceptable || session->force();
    training_status_ = {{"state", "done"},
                        {"trace", out.trace_path},
                        {"model", out.model_path},
                        {"rows", out.trace.samples()},
                        {"r2_total", out.solution.r2_total},
                        {"acceptable", out.acceptable},
                        {"activated", activate_it},
                        {"verdict", out.verdict},
                        {"report", out.report}};
    nlohmann::json r2;
    for (const DofFigures& f : out.solution.dof_figures) {
      r2[std::string(dof_name(f.dof))] = f.r2;
    }
    training_status_["r2"] = r2;
    training_status_["jacobian"] = matrix_json(out.solution.jacobian);
    training_status_["signals"] = out.solution.signals;
    if (out.response) {
      training_status_["response"] = {{"delay_cycles", out.response->delay_cycles},
                                      {"lag_s", out.response->lag_s},
                                      {"rms_error", out.response->rms_error}};
    }
    telemetry::TrainingRecord tr;
    tr.t_ns = monotonic_ns();
    for (const Dof d : out.solution.dofs) {
      tr.dofs.emplace_back(dof_name(d));
    }
    tr.signals = out.solution.signals;
    tr.n = static_cast<std::uint32_t>(out.solution.jacobian.rows());
    tr.m = static_cast<std::uint32_t>(out.solution.jacobian.cols());
    for (Eigen::Index i = 0; i < out.solution.jacobian.rows(); ++i) {
      for (Eigen::Index j = 0; j < out.solution.jacobian.cols(); ++j) {
        tr.j.push_back(out.solution.jacobian(i, j));
      }
    }
    tr.r2.assign(out.solution.r2.data(), out.solution.r2.data() + out.solution.r2.size());
    tr.r2_total = out.solution.r2_total;
    tr.singular_values.assign(
        out.solution.singular_values.data(),
        out.solution.singular_values.data() + out.solution.singular_values.size());
    tr.trace_file = out.trace_path;
    tr.model_file = out.model_path;
    tr.accepted = activate_it;
    tr.warnings = out.solution.warnings;
    telemetry_->publish(tr);
    std::cerr << "mposd: training done: " << out.trace_path << ", " << out.model_path << ", R² "
              << out.solution.r2_total << (activate_it ? "" : " — not activated: ")
              << (activate_it ? "" : out.verdict) << "\n";
    if (activate_it) {
      activate(read_model(out.model_path), out.model_path, std::move(out.trace),
               std::move(out.without));
    }
  } catch (const std::exception& e) {
    training_status_ = {{"state", "failed"}, {"error", e.what()}};
    std::cerr << "mposd: training failed: " << e.what() << "\n";
  }
}

void Daemon::poll_signal_mask() {
  // Without the robot, signals carried in its packets are all stale: nothing to solve for.
  if (!active_ || !model_ || !pipeline_->link_connected()) {
    return;
  }
  const std::uint64_t mask = pipeline_->last_command().invalid_mask;
  if (std::popcount(mask) < 2 || mask == active_->mask) {
    return;
  }
  std::vector<std::string> dropped;
  for (std::size_t i = 0; i < model_->signals.size(); ++i) {
    if ((mask >> i) & 1U) {
      dropped.push_back(model_->signals[i]);
    }
  }
  ModelVariantSolution v;
  if (trace_) {
    v = solve_variant(*trace_, model_->signals, model_->dofs, dropped, solve_options_of(*model_));
  } else {
    v.dropped = dropped;
    v.blind_dof = model_->dofs.front();
    v.reason = "no trace to re-solve from";
  }
  set_mask_variant(*active_, mask, v);
  pipeline_->publish_model(*active_);
  mask_solution_ = v;
  // The IPOC of the newest command when the re-solve went out: the compute step after it has it.
  const std::uint64_t ipoc = pipeline_->last_command().ipoc;
  std::cerr << "mposd: IPOC " << ipoc << ": re-solved J without " << dropped.size() << " signals: "
            << (v.observable ? "usable" : "cannot see " + std::string(dof_name(v.blind_dof)))
            << "\n";
  nlohmann::json h = {
      {"event", "re_solve"}, {"ipoc", ipoc}, {"dropped", dropped}, {"observable", v.observable}};
  if (!v.observable) {
    h["dof"] = std::string(dof_name(v.blind_dof));
  }
  remember(std::move(h));
}

nlohmann::json Daemon::model_json() const {
  if (!model_) {
    return {{"model", nullptr}};
  }
  nlohmann::json j = {{"model", model_path_},
                      {"version", model_version_},
                      {"signals", model_->signals},
                      {"r2_total", model_->r2_total},
                      {"source_trace", model_->source_trace},
                      {"jacobian", matrix_json(model_->jacobian)}};
  nlohmann::json dofs = nlohmann::json::array();
  for (const Dof d : model_->dofs) {
    dofs.push_back(std::string(dof_name(d)));
  }
  j["dof"] = dofs;
  nlohmann::json without = nlohmann::json::array();
  for (const ModelVariantSolution& v : without_) {
    without.push_back(variant_json(v));
  }
  j["without"] = without;
  if (mask_solution_) {
    j["mask"] = variant_json(*mask_solution_);
  }
  return j;
}

}  // namespace mpos::daemon
