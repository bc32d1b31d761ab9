// Detecting each signal's linear range on each DOF's sweep (see linear_range.hpp for the method).

#include "mpos/training/linear_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

std::vector<std::size_t> all_or(const std::vector<std::size_t>& requested, std::size_t available,
                                const char* what) {
  if (requested.empty()) {
    std::vector<std::size_t> all(available);
    for (std::size_t i = 0; i < available; ++i) {
      all[i] = i;
    }
    return all;
  }
  for (const std::size_t c : requested) {
    if (c >= available) {
      throw std::invalid_argument(std::string("linear range: ") + what + " index " +
                                  std::to_string(c) + " is out of range (the trace has " +
                                  std::to_string(available) + ")");
    }
  }
  return requested;
}

void check(const LinearRangeOptions& o) {
  if (o.bins < 8) {
    throw std::invalid_argument("linear range: bins must be at least 8, not " +
                                std::to_string(o.bins));
  }
  if (!(o.central_fraction > 0.0 && o.central_fraction < 1.0)) {
    throw std::invalid_argument("linear range: central_fraction must be within (0, 1), not " +
                                format_number(o.central_fraction));
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    throw std::invalid_argument("linear range: tolerance must be a positive number, not " +
                                format_number(o.tolerance));
  }
  if (!(o.standing_fraction >= 0.0 && o.standing_fraction < 1.0)) {
    throw std::invalid_argument("linear range: standing_fraction must be within [0, 1), not " +
                                format_number(o.standing_fraction));
  }
  if (o.min_samples < 3) {
    throw std::invalid_argument("linear range: min_samples must be at least 3");
  }
}

// Least-squares line y = a + b·x from running sums, over x relative to the sweep (well
// conditioned: x is an offset from nominal).
struct LineSums {
  double n = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  double sxx = 0.0;
  double sxy = 0.0;

  void add(double x, double y, double weight = 1.0) {
    n += weight;
    sx += weight * x;
    sy += weight * y;
    sxx += weight * x * x;
    sxy += weight * x * y;
  }
  void add(const LineSums& o) {
    n += o.n;
    sx += o.sx;
    sy += o.sy;
    sxx += o.sxx;
    sxy += o.sxy;
  }
  // Slope 0 when x does not vary (all at nominal): the line is the mean.
  double slope() const {
    const double d = n * sxx - sx * sx;
    return d > 1e-12 * n * sxx ? (n * sxy - sx * sy) / d : 0.0;
  }
  double intercept() const { return (sy - slope() * sx) / n; }
  double at(double x) const { return intercept() + slope() * x; }
};

// The rows of each DOF's sweep: that DOF away from nominal or all standing, the others standing.
std::vector<std::vector<Eigen::Index>> sweep_rows(const Trace& trace,
                                                  const std::vector<std::size_t>& dof_cols,
                                                  double standing_fraction) {
  const auto k = static_cast<Eigen::Index>(trace.samples());
  const std::size_t m = dof_cols.size();
  std::vector<double> extent(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    const auto c = static_cast<Eigen::Index>(dof_cols[j]);
    extent[j] = (trace.r.col(c).array() - trace.nominal_r[c]).abs().maxCoeff();
  }
  std::vector<std::vector<Eigen::Index>> rows(m);
  for (Eigen::Index row = 0; row < k; ++row) {
    std::size_t moving = 0;
    std::size_t which = m;
    for (std::size_t j = 0; j < m && moving < 2; ++j) {
      const auto c = static_cast<Eigen::Index>(dof_cols[j]);
      if (std::abs(trace.r(row, c) - trace.nominal_r[c]) > standing_fraction * extent[j]) {
        ++moving;
        which = j;
      }
    }
    if (moving == 0) {
      for (auto& r : rows) {
        r.push_back(row);
      }
    } else if (moving == 1) {
      rows[which].push_back(row);
    }
  }
  return rows;
}

