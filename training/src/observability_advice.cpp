#include "mpos/training/observability_advice.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpos/training/added_signal.hpp"
#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

// Below this response in units of the scatter a signal does not see a motion (as
// observability.cpp has it).
constexpr double kVisibleSnr = 3.0;
// Two missing directions this parallel (|cos|) are one.
constexpr double kSameDirection = 0.95;
// A reference signal's surface serves a rotation's beam when the beam, turned square to the
// rotation axis, is within this angle of it.
constexpr double kMaxBeamTurn = 0.866;  // cos 30°
// Beams within this angle of a tool axis are given as that axis.
constexpr double kSnapToAxis = 0.966;  // cos 15°
// An existing sensor this far off the rotation axis (mm) shows on which side its surface is.
constexpr double kKnownSide = 0.5;

// The forward fit in the advisor's units: row j, column i = signal i's response over half of
// DOF j's range in units of its scatter.
struct WhitenedFit {
  Eigen::MatrixXd sensitivity;  // m x n, ∂s_i/∂r_j
  Eigen::VectorXd scatter;      // n
  Eigen::VectorXd half_range;   // m
  Eigen::MatrixXd whitened;     // m x n
};

WhitenedFit whitened_fit(const Solution& solution) {
  const auto m = static_cast<Eigen::Index>(solution.dofs.size());
  const auto n = static_cast<Eigen::Index>(solution.signal_figures.size());
  if (n == 0 || solution.dof_figures.size() != solution.dofs.size()) {
    throw std::invalid_argument("observability advice: the solution has no per-signal figures");
  }
  WhitenedFit f;
  f.sensitivity.resize(m, n);
  f.scatter.resize(n);
  f.half_range.resize(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    const SignalFigures& s = solution.signal_figures[static_cast<std::size_t>(i)];
    if (s.sensitivity.size() != m) {
      throw std::invalid_argument("observability advice: signal " + s.name +
                                  " has no sensitivity per DOF");
    }
    f.sensitivity.col(i) = s.sensitivity;
    f.scatter[i] = std::max({s.fit_residual_rms, s.noise_rms, 1e-12});
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    const double range = solution.dof_figures[static_cast<std::size_t>(j)].range;
    f.half_range[j] = range > 0.0 ? range / 2.0 : 1.0;
  }
  f.whitened = f.half_range.asDiagonal() * f.sensitivity * f.scatter.cwiseInverse().asDiagonal();
  return f;
}

Eigen::Index index_of(const std::vector<Dof>& dofs, Dof d) {
  const auto it = std::find(dofs.begin(), dofs.end(), d);
  return it == dofs.end() ? -1 : static_cast<Eigen::Index>(it - dofs.begin());
}

std::string axis_text(const Eigen::Vector3d& v) {
  static constexpr const char* kAxes[] = {"X", "Y", "Z"};
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (std::abs(v[k]) >= 1.0 - 1e-9) {
    return std::string(v[k] < 0.0 ? "−" : "+") + kAxes[k];
  }
  return "(" + format_fixed(v.x(), 2) + ", " + format_fixed(v.y(), 2) + ", " +
         format_fixed(v.z(), 2) + ")";
}

// A unit vector within 15° of a tool axis as that axis.
Eigen::Vector3d snapped(const Eigen::Vector3d& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (std::abs(v[k]) >= kSnapToAxis) {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[k] = v[k] < 0.0 ? -1.0 : 1.0;
    return axis;
  }
  return v;
}

// Signal i's response to a translation, as a vector in the tool frame (0 for a DOF not solved):
// for a surface it sees, that surface's normal scaled by 1/cos of its beam's angle to it.
Eigen::Vector3d translation_response(const WhitenedFit& fit, const std::vector<Dof>& dofs,
                                     Eigen::Index i) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Dof d : {Dof::X, Dof::Y, Dof::Z}) {
    const Eigen::Index j = index_of(dofs, d);
    if (j >= 0) {
      t[static_cast<Eigen::Index>(d)] = fit.sensitivity(j, i);
    }
  }
  return t;
}

struct Candidate {
  Eigen::Vector3d beam;
  Eigen::Vector3d offset_axis;  // unit, square to the beam and the rotation axis (rotations)
  double known_side = 0.0;      // the reference sensor's own offset along offset_axis, mm
  double reference_snr = 0.0;   // how clearly the reference sees its surface
  std::string reference;
};

