#pragma once
// The control trace on mposd's non-RT side (paper 5.2): the rows the compute thread records
// outside a training, read as the active model sees them. Two uses:
//  - signals configured but not in the model (added after the training): one AddedSignalLearner
//    each, fed with the loop's own Δr = Jᵀ·Δs and the signal's value, until its row is
//    determined and a model with it can be offered (`mpos model`, `mpos model accept`);
//  - a replaced sensor (`mpos model reteach`): its new nominal value from readings over a few
//    cycles, with the tool's deviation estimated by the other signals' drop model.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon_config.hpp"
#include "mpos/rt/compute_stage.hpp"
#include "mpos/training/added_signal.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solve_variants.hpp"

namespace mpos::daemon {

// A re-teach in progress or done.
struct Reteach {
  std::string signal;
  std::size_t model_index = 0;       // of the signal in the model
  Eigen::MatrixXd jacobian_without;  // n x m: the drop model without it
  Eigen::VectorXd sensitivity;       // its forward row from the model's trace (m)
  std::size_t wanted = 0;            // rows to average
  std::size_t rows = 0;
  double sum_nominal = 0.0;       // Σ (value − g·Δr)
  std::string state = "running";  // running, done, failed
  std::string error;
  double old_nominal = 0.0;
  double new_nominal = 0.0;
};

class ControlTrace {
 public:
  // For a newly active model: one learner per configured signal the model lacks, all others
  // forgotten (their rows were read with another J).
  void reset(const Model& model, const config::DaemonConfig& cfg);
  void add(const rt::TrainingSample& row);

  // The estimate of every added signal, and the newest re-teach, for `mpos model`.
  nlohmann::json json(const AddedSignalCriteria& criteria) const;
  // Throws std::invalid_argument naming the signal when it is not an added one.
  AddedSignalEstimate estimate(const std::string& signal,
                               const AddedSignalCriteria& criteria) const;

  void start_reteach(Reteach r);
  const std::optional<Reteach>& reteach() const { return reteach_; }
  std::optional<Reteach>& reteach() { return reteach_; }

 private:
  // Δr = Jᵀ·Δs over the model's signals (model DOF order), or nothing when one is invalid.
  std::optional<Eigen::VectorXd> delta_r(const rt::TrainingSample& row,
                                         const Eigen::MatrixXd& jacobian,
                                         std::optional<std::size_t> skip) const;
  bool valid(const rt::TrainingSample& row, std::size_t slot) const;

  std::optional<Model> model_;
  std::vector<std::size_t> model_slots_;  // frame slot of each model signal
  std::vector<AddedSignalLearner> learners_;
  std::vector<std::size_t> learner_slots_;
  Eigen::VectorXd ranges_;        // each model DOF's training range: rows beyond are not learnt
  std::uint64_t ipoc_step_ = 12;  // IPOC per robot cycle (ms)
  std::optional<Reteach> reteach_;
};

}  // namespace mpos::daemon
