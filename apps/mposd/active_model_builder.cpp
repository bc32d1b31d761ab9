#include "active_model_builder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace mpos::daemon {

namespace {

void fill_variant(rt::ModelVariant& v, const ModelVariantSolution& s) {
  v.observable = s.observable;
  v.blind_dof = s.blind_dof;
  v.jacobian.setZero();
  if (s.observable) {
    v.jacobian.topLeftCorner(s.jacobian.rows(), s.jacobian.cols()) = s.jacobian;
  }
}

// The one-side approach on the DOFs the model controls (a side on any other DOF would wait
// for a far point Δr never shows). The overshoot must take up the play: at least twice what
// the training measured.
void set_approach(const config::ControllerConfig& c, const Model* model, rt::LoopParams& p) {
  for (const auto& [dof, side] : c.approach) {
    if (model == nullptr ||
        std::find(model->dofs.begin(), model->dofs.end(), dof) == model->dofs.end()) {
      continue;
    }
    const auto d = static_cast<Eigen::Index>(dof);
    const double configured =
        is_rotational(dof) ? c.approach_overshoot_deg : c.approach_overshoot_mm;
    p.approach_side[static_cast<std::size_t>(d)] = static_cast<std::int8_t>(side);
    p.approach_overshoot[d] = std::max(configured, 2.0 * p.backlash[d]);
  }
}

// The encoder's signal by its slot in the signal frame (the configuration's order).
void set_conveyor_encoder(const config::DaemonConfig& cfg, rt::LoopParams& p) {
  const auto& e = cfg.controller.conveyor_encoder;
  for (std::size_t i = 0; !e.signal.empty() && i < cfg.signals.size(); ++i) {
    if (cfg.signals[i].name == e.signal) {
      p.encoder_slot = static_cast<std::int16_t>(i);
      p.encoder_direction.head<3>() << e.direction[0], e.direction[1], e.direction[2];
    }
  }
}

}  // namespace

rt::LoopParams loop_params(const config::DaemonConfig& cfg, const Model* model) {
  rt::LoopParams p;
  p.cycle_s = cfg.robot.cycle_ms / 1000.0;
  p.controller = cfg.controller.kind == config::ControllerKind::kPredictive
                     ? rt::ControllerKind::kPredictive
                     : rt::ControllerKind::kProportional;
  p.kp = cfg.controller.kp;
  p.gain = cfg.controller.gain;
  p.delay_cycles = cfg.controller.delay_cycles;
  p.lag_s = cfg.controller.lag_ms / 1000.0;
  if (model != nullptr && model->response &&
      std::abs(model->response->cycle_s - p.cycle_s) < 1e-6) {
    p.delay_cycles = model->response->delay_cycles;
    p.lag_s = model->response->lag_s;
  }
  if (model != nullptr && model->align && model->alignment && model->alignment->applied) {
    const TraceAlignment& a = *model->alignment;
    for (std::size_t j = 0; j < a.dofs.size() && j < static_cast<std::size_t>(a.backlash.size());
         ++j) {
      p.backlash[static_cast<Eigen::Index>(a.dofs[j])] = a.backlash[static_cast<Eigen::Index>(j)];
    }
  }
  set_approach(cfg.controller, model, p);
  set_conveyor_encoder(cfg, p);
  for (const Dof d : cfg.controller.conveyor_dofs) {
    p.conveyor_mask = static_cast<std::uint8_t>(p.conveyor_mask | (1U << static_cast<unsigned>(d)));
  }
  p.max_speed_mm_s = cfg.controller.max_speed_mm_s;
  p.max_speed_deg_s = cfg.controller.max_speed_deg_s;
  p.max_step_mm = cfg.limits.max_step_mm;
  p.max_step_deg = cfg.limits.max_step_deg;
  p.max_offset_mm = cfg.limits.max_offset_mm;
  p.max_offset_deg = cfg.limits.max_offset_deg;
  p.max_rate_mm_s = cfg.limits.max_rate_mm_s;
  p.max_rate_deg_s = cfg.limits.max_rate_deg_s;
  p.tolerance_mm = cfg.positioning.tolerance_mm;
  p.tolerance_deg = cfg.positioning.tolerance_deg;
  p.hold_s = cfg.positioning.hold_ms / 1000.0;
  p.timeout_s = cfg.positioning.timeout_s;
  return p;
}

