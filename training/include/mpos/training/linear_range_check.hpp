#pragma once
// Whether positioning starts where the model holds: each signal's value against the interval in
// which training saw it linear (the model's signal_linear_ranges, linear_range.hpp). Outside it
// J extrapolates past a bend (a saturating sensor, a beam off an edge) or beyond what training
// covered, and the correction is not to be trusted. Pure: the daemon decides what to do.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mpos/training/linear_range.hpp"
#include "mpos/training/model_file.hpp"

namespace mpos {

struct LinearRangeViolation {
  std::string signal;
  double value = 0.0;
  SignalLinearRange range;  // the interval it is outside
  // The end it is beyond was a detected non-linearity (min_cut/max_cut), not merely the end of
  // the training's reach.
  bool beyond_nonlinearity = false;
};

// `signal_values`: one per model signal, in model.signals order (absolute values, as s0).
// `margin` (signal units, ≥ 0) widens each interval, so noise at an end does not flag. A NaN
// value (an invalid sample) and a signal without an interval are never flagged. Throws
// std::invalid_argument for a size that is not the model's signal count or a bad margin.
std::vector<LinearRangeViolation> outside_linear_range(
    const Model& model, const Eigen::Ref<const Eigen::VectorXd>& signal_values,
    double margin = 0.0);

// "s3 = 79.1 is above its linear range 70.2..78.4 (a non-linearity)", for the daemon's warning.
std::string describe(const LinearRangeViolation& violation);

}  // namespace mpos