// Beams that see a rotation about `axis`: square to it, towards a surface an existing signal
// sees (one it responds to a translation of); best first.
std::vector<Candidate> rotation_candidates(const WhitenedFit& fit, const Solution& solution,
                                           Eigen::Index target, const Eigen::Vector3d& axis) {
  std::vector<Candidate> out;
  for (Eigen::Index i = 0; i < fit.sensitivity.cols(); ++i) {
    const Eigen::Vector3d t = translation_response(fit, solution.dofs, i);
    if (t.norm() / fit.scatter[i] < kVisibleSnr) {
      continue;
    }
    // The reading grows as the tool backs away from the surface: the beam points against t.
    const Eigen::Vector3d beam = -t.normalized();
    const Eigen::Vector3d square = beam - beam.dot(axis) * axis;
    if (square.norm() < kMaxBeamTurn) {
      continue;
    }
    Candidate c;
    c.beam = snapped(square.normalized());
    c.offset_axis = c.beam.cross(axis).normalized();
    // Its own response to the rotation, −(p × d)·axis per rad = −p·(d × axis), gives its
    // offset along the same direction.
    c.known_side = -fit.sensitivity(target, i) * 180.0 / std::numbers::pi;
    c.reference_snr = t.norm() / fit.scatter[i];
    c.reference = solution.signal_figures[static_cast<std::size_t>(i)].name;
    const auto same = std::find_if(out.begin(), out.end(), [&](const Candidate& o) {
      return o.beam.dot(c.beam) > kSnapToAxis;
    });
    if (same == out.end()) {
      out.push_back(c);
    } else if (std::abs(c.known_side) > std::abs(same->known_side)) {
      *same = c;
    }
  }
  // Where an existing sensor already stands off the axis its surface is known to extend.
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    if (std::abs(a.known_side) != std::abs(b.known_side)) {
      return std::abs(a.known_side) > std::abs(b.known_side);
    }
    return a.reference_snr > b.reference_snr;
  });
  if (out.empty()) {
    // No surface known: the tool axes square to the rotation axis.
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = -Eigen::Vector3d::Unit(k);
      if (std::abs(e.dot(axis)) < 1e-9) {
        Candidate c;
        c.beam = e;
        c.offset_axis = e.cross(axis).normalized();
        out.push_back(c);
      }
    }
  }
  return out;
}

std::string unique_name(const Solution& solution, const std::string& wanted) {
  const auto taken = [&](const std::string& name) {
    return std::find(solution.signals.begin(), solution.signals.end(), name) !=
           solution.signals.end();
  };
  std::string name = wanted;
  for (int k = 2; taken(name); ++k) {
    name = wanted + "_" + std::to_string(k);
  }
  return name;
}

std::string per_unit(Dof d) { return is_rotational(d) ? "deg" : "mm"; }

SensorSuggestion suggestion_for(const PointSensor& sensor, const Solution& solution,
                                const Eigen::VectorXd& direction, std::string reference) {
  SensorSuggestion s;
  s.sensor = sensor;
  s.sensitivity = point_sensor_sensitivity(sensor, solution.dofs);
  s.response_snr = std::abs(s.sensitivity.dot(direction)) / sensor.noise_sigma;
  s.reference_signal = std::move(reference);
  return s;
}