// One signal on one sweep: the bins, the central fit, the outward growth.
LinearRange judge(const Eigen::Ref<const Eigen::VectorXd>& x_all,
                  const Eigen::Ref<const Eigen::VectorXd>& y_all,
                  const std::vector<Eigen::Index>& rows, const LinearRangeOptions& o,
                  LinearRange range) {
  std::vector<double> xs;
  std::vector<double> ys;
  xs.reserve(rows.size());
  ys.reserve(rows.size());
  for (const Eigen::Index row : rows) {
    if (std::isfinite(y_all[row])) {
      xs.push_back(x_all[row]);
      ys.push_back(y_all[row]);
    }
  }
  range.samples = xs.size();
  if (xs.empty()) {
    return range;
  }
  const auto [lo_it, hi_it] = std::minmax_element(xs.begin(), xs.end());
  range.sweep_low = std::min(*lo_it, 0.0);
  range.sweep_high = std::max(*hi_it, 0.0);
  range.low = range.sweep_low;
  range.high = range.sweep_high;
  const double span = range.sweep_high - range.sweep_low;
  // The paper's sweep goes both ways from nominal. One that reaches only one side, or much less
  // far on one (a trace cut short mid-sweep), is not judged: its start is all backlash take-up.
  const double shorter = std::min(-range.sweep_low, range.sweep_high);
  const double longer = std::max(-range.sweep_low, range.sweep_high);
  if (xs.size() < o.min_samples || !(shorter >= 0.25 * longer) || !(span > 0.0)) {
    return range;
  }

  // Bins over the sweep; per bin the sums and the extent of its x.
  const std::size_t nb = o.bins;
  const double width = span / static_cast<double>(nb);
  const auto bin_of = [&](double x) {
    const auto b = static_cast<std::size_t>(std::floor((x - range.sweep_low) / width));
    return std::min(b, nb - 1);
  };
  std::vector<LineSums> bins(nb);
  std::vector<double> bin_lo(nb, std::numeric_limits<double>::infinity());
  std::vector<double> bin_hi(nb, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const std::size_t b = bin_of(xs[i]);
    bins[b].add(xs[i], ys[i]);
    bin_lo[b] = std::min(bin_lo[b], xs[i]);
    bin_hi[b] = std::max(bin_hi[b], xs[i]);
  }

  // The central fit, and its residual rms (noise and hysteresis) as the scale of the test.
  const std::size_t b0 = bin_of(0.0);
  const auto half = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(o.central_fraction * static_cast<double>(nb) / 2)));
  std::size_t lo = b0 > half ? b0 - half : 0;
  std::size_t hi = std::min(nb - 1, b0 + half);
  LineSums fit;
  for (std::size_t b = lo; b <= hi; ++b) {
    fit.add(bins[b]);
  }
  if (fit.n < 3.0) {
    return range;
  }
  double ss = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const std::size_t b = bin_of(xs[i]);
    if (b >= lo && b <= hi) {
      const double e = ys[i] - fit.at(xs[i]);
      ss += e * e;
    }
  }
  range.residual_rms = std::sqrt(ss / std::max(1.0, fit.n - 2.0));
  // A noise-free trace still rounds: a floor relative to the signal's own size and span.
  const double scale = std::max(range.residual_rms,
                                1e-9 * (std::abs(fit.intercept()) + std::abs(fit.slope()) * span));
  const double limit = o.tolerance * scale;
  const auto passes = [&](std::size_t b) {
    const LineSums& s = bins[b];
    return std::abs(s.sy / s.n - fit.at(s.sx / s.n)) <= limit;
  };
  // The next non-empty bin beyond `from` in direction `step` (±1), or nb when there is none.
  const auto next = [&](std::size_t from, int step) {
    std::size_t b = from;
    while (true) {
      if ((step < 0 && b == 0) || (step > 0 && b + 1 >= nb)) {
        return nb;
      }
      b = step < 0 ? b - 1 : b + 1;
      if (bins[b].n > 0.0) {
        return b;
      }
    }
  };
  // Grow both sides by turns, so that each refit has the other side's bins too.
  bool low_open = true;
  bool high_open = true;
  while (low_open || high_open) {
    for (const int step : {-1, 1}) {
      bool& open = step < 0 ? low_open : high_open;
      std::size_t& edge = step < 0 ? lo : hi;
      if (!open) {
        continue;
      }
      const std::size_t b = next(edge, step);
      if (b == nb) {
        open = false;
        continue;
      }
      if (passes(b)) {
        fit.add(bins[b]);
        edge = b;
        continue;
      }
      const std::size_t after = next(b, step);
      if (after != nb && passes(after)) {  // one outlying bin
        fit.add(bins[b]);
        fit.add(bins[after]);
        edge = after;
        continue;
      }
      if (after == nb && b == (step < 0 ? 0 : nb - 1)) {
        // The outermost bin alone: where the motion reverses, backlash and delay bias it.
        fit.add(bins[b]);
        edge = b;
        open = false;
        continue;
      }
      open = false;
      (step < 0 ? range.low_cut : range.high_cut) = true;
    }
  }
  range.determined = true;
  if (range.low_cut) {
    range.low = std::min(bin_lo[lo], 0.0);
  }
  if (range.high_cut) {
    range.high = std::max(bin_hi[hi], 0.0);
  }
  range.slope = fit.slope();
  range.signal_low = fit.at(range.low);
  range.signal_high = fit.at(range.high);
  return range;
}

