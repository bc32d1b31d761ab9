#pragma once
// Turns a model file's model and the daemon's configuration into what the RT side runs on:
// J and s0 placed on the signal frame by signal name, the drop models, the loop's gains,
// limits and stop criterion, and the robot's measured response for the predictive controller.

#include <optional>
#include <string>
#include <vector>

#include "daemon_config.hpp"
#include "mpos/rt/active_model.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solve_variants.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::daemon {

// A model file as the daemon loads it: the model, and the trace it was solved from when that
// is readable and unchanged (the drop models are solved from it; without it a lost signal stops
// motion). `note` says why the trace is not used, if it is not.
struct ModelFiles {
  Model model;
  std::optional<Trace> trace;
  std::string note;
};

// Throws FileError for a model or trace file that does not load, std::invalid_argument for a
// trace that lacks one of the model's signals or DOFs.
ModelFiles read_model_files(const std::string& path);

// Throws std::invalid_argument naming a model signal the configuration lacks, a model DOF that
// robot.dofs does not drive, or a model larger than mposd holds.
void check_model_fits(const Model& model, const config::DaemonConfig& cfg);

// The response figures come from the model when it has them for this cycle time, else from
// the controller's configured defaults.
rt::LoopParams loop_params(const config::DaemonConfig& cfg, const Model* model = nullptr);

// `without[i]` is the model solved without its signal i (empty: none known, so losing a signal
// stops motion safely). Throws what check_model_fits throws.
void build_active_model(const Model& model, const config::DaemonConfig& cfg, std::uint64_t version,
                        const std::vector<ModelVariantSolution>& without, rt::ActiveModel& out);

// Fills the model's one on-demand slot with the solution for `mask` (bits of model signals).
void set_mask_variant(rt::ActiveModel& model, std::uint64_t mask,
                      const ModelVariantSolution& variant);

}  // namespace mpos::daemon
