#pragma once
// The linear range of each signal (paper 5.2: "detect the linearity range for each DOF using the
// trace data before actually calculating the Jacobian"): per DOF, from its sweep (the rows where
// that DOF moves and the others stand), and per signal, the interval of the DOF around the
// nominal pose in which the signal responds linearly. A sensor that saturates near the end of
// its measuring range, or a beam that runs off an edge of the work object, bends or kinks the
// response; samples beyond the bend would pull J away from the sensitivities at the nominal pose.
//
// How (src/linear_range.cpp): the sweep's DOF offsets are cut into equal bins; a line is fitted
// to the central bins (around the nominal pose, which must itself be linear), and the range
// grows outward one bin at a time, refitting as it goes, while each new bin's mean lies within
// `tolerance` times the central fit's residual rms of the line. The residual rms includes the
// noise and the hysteresis (backlash, delay), whose direction-dependent offsets average out in a
// bin's mean but not in the residual, so the test does not mistake them for a bend. One failing
// bin followed by a passing one is taken as an outlier; two in a row end the range before them.
// Empty bins (a NaN stretch of the signal) are skipped.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "mpos/hal/dof.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {

struct LinearRangeOptions {
  std::size_t bins = 40;            // over the sweep's extent; ≥ 8
  double central_fraction = 0.3;    // of the bins, centred on the nominal pose, for the first fit
  double tolerance = 2.0;           // times the central fit's residual rms, for a bin's mean
  double standing_fraction = 0.02;  // a DOF "stands" within this fraction of its own extent
  std::size_t min_samples = 20;     // a sweep with fewer valid samples is not judged
};

// One signal on one DOF. Offsets are from the nominal pose, in the DOF's unit (mm, deg).
struct LinearRange {
  std::string signal;
  Dof dof = Dof::X;
  // false: too few samples, no sweep, or one that reaches only one side of nominal (or less
  // than a quarter as far on one side as on the other); the whole range is used.
  bool determined = false;
  double sweep_low = 0.0;  // the extent of the DOF's sweep over this signal's valid samples
  double sweep_high = 0.0;
  double low = 0.0;  // the linear range; equals the sweep's end where nothing was cut
  double high = 0.0;
  bool low_cut = false;  // the range ends before the sweep does: a non-linearity was found
  bool high_cut = false;
  double slope = 0.0;         // of the fitted line, signal units per DOF unit
  double signal_low = 0.0;    // the line's signal value at `low` (absolute)
  double signal_high = 0.0;   // and at `high`
  double residual_rms = 0.0;  // of the central fit
  std::size_t samples = 0;    // the sweep's valid samples of this signal

  bool cut() const { return low_cut || high_cut; }
};

// The signal values over which a signal was seen linear in training: the hull of its per-DOF
// intervals. `min_cut` says that the lower end is where a non-linearity began (not merely where
// the training went no further); likewise `max_cut`.
struct SignalLinearRange {
  std::string signal;
  double min = 0.0;
  double max = 0.0;
  bool min_cut = false;
  bool max_cut = false;
};

// Per DOF (dof_columns, indices into trace.dofs) and signal (signal_columns, into
// trace.signals); empty lists mean all. The result is DOF-major: entry j·n + i is DOF j,
// signal i. Throws std::invalid_argument for bad options or an index out of range.
std::vector<LinearRange> detect_linear_ranges(const Trace& trace,
                                              const LinearRangeOptions& options = {},
                                              const std::vector<std::size_t>& dof_columns = {},
                                              const std::vector<std::size_t>& signal_columns = {});

// The hull per signal, in the order the signals first appear in `ranges`.
std::vector<SignalLinearRange> signal_linear_ranges(const std::vector<LinearRange>& ranges);

// Whether a row's DOF offsets (from nominal; one per DOF in the order of `dofs`) lie inside the
// linear range of every signal on every DOF. Only cut ends limit: the rest of the trace's
// extent stays usable.
bool inside_linear_ranges(const std::vector<LinearRange>& ranges, const std::vector<Dof>& dofs,
                          const Eigen::Ref<const Eigen::VectorXd>& offsets);

// Removes from `rows` (indices into the trace) those outside inside_linear_ranges, with the
// DOFs dof_columns (indices into trace.dofs) that `ranges` were detected on. Returns how many.
std::size_t remove_nonlinear_rows(const Trace& trace, const std::vector<std::size_t>& dof_columns,
                                  const std::vector<LinearRange>& ranges,
                                  std::vector<Eigen::Index>& rows);

// The solve's warning for `removed` of `total` rows left out, naming the cut ends; empty when
// none were.
std::string nonlinear_rows_warning(const std::vector<LinearRange>& ranges, std::size_t removed,
                                   std::size_t total);

// The report's section: the sweeps' extents, then one line per signal with its range on each
// DOF ("full" when nothing was cut) and its usable value interval. Empty when `ranges` is.
std::string format_linear_ranges(const std::vector<LinearRange>& ranges);

}  // namespace mpos
