#pragma once
// Time alignment and backlash correction of a training trace (paper 4.2, Fig. 3): the gap
// between a trace's forward and backward sweeps has two causes, the delay between sampling the
// sensors and reading the robot pose, and the robot's hysteresis (gear backlash). Both make
// the tool lag the reported pose against the direction of motion, so both are estimated here
// together and removed before the solve.
//
// Model, per sensor row i sampled at t_i, signal s, DOF j:
//   s(t_i) = s0 + G·q(t_i − delay),  q_j = r_j − (b_j / 2)·h_j
// where r is the reported pose (linearly interpolated between rows), b_j the full width of
// DOF j's play and h_j its play state: +1 after moving in + (the tool lags behind), −1 after
// moving in −, a linear ramp between the two while a reversal takes up the play, 0 before the
// DOF first moves (the tool starts in the middle of the play). With b_j → 0 this is "the tool
// lags by b_j/2 against the direction of motion, holding the last direction while it stands".
//
// Why the play ramp and not the bare direction: at constant training speed v a delay and a
// backlash give the same steady lag (delay·v = b/2); they differ only at reversals, where the
// play makes the tool stand for b/v while a delay shifts the reversal. A bare direction switch
// fits a reversal worse than a pure delay does, so with it the search would trade the backlash
// for a delay of b/(2v) (40 ms at the simulator's defaults). For the same reason the delay is
// not taken from a cross-correlation of velocities alone: the standstill at each reversal
// shifts the velocity correlation's peak by up to b/(2v).
//
// Estimation: for each candidate delay the poses are interpolated at t_i − delay, the forward
// model is fitted with one play column h_j per DOF next to the pose columns (least squares,
// each signal weighted by its sample-to-sample noise), b_j is read off the play columns and the
// play ramp recomputed with it (a few rounds); the delay is the one whose backlash-corrected
// forward fit leaves the smallest residual: a grid of whole sample intervals, then quarter
// intervals around the best, then a parabola through the three best.
//
// Pure functions: no I/O, no global state.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {

struct TraceAlignmentOptions {
  // Delays searched: ± this many sample intervals (the median spacing of Trace::t).
  double max_delay_cycles = 8.0;
  // Rounds of "fit b, recompute the play ramp with it" per candidate delay.
  int backlash_rounds = 3;
};

struct TraceAlignment {
  // Sign as mpos::sim::TraceSimConfig::sensor_delay: positive when a sensor sample precedes
  // the pose it is recorded with, i.e. the sensors saw the tool at t_i − delay_s.
  double delay_s = 0.0;
  double delay_cycles = 0.0;  // delay_s over cycle_s
  double cycle_s = 0.0;       // median interval between samples
  std::vector<Dof> dofs;      // the trace's DOFs, in trace order
  Eigen::VectorXd backlash;   // full play per DOF (mm for X, Y, Z; deg for A, B, C), ≥ 0
  // Noise-weighted mean square of the plain forward fit Δs ≈ Δr·G, before and after the
  // correction (1 is a fit down to the signals' own noise).
  double mean_square_before = 0.0;
  double mean_square_after = 0.0;
  // The correction is applied only when it explains more than its m + 1 parameters would by
  // chance (Schwarz's criterion); `reason` says why when it is not.
  bool applied = false;
  std::string reason;
};

// Estimates delay and backlash from the trace: all of its DOFs, the given signals (indices
// into Trace::signals; empty means all). Rows with an invalid (NaN) value in a used signal are
// left out of the fits; the poses of all rows drive the play state. Sample times need not be
// evenly spaced. Throws std::invalid_argument for a malformed trace (sizes that disagree,
// times that are not finite and strictly increasing, a non-finite pose), a bad signal index or
// bad options. Too little data to fit gives applied = false with the reason, not an error.
TraceAlignment estimate_alignment(const Trace& trace,
                                  const std::vector<std::size_t>& signal_columns = {},
                                  const TraceAlignmentOptions& options = {});

// The trace with each sensor row paired with the pose at its own sampling time (t_i − delay,
// interpolated; before the first sample the first pose holds, after the last the last) and the
// play taken out of the poses (q above). Rows, times and signals are kept as they are. Throws
// std::invalid_argument when the alignment is for other DOFs or the trace is malformed.
Trace align_trace(const Trace& trace, const TraceAlignment& alignment);

}  // namespace mpos