std::vector<SensorSuggestion> suggestions_for(const WhitenedFit& fit, const Solution& solution,
                                              Eigen::Index target, const Eigen::VectorXd& scaled,
                                              const AdviceOptions& options) {
  const Dof dof = solution.dofs[static_cast<std::size_t>(target)];
  const std::string name(dof_name(dof));
  const Eigen::Vector3d axis = dof_axis(dof);
  // The missing direction over the half ranges, in DOF units: what a sensor's row is dotted with.
  const Eigen::VectorXd direction = scaled.cwiseProduct(fit.half_range);
  PointSensor sensor;
  sensor.name = unique_name(solution, options.sensor_name);
  sensor.noise_sigma = options.noise_sigma;
  const std::string rate = " per " + per_unit(dof);
  std::vector<SensorSuggestion> out;

  if (!is_rotational(dof)) {
    sensor.direction = -axis;
    std::string reference;
    for (Eigen::Index i = 0; i < fit.sensitivity.cols(); ++i) {
      const Eigen::Vector3d t = translation_response(fit, solution.dofs, i);
      if (t.norm() > 0.0 && t.normalized().dot(axis) > kSnapToAxis) {
        reference = solution.signal_figures[static_cast<std::size_t>(i)].name;
      }
    }
    SensorSuggestion s = suggestion_for(sensor, solution, direction, reference);
    s.text = "a distance sensor with its beam along " + axis_text(-axis) +
             ", square to a surface facing " + axis_text(axis) +
             (reference.empty() ? "" : " (as " + reference + "'s, or less noisy than it)") +
             ", would see " + name + ": " + format_significant(s.sensitivity[target], 3) + " mm" +
             rate + "; where it sits on the tool does not matter for " + name;
    out.push_back(std::move(s));
    return out;
  }

  const double offset = options.offset_mm;
  for (const Candidate& c : rotation_candidates(fit, solution, target, axis)) {
    sensor.direction = c.beam;
    const double side = c.known_side < -kKnownSide ? -1.0 : 1.0;
    sensor.origin = side * offset * c.offset_axis;
    SensorSuggestion s = suggestion_for(sensor, solution, direction, c.reference);
    // A direction that mixes DOFs may be seen better from the other side.
    PointSensor mirrored = sensor;
    mirrored.origin = -sensor.origin;
    SensorSuggestion m = suggestion_for(mirrored, solution, direction, c.reference);
    const bool use_mirror = m.response_snr > 1.1 * s.response_snr;
    if (use_mirror) {
      std::swap(s, m);
    }
    if (s.response_snr < kVisibleSnr) {
      continue;
    }
    const std::string towards =
        c.reference.empty() ? "" : " (as " + c.reference + "'s: towards the surface it sees)";
    const std::string why = std::abs(c.known_side) >= kKnownSide && !use_mirror
                                ? " (" + c.reference + " stands " +
                                      format_fixed(std::abs(c.known_side), 1) + " mm that way)"
                                : "";
    s.text = "a distance sensor with its beam along " + axis_text(s.sensor.direction) + towards +
             " at " + format_number(offset) + " mm along " +
             axis_text(s.sensor.origin.normalized()) + " from the TCP" + why + " would see " +
             name + ": " + format_significant(s.sensitivity[target], 3) + " mm" + rate +
             " (a rotation about " + axis_text(axis).substr(1) +
             " moves that point along the beam); where it sits along the beam does not matter "
             "(choose it for the sensor's measuring range); at " +
             axis_text(-s.sensor.origin.normalized()) + " it sees " + name +
             " as well, with the opposite sign";
    out.push_back(std::move(s));
  }
  return out;
}

std::string diagnosis_of(const WhitenedFit& fit, const Solution& solution, Eigen::Index target,
                         const Eigen::VectorXd& direction, double response_snr) {
  const Dof dof = solution.dofs[static_cast<std::size_t>(target)];
  const std::string name(dof_name(dof));
  const std::string over =
      "over ±" + format_significant(fit.half_range[target], 3) + " " + std::string(dof_unit(dof));
  Eigen::Index best = 0;
  const double raw = fit.whitened.row(target).cwiseAbs().maxCoeff(&best);
  const std::string signal = solution.signal_figures[static_cast<std::size_t>(best)].name;
  if (raw < kVisibleSnr) {
    return "no signal changes with " + name + ": " + over + " the largest change is " +
           format_significant(std::abs(fit.sensitivity(target, best)) * fit.half_range[target], 2) +
           " mm (" + signal + ") against its scatter of " +
           format_significant(fit.scatter[best], 2) + " mm";
  }
  // The signals see the DOF, but as they see a motion of others with it: name those, each by
  // its part of the direction over the ranges (a twentieth of the DOF's own part or more).
  std::string with;
  for (Eigen::Index k = 0; k < direction.size(); ++k) {
    const double part = std::abs(direction[k] / fit.half_range[k]) * fit.half_range[target];
    if (k != target && part >= 0.05) {
      const Dof other = solution.dofs[static_cast<std::size_t>(k)];
      with += (with.empty() ? "" : " and ") + format_significant(direction[k], 3) + " " +
              std::string(dof_unit(other)) + " of " + std::string(dof_name(other));
    }
  }
  return "the signals respond to " + name + " as they do to " +
         (with.empty() ? "the other DOFs" : with + " per " + std::string(dof_unit(dof))) + ": " +
         signal + " changes by " + format_significant(raw, 2) + " times its scatter " + over +
         ", but along that combination the signals change by only " +
         format_significant(response_snr, 2) + " times their scatter, so " + name +
         " cannot be told apart";
}

}  // namespace

