#include "mpos/training/linear_range_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mpos/training/number_text.hpp"

namespace mpos {

std::vector<LinearRangeViolation> outside_linear_range(
    const Model& model, const Eigen::Ref<const Eigen::VectorXd>& signal_values, double margin) {
  if (static_cast<std::size_t>(signal_values.size()) != model.signals.size()) {
    throw std::invalid_argument("linear range check: " + std::to_string(signal_values.size()) +
                                " signal values for a model of " +
                                std::to_string(model.signals.size()) + " signals");
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("linear range check: the margin must be a number ≥ 0, not " +
                                format_number(margin));
  }
  std::vector<LinearRangeViolation> out;
  for (std::size_t i = 0; i < model.signals.size(); ++i) {
    const double value = signal_values[static_cast<Eigen::Index>(i)];
    const auto it =
        std::find_if(model.signal_linear_ranges.begin(), model.signal_linear_ranges.end(),
                     [&](const SignalLinearRange& r) { return r.signal == model.signals[i]; });
    if (!std::isfinite(value) || it == model.signal_linear_ranges.end()) {
      continue;
    }
    const bool below = value < it->min - margin;
    const bool above = value > it->max + margin;
    if (below || above) {
      out.push_back({model.signals[i], value, *it, below ? it->min_cut : it->max_cut});
    }
  }
  return out;
}

std::string describe(const LinearRangeViolation& v) {
  const bool below = v.value < v.range.min;
  return v.signal + " = " + format_fixed(v.value, 4) + " is " + (below ? "below" : "above") +
         " its linear range " + format_fixed(v.range.min, 4) + ".." + format_fixed(v.range.max, 4) +
         (v.beyond_nonlinearity ? " (past a non-linearity found in training)"
                                : " (beyond what training covered)");
}

}  // namespace mpos