std::string signed_fixed(double v, int decimals) {
  const std::string text = format_fixed(v, decimals);
  return v > 0.0 && text.find_first_not_of("0.") != std::string::npos ? "+" + text : text;
}

}  // namespace

std::vector<LinearRange> detect_linear_ranges(const Trace& trace, const LinearRangeOptions& options,
                                              const std::vector<std::size_t>& dof_columns,
                                              const std::vector<std::size_t>& signal_columns) {
  check(options);
  const auto dofs = all_or(dof_columns, trace.dofs.size(), "DOF");
  const auto sigs = all_or(signal_columns, trace.signals.size(), "signal");
  std::vector<LinearRange> out;
  out.reserve(dofs.size() * sigs.size());
  const std::vector<std::vector<Eigen::Index>> rows =
      trace.samples() == 0 ? std::vector<std::vector<Eigen::Index>>(dofs.size())
                           : sweep_rows(trace, dofs, options.standing_fraction);
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    const auto dc = static_cast<Eigen::Index>(dofs[j]);
    const Eigen::VectorXd x = trace.r.col(dc).array() - trace.nominal_r[dc];
    for (const std::size_t sc : sigs) {
      LinearRange r;
      r.signal = trace.signals[sc];
      r.dof = trace.dofs[dofs[j]];
      r = judge(x, trace.s.col(static_cast<Eigen::Index>(sc)), rows[j], options, r);
      if (!r.determined) {
        // Not judged: the whole extent is usable, and its values are not known to be linear.
        r.signal_low = r.signal_high = trace.nominal_s[static_cast<Eigen::Index>(sc)];
      }
      out.push_back(r);
    }
  }
  return out;
}

std::vector<SignalLinearRange> signal_linear_ranges(const std::vector<LinearRange>& ranges) {
  std::vector<SignalLinearRange> out;
  for (const LinearRange& r : ranges) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const SignalLinearRange& s) { return s.signal == r.signal; });
    if (it == out.end()) {
      SignalLinearRange s;
      s.signal = r.signal;
      s.min = std::numeric_limits<double>::infinity();
      s.max = -std::numeric_limits<double>::infinity();
      out.push_back(s);
      it = out.end() - 1;
    }
    if (!r.determined) {
      continue;
    }
    // The ends in signal values: with a negative slope the DOF's low end is the high value.
    const bool rising = r.signal_high >= r.signal_low;
    const double v_min = rising ? r.signal_low : r.signal_high;
    const double v_max = rising ? r.signal_high : r.signal_low;
    const bool cut_min = rising ? r.low_cut : r.high_cut;
    const bool cut_max = rising ? r.high_cut : r.low_cut;
    if (v_min < it->min) {
      it->min = v_min;
      it->min_cut = cut_min;
    }
    if (v_max > it->max) {
      it->max = v_max;
      it->max_cut = cut_max;
    }
  }
  // A signal no DOF judged has no interval: unbounded, so no check will flag it.
  for (SignalLinearRange& s : out) {
    if (s.min > s.max) {
      s.min = -std::numeric_limits<double>::infinity();
      s.max = std::numeric_limits<double>::infinity();
    }
  }
  return out;
}

