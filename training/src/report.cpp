#include "mpos/training/report.hpp"

#include <algorithm>

#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

std::string pad_left(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : std::string(width - text.size(), ' ') + text;
}

std::string pad_right(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    out += (out.empty() ? "" : ", ") + s;
  }
  return out;
}

// Delay and backlash (paper 4.2, Fig. 3), applied or not and why.
std::string alignment_line(const Solution& s) {
  if (!s.alignment) {
    return "alignment: off (the rows as recorded)";
  }
  const TraceAlignment& a = *s.alignment;
  std::string out = "alignment: sensor delay " + format_fixed(a.delay_s * 1e3, 2) + " ms (" +
                    format_fixed(a.delay_cycles, 2) + " cycles), backlash";
  for (std::size_t j = 0; j < a.dofs.size(); ++j) {
    out += std::string(j == 0 ? " " : ", ") + std::string(dof_name(a.dofs[j])) + " " +
           format_fixed(a.backlash[static_cast<Eigen::Index>(j)], 4) +
           (is_rotational(a.dofs[j]) ? " deg" : " mm");
  }
  return out + (a.applied ? "; applied" : "; not applied: " + a.reason);
}

}  // namespace

std::string format_report(const Solution& s, const std::string& source) {
  constexpr std::size_t kCol = 11;
  std::size_t name_width = 6;
  for (const std::string& name : s.signals) {
    name_width = std::max(name_width, name.size() + 2);
  }
  std::vector<std::string> dof_list;
  for (Dof d : s.dofs) {
    dof_list.emplace_back(dof_name(d));
  }

  std::string out = "mpos solve: " + source + "\n";
  out += "  samples: " + std::to_string(s.samples_used) + " used, " +
         std::to_string(s.samples_excluded) + " excluded (invalid signal values)" +
         (s.samples_nonlinear > 0
              ? ", " + std::to_string(s.samples_nonlinear) + " beyond a linear range"
              : std::string()) +
         "\n";
  out += "  DOFs: " + join(dof_list) + "    signals: " + join(s.signals) + "\n";
  out += "  " + alignment_line(s) + "\n\n";

  out += "Jacobian J (row i: signal i, column j: DOF j; dr = J^T * ds), paper eq. (10)\n";
  out += std::string(name_width + 2, ' ');
  for (Dof d : s.dofs) {
    out += pad_left(std::string(dof_name(d)), kCol);
  }
  out += "\n";
  for (Eigen::Index i = 0; i < s.jacobian.rows(); ++i) {
    out += "  " + pad_right(s.signals[static_cast<std::size_t>(i)], name_width);
    for (Eigen::Index j = 0; j < s.jacobian.cols(); ++j) {
      out += pad_left(format_fixed(s.jacobian(i, j), 4), kCol);
    }
    out += "\n";
  }

  out += "\nCoefficient of determination per DOF and in total, paper eqs. (13)-(14)\n  R^2 = ";
  std::string under = "        ";
  for (Eigen::Index j = 0; j < s.r2.size(); ++j) {
    const std::string value = format_fixed(s.r2[j], 5);
    out += (j == 0 ? "" : " * ") + value;
    under += pad_right(dof_list[static_cast<std::size_t>(j)], value.size() + 3);
  }
  out += " = " + format_fixed(s.r2_total, 5) + "\n" + under + "\n";

  out += "\nSignals" + std::string(name_width > 5 ? name_width - 5 : 1, ' ') +
         pad_left("range", kCol) + pad_left("noise rms", kCol) + pad_left("fit rms", kCol);
  for (Dof d : s.dofs) {
    out += pad_left("ds/d" + std::string(dof_name(d)), kCol);
  }
  out += pad_left("invalid", kCol) + "\n";
  for (const SignalFigures& f : s.signal_figures) {
    out += "  " + pad_right(f.name, name_width) + pad_left(format_fixed(f.range, 4), kCol) +
           pad_left(format_fixed(f.noise_rms, 4), kCol) +
           pad_left(format_fixed(f.fit_residual_rms, 4), kCol);
    for (Eigen::Index j = 0; j < f.sensitivity.size(); ++j) {
      out += pad_left(format_fixed(f.sensitivity[j], 4), kCol);
    }
    out += pad_left(std::to_string(f.invalid_samples), kCol) + "\n";
  }

  out += format_linear_ranges(s.linear_ranges);

  out += "\nSVD of dS: singular values";
  for (Eigen::Index i = 0; i < s.singular_values.size(); ++i) {
    out += (i == 0 ? " " : ", ") + format_significant(s.singular_values[i], 5);
  }
  out += "; condition number " + format_significant(s.condition_number, 4) + "; rank " +
         std::to_string(s.rank) + " of " + std::to_string(s.signals.size()) + "\n";

  if (!s.warnings.empty()) {
    out += "\nWarnings:\n";
    for (const std::string& w : s.warnings) {
      out += "  - " + w + "\n";
    }
  }
  return out;
}

}  // namespace mpos
