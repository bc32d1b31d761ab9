#pragma once
// What the compute stage runs on, handed from the non-RT side through a triple buffer: the
// trained model (s0, J) mapped onto the signal frame, and the loop's gains and limits.
// Fixed size, so the hand-off copies it without heap.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "mpos/hal/pose.hpp"

#include "mpos/hal/dof.hpp"
#include "mpos/hal/model_variant.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos::rt {

using ModelJacobian =
    Eigen::Matrix<double, static_cast<int>(kMaxSignals), static_cast<int>(kMaxDofs)>;

// Which controller drives the loop (controller.hpp explains both).
enum class ControllerKind : std::uint8_t { kProportional, kPredictive };

struct LoopParams {
  double cycle_s = 0.012;
  ControllerKind controller = ControllerKind::kPredictive;
  double kp = 0.2;       // proportional: the paper's gain
  double gain = 0.6;     // predictive: gain on the predicted deviation
  int delay_cycles = 3;  // predictive: the robot's dead time, cycles (from the training)
  double lag_s = 0.016;  // predictive: its first-order lag (from the training)
  // Bit d (a Dof): a tracked part may move along it, its velocity is fed forward (controller.hpp).
  std::uint8_t conveyor_mask = 0;
  // A conveyor encoder (conveyor_encoder.hpp): the frame slot of its signal (−1: none) and the
  // part's motion per unit of it (mm). While tracking, its velocity is fed forward instead of
  // the one estimated from the loop's measurements.
  std::int16_t encoder_slot = -1;
  PoseVector encoder_direction = PoseVector::Zero();
  // The robot's play per DOF (full width, mm and deg; from the training's trace alignment): the
  // tool follows a reversing command only once it is taken up.
  PoseVector backlash = PoseVector::Zero();
  // The one-side approach of positioning (one_side_approach.hpp): per DOF +1 or −1, the
  // direction its last motion goes in (0: none), and how far past the target that last leg
  // starts (mm, deg; more than the play).
  std::array<std::int8_t, 6> approach_side{};
  PoseVector approach_overshoot = PoseVector::Zero();
  double max_speed_mm_s = 10.0;  // the controller's own limit (normal motion)
  double max_speed_deg_s = 1.0;
  double max_step_mm = 0.5;  // safety limits: exceeding one is a fault
  double max_step_deg = 0.05;
  double max_offset_mm = 10.0;
  double max_offset_deg = 2.0;
  double max_rate_mm_s = 25.0;  // correction within any one second
  double max_rate_deg_s = 2.5;
  double tolerance_mm = 0.01;  // stop criterion (paper 4.3: 0.01 mm over 120 ms)
  double tolerance_deg = 0.001;
  double hold_s = 0.12;
  double timeout_s = 20.0;  // positioning that has not converged by then is a fault
  // Two or more signals lost at once: the non-RT side solves a model for that mask; motion
  // holds meanwhile, and stops with a fault if none has come by then.
  double mask_wait_s = 0.5;
};

// J for one set of usable signals: the model solved again with some signals left out (their rows
// are zero), or the verdict that the rest cannot see every controlled DOF.
struct ModelVariant {
  bool observable = false;
  Dof blind_dof = Dof::X;  // when not observable: the DOF the remaining signals cannot see
  ModelJacobian jacobian = ModelJacobian::Zero();
};

struct ActiveModel {
  std::uint64_t version = 0;                            // 0: no model loaded
  std::uint32_t signals = 0;                            // n: rows of J in use
  std::uint32_t dofs = 0;                               // m: columns of J in use
  std::array<std::uint8_t, kMaxSignals> frame_index{};  // model row i reads frame signal [i]
  std::array<Dof, kMaxDofs> dof{};                      // model column j drives DOF dof[j]
  SignalVector s0 = SignalVector::Zero();
  ModelJacobian jacobian = ModelJacobian::Zero();
  // Solved at training time, so losing any one signal switches J within the cycle it is seen.
  std::array<ModelVariant, kMaxSignals> without{};
  // One more mask (two or more signals lost), solved on demand by the non-RT side.
  std::uint64_t mask = 0;  // bit i: model signal i left out; 0: none solved
  ModelVariant mask_variant;
  LoopParams params;
};

}  // namespace mpos::rt
