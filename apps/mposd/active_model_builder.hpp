#pragma once
// Turns a model file's model and the daemon's configuration into what the RT side runs on:
// J and s0 placed on the signal frame by signal name, the drop models, the loop's gains,
// limits and stop criterion, and the robot's measured response for the predictive controller.

#include <vector>

#include "daemon_config.hpp"
#include "mpos/rt/active_model.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solve_variants.hpp"

namespace mpos::daemon {

// The response figures come from the model when it has them for this cycle time, else from
// the controller's configured defaults.
rt::LoopParams loop_params(const config::DaemonConfig& cfg, const Model* model = nullptr);

// `without[i]` is the model solved without its signal i (empty: none known, so losing a signal
// stops motion safely). Throws std::invalid_argument naming a model signal the configuration
// lacks, or a model DOF that robot.dofs does not drive.
void build_active_model(const Model& model, const config::DaemonConfig& cfg, std::uint64_t version,
                        const std::vector<ModelVariantSolution>& without, rt::ActiveModel& out);

// Fills the model's one on-demand slot with the solution for `mask` (bits of model signals).
void set_mask_variant(rt::ActiveModel& model, std::uint64_t mask,
                      const ModelVariantSolution& variant);

}  // namespace mpos::daemon