bool inside_linear_ranges(const std::vector<LinearRange>& ranges, const std::vector<Dof>& dofs,
                          const Eigen::Ref<const Eigen::VectorXd>& offsets) {
  for (const LinearRange& r : ranges) {
    const auto it = std::find(dofs.begin(), dofs.end(), r.dof);
    if (it == dofs.end()) {
      continue;
    }
    const double x = offsets[it - dofs.begin()];
    if ((r.low_cut && x < r.low) || (r.high_cut && x > r.high)) {
      return false;
    }
  }
  return true;
}

std::size_t remove_nonlinear_rows(const Trace& trace, const std::vector<std::size_t>& dof_columns,
                                  const std::vector<LinearRange>& ranges,
                                  std::vector<Eigen::Index>& rows) {
  if (std::none_of(ranges.begin(), ranges.end(), [](const LinearRange& r) { return r.cut(); })) {
    return 0;
  }
  std::vector<Dof> dofs;
  Eigen::VectorXd nominal(static_cast<Eigen::Index>(dof_columns.size()));
  for (std::size_t j = 0; j < dof_columns.size(); ++j) {
    dofs.push_back(trace.dofs[dof_columns[j]]);
    nominal[static_cast<Eigen::Index>(j)] =
        trace.nominal_r[static_cast<Eigen::Index>(dof_columns[j])];
  }
  Eigen::VectorXd offsets(nominal.size());
  const std::size_t before = rows.size();
  std::erase_if(rows, [&](Eigen::Index row) {
    for (std::size_t j = 0; j < dof_columns.size(); ++j) {
      offsets[static_cast<Eigen::Index>(j)] =
          trace.r(row, static_cast<Eigen::Index>(dof_columns[j])) -
          nominal[static_cast<Eigen::Index>(j)];
    }
    return !inside_linear_ranges(ranges, dofs, offsets);
  });
  return before - rows.size();
}

std::string nonlinear_rows_warning(const std::vector<LinearRange>& ranges, std::size_t removed,
                                   std::size_t total) {
  if (removed == 0) {
    return "";
  }
  std::string which;
  for (const LinearRange& r : ranges) {
    const int decimals = is_rotational(r.dof) ? 4 : 3;
    const std::string on = r.signal + " on " + std::string(dof_name(r.dof));
    if (r.low_cut) {
      which += (which.empty() ? "" : ", ") + on + " below " + signed_fixed(r.low, decimals);
    }
    if (r.high_cut) {
      which += (which.empty() ? "" : ", ") + on + " above " + signed_fixed(r.high, decimals);
    }
  }
  return std::to_string(removed) + " of " + std::to_string(total) +
         " samples left out beyond a signal's linear range (" + which + ")";
}

std::string format_linear_ranges(const std::vector<LinearRange>& ranges) {
  if (ranges.empty()) {
    return "";
  }
  std::vector<Dof> dofs;
  std::string out =
      "\nLinear range per signal (DOF offsets from nominal; * = a non-linearity ends it; full = "
      "the whole sweep)\n  sweeps:";
  for (const LinearRange& r : ranges) {
    if (std::find(dofs.begin(), dofs.end(), r.dof) == dofs.end()) {
      dofs.push_back(r.dof);
      const int decimals = is_rotational(r.dof) ? 4 : 3;
      out += " " + std::string(dof_name(r.dof)) + " " + signed_fixed(r.sweep_low, decimals) + ".." +
             signed_fixed(r.sweep_high, decimals);
    }
  }
  out += "\n";
  for (const SignalLinearRange& s : signal_linear_ranges(ranges)) {
    out += "  " + s.signal + ":";
    for (const LinearRange& r : ranges) {
      if (r.signal != s.signal) {
        continue;
      }
      const int decimals = is_rotational(r.dof) ? 4 : 3;
      out += "  " + std::string(dof_name(r.dof)) + " ";
      if (!r.determined) {
        out += "not judged (" + std::to_string(r.samples) + " samples)";
      } else if (!r.cut()) {
        out += "full";
      } else {
        out += signed_fixed(r.low, decimals) + (r.low_cut ? "*" : "") + ".." +
               signed_fixed(r.high, decimals) + (r.high_cut ? "*" : "");
      }
    }
    if (std::isfinite(s.min)) {
      out += "   values " + format_fixed(s.min, 4) + (s.min_cut ? "*" : "") + ".." +
             format_fixed(s.max, 4) + (s.max_cut ? "*" : "");
    }
    out += "\n";
  }
  return out;
}

}  // namespace mpos
