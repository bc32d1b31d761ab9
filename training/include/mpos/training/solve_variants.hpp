#pragma once
// The model solved again from its trace with some signals left out (paper 4.3: a failed sensor
// is dropped and J re-solved from the saved trace). The daemon solves every single-signal drop
// at training time and any other mask on demand; `mpos solve --drop` runs the same solve, so
// both give the same J for the same mask.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {

struct ModelVariantSolution {
  std::vector<std::string> dropped;
  bool observable = false;
  Dof blind_dof = Dof::X;  // when not observable: the DOF the rest sees least (lowest R²)
  std::string reason;      // when not observable
  // n x m in the order of `signals` passed in; the rows of dropped signals are zero.
  Eigen::MatrixXd jacobian;
};

// `signals` and `dofs` are the model's, all in the trace; `dropped` ⊂ `signals`. A DOF counts as
// seen when the solve gives it R² ≥ options.min_r2 and does not name it poorly observable.
// Throws std::invalid_argument when a name is not in the trace.
ModelVariantSolution solve_variant(const Trace& trace, const std::vector<std::string>& signals,
                                   const std::vector<Dof>& dofs,
                                   const std::vector<std::string>& dropped,
                                   const SolveOptions& options);

// Indices of `names` in the trace's signals (for SolveOptions); throws std::invalid_argument
// naming one that is missing.
std::vector<std::size_t> signal_columns(const Trace& trace, const std::vector<std::string>& names);
std::vector<std::size_t> dof_columns(const Trace& trace, const std::vector<Dof>& dofs);

}  // namespace mpos