ModelFiles read_model_files(const std::string& path) {
  ModelFiles out{read_model(path), std::nullopt, {}};
  const Model& model = out.model;
  std::error_code ec;
  if (model.source_trace.empty() || !std::filesystem::exists(model.source_trace, ec)) {
    out.note = "the model's trace '" + model.source_trace +
               "' is not readable; no drop models (a lost signal stops motion)";
    return out;
  }
  if (!model.trace_digest.empty() && file_digest(model.source_trace) != model.trace_digest) {
    out.note = model.source_trace + " changed since the model was solved; no drop models";
    return out;
  }
  out.trace = read_trace(model.source_trace);
  try {
    // What solving the drop models needs of the trace.
    signal_columns(*out.trace, model.signals);
    dof_columns(*out.trace, model.dofs);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("the model's trace " + model.source_trace + ": " + e.what());
  }
  return out;
}

namespace {

std::size_t signal_slot(const Model& model, std::size_t i, const config::DaemonConfig& cfg) {
  const auto it =
      std::find_if(cfg.signals.begin(), cfg.signals.end(),
                   [&](const config::SignalConfig& s) { return s.name == model.signals[i]; });
  if (it == cfg.signals.end()) {
    throw std::invalid_argument("the model uses signal '" + model.signals[i] +
                                "', which the configuration does not define");
  }
  return static_cast<std::size_t>(it - cfg.signals.begin());
}

}  // namespace

void check_model_fits(const Model& model, const config::DaemonConfig& cfg) {
  if (model.signals.size() > kMaxSignals || model.dofs.size() > kMaxDofs) {
    throw std::invalid_argument("the model has more signals or DOFs than mposd holds");
  }
  for (std::size_t i = 0; i < model.signals.size(); ++i) {
    signal_slot(model, i, cfg);
  }
  for (const Dof d : model.dofs) {
    if (std::find(cfg.robot.dofs.begin(), cfg.robot.dofs.end(), d) == cfg.robot.dofs.end()) {
      throw std::invalid_argument("the model controls " + std::string(dof_name(d)) +
                                  ", which robot.dofs does not drive");
    }
  }
}

void build_active_model(const Model& model, const config::DaemonConfig& cfg, std::uint64_t version,
                        const std::vector<ModelVariantSolution>& without, rt::ActiveModel& a) {
  check_model_fits(model, cfg);
  a = rt::ActiveModel{};
  a.version = version;
  a.params = loop_params(cfg, &model);
  a.signals = static_cast<std::uint32_t>(model.signals.size());
  a.dofs = static_cast<std::uint32_t>(model.dofs.size());
  for (std::size_t i = 0; i < model.signals.size(); ++i) {
    a.frame_index[i] = static_cast<std::uint8_t>(signal_slot(model, i, cfg));
    a.s0[static_cast<Eigen::Index>(i)] = model.nominal_s[static_cast<Eigen::Index>(i)];
  }
  for (std::size_t j = 0; j < model.dofs.size(); ++j) {
    a.dof[j] = model.dofs[j];
  }
  a.jacobian.topLeftCorner(model.jacobian.rows(), model.jacobian.cols()) = model.jacobian;
  for (std::size_t i = 0; i < without.size() && i < model.signals.size(); ++i) {
    fill_variant(a.without[i], without[i]);
  }
}

void set_mask_variant(rt::ActiveModel& model, std::uint64_t mask,
                      const ModelVariantSolution& variant) {
  model.mask = mask;
  fill_variant(model.mask_variant, variant);
}

}  // namespace mpos::daemon