std::vector<ObservabilityAdvice> advise_observability(const Solution& solution,
                                                      const AdviceOptions& options) {
  if (!(options.offset_mm > 0.0) || !std::isfinite(options.offset_mm)) {
    throw std::invalid_argument("observability advice: the sensor offset must be > 0 mm");
  }
  if (!(options.noise_sigma > 0.0) || !std::isfinite(options.noise_sigma)) {
    throw std::invalid_argument("observability advice: the sensor noise sigma must be > 0 mm");
  }
  std::vector<ObservabilityAdvice> out;
  if (solution.all_observable()) {
    return out;
  }
  const WhitenedFit fit = whitened_fit(solution);
  const auto m = fit.whitened.rows();
  const Eigen::MatrixXd information = fit.whitened * fit.whitened.transpose();
  // A tiny ridge keeps a DOF no signal sees at all invertible; its direction is then that DOF.
  const double ridge = 1e-9 * std::max(information.trace() / static_cast<double>(m), 1e-12);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(information + ridge * Eigen::MatrixXd::Identity(m, m));
  std::vector<Eigen::VectorXd> seen_directions;
  for (Eigen::Index j = 0; j < m; ++j) {
    const DofFigures& figures = solution.dof_figures[static_cast<std::size_t>(j)];
    if (!figures.poorly_observable) {
      continue;
    }
    Eigen::VectorXd scaled = ldlt.solve(Eigen::VectorXd::Unit(m, j));
    scaled.normalize();
    const bool repeated = std::any_of(
        seen_directions.begin(), seen_directions.end(),
        [&](const Eigen::VectorXd& d) { return std::abs(d.dot(scaled)) > kSameDirection; });
    if (repeated) {
      continue;
    }
    seen_directions.push_back(scaled);
    Eigen::Index main = 0;
    scaled.cwiseAbs().maxCoeff(&main);
    ObservabilityAdvice a;
    a.dof = solution.dofs[static_cast<std::size_t>(main)];
    a.r2 = solution.r2[main];
    a.response_snr = std::sqrt(std::max(scaled.dot(information * scaled), 0.0));
    a.direction = scaled.cwiseProduct(fit.half_range) / (scaled[main] * fit.half_range[main]);
    a.diagnosis = diagnosis_of(fit, solution, main, a.direction, a.response_snr);
    a.suggestions = suggestions_for(fit, solution, main, scaled, options);
    out.push_back(std::move(a));
  }
  return out;
}

std::string format_advice(const std::vector<ObservabilityAdvice>& advice,
                          const std::vector<Dof>& dofs) {
  std::string out;
  for (const ObservabilityAdvice& a : advice) {
    out += std::string(dof_name(a.dof)) + " (R² " + format_fixed(a.r2, 5) + "): " + a.diagnosis +
           ".\n";
    if (a.suggestions.empty()) {
      out += "  No single distance sensor on the tool found that sees it.\n";
    }
    for (std::size_t k = 0; k < a.suggestions.size(); ++k) {
      const SensorSuggestion& s = a.suggestions[k];
      out += std::string(k == 0 ? "  Fix: " : "  Or:  ") + s.text + ".\n";
      out += "        try: --sensor " + format_point_sensor(s.sensor) + "   (row";
      for (std::size_t j = 0; j < dofs.size(); ++j) {
        out += " " + std::string(dof_name(dofs[j])) + " " +
               format_significant(s.sensitivity[static_cast<Eigen::Index>(j)], 3);
      }
      out += ")\n";
    }
  }
  return out;
}

Solution solve_with_sensor(const Trace& trace, const Solution& before, const PointSensor& sensor,
                           const SolveOptions& options, double nominal_mm, std::uint64_t seed) {
  AddedSignalEstimate estimate;
  estimate.name = sensor.name;
  estimate.dofs = before.dofs;
  estimate.nominal = nominal_mm;
  estimate.sensitivity = point_sensor_sensitivity(sensor, before.dofs);
  estimate.noise_rms = sensor.noise_sigma;
  const TraceAlignment* alignment =
      before.alignment && before.alignment->applied ? &*before.alignment : nullptr;
  const Trace with = with_predicted_signal(trace, estimate, seed, alignment);
  SolveOptions o = options;
  if (!o.signal_columns.empty()) {
    o.signal_columns.push_back(trace.signals.size());
  }
  if (before.alignment) {
    o.alignment = before.alignment;
  }
  return solve(with, o);
}

}  // namespace mpos
