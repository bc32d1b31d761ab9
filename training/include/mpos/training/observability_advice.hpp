#pragma once
// What would make a poorly observable DOF observable (issue 14): from a solved training, the
// motion directions the signals do not see, and for each a distance sensor that would see it,
// from rigid-body kinematics (point_sensor.hpp); and, for a proposed sensor, each DOF's R² as a
// training with it would give, predicted from the same trace.
//
// The missing directions come from the forward fit Δs ≈ Δr·G (Solution::signal_figures): each
// signal's response per DOF in units of its own scatter (the fit residual, which counts noise
// and hysteresis) over half the DOF's training range, W = diag(range/2)·G·diag(1/σ). WWᵀ is the
// information a sample carries about the scaled DOFs; the error of DOF j's estimate points along
// (WWᵀ)⁻¹·e_j, so that is the combination of DOFs that makes j poorly observable: j alone when
// no signal changes with it, j together with another when the signals respond to both alike.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/point_sensor.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {

struct AdviceOptions {
  // How far from the TCP a suggested sensor sits off the rotation axis, mm.
  double offset_mm = 100.0;
  // The suggested sensor's noise σ, mm (the simulated cell's best sensors').
  double noise_sigma = 0.006;
  // Its name, unless the trace has a signal of that name (then "<name>_2", ...).
  std::string sensor_name = "s_new";
};

struct SensorSuggestion {
  PointSensor sensor;            // origin = the offset from the TCP; along the beam it is free
  Eigen::VectorXd sensitivity;   // ∂s/∂r per DOF of the solution (mm/mm, mm/deg)
  std::string reference_signal;  // the signal whose surface it looks at ("" when none)
  // Its response along the missing direction over the DOFs' half ranges, in units of its σ.
  double response_snr = 0.0;
  std::string text;  // the suggestion in words
};

struct ObservabilityAdvice {
  Dof dof = Dof::X;  // the poorly observable DOF the direction is mostly made of
  double r2 = 0.0;   // its R² in the solution
  // The missing direction in DOF units (mm, deg), scaled so that `dof`'s component is 1.
  Eigen::VectorXd direction;
  // The signals' response along it over the half ranges, in units of their scatter (the
  // root-sum-square over the signals): what they see of it beyond the other DOFs' responses.
  double response_snr = 0.0;
  std::string diagnosis;  // what the signals do not see, in words
  // Best first; the first is the suggestion, the others alternatives that see it as well.
  std::vector<SensorSuggestion> suggestions;
};

// One entry per missing direction (two poorly observable DOFs the signals confuse share one);
// empty when every DOF is observable. Throws std::invalid_argument for a solution without the
// per-signal figures or with an offset or σ that is not positive and finite.
std::vector<ObservabilityAdvice> advise_observability(const Solution& solution,
                                                      const AdviceOptions& options = {});

// The advice as lines of text for the integrator (ending in a newline; "" for no advice).
std::string format_advice(const std::vector<ObservabilityAdvice>& advice,
                          const std::vector<Dof>& dofs);

// The solve of `trace` with the sensor's column predicted (added_signal.hpp's
// with_predicted_signal: its kinematic row, its σ as noise, nominal `nominal_mm`), as a
// training with it would give; options as for the solve the trace had (`before`'s alignment is
// reused). Throws std::invalid_argument when the trace has a signal of the sensor's name.
Solution solve_with_sensor(const Trace& trace, const Solution& before, const PointSensor& sensor,
                           const SolveOptions& options, double nominal_mm = 75.0,
                           std::uint64_t seed = 1);

}  // namespace mpos
