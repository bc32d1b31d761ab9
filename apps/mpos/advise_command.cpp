#include "advise_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "exit_codes.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/number_text.hpp"
#include "mpos/training/observability_advice.hpp"
#include "mpos/training/point_sensor.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"
#include "name_lists.hpp"

namespace mpos::cli {

namespace {

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const double x : v) {
    a.push_back(x);
  }
  return a;
}

nlohmann::json per_dof_json(const std::vector<Dof>& dofs, const Eigen::VectorXd& v) {
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    o[std::string(dof_name(dofs[j]))] = v[static_cast<Eigen::Index>(j)];
  }
  return o;
}

nlohmann::json sensor_json(const PointSensor& s) {
  return {{"name", s.name},
          {"origin", vector_json(s.origin)},
          {"direction", vector_json(s.direction)},
          {"noise_sigma", s.noise_sigma},
          {"spec", format_point_sensor(s)}};
}

nlohmann::json advice_json(const std::vector<ObservabilityAdvice>& advice,
                           const std::vector<Dof>& dofs) {
  nlohmann::json out = nlohmann::json::array();
  for (const ObservabilityAdvice& a : advice) {
    nlohmann::json suggestions = nlohmann::json::array();
    for (const SensorSuggestion& s : a.suggestions) {
      suggestions.push_back({{"sensor", sensor_json(s.sensor)},
                             {"sensitivity", per_dof_json(dofs, s.sensitivity)},
                             {"reference_signal", s.reference_signal},
                             {"response_snr", s.response_snr},
                             {"text", s.text}});
    }
    out.push_back({{"dof", std::string(dof_name(a.dof))},
                   {"r2", a.r2},
                   {"direction", per_dof_json(dofs, a.direction)},
                   {"response_snr", a.response_snr},
                   {"diagnosis", a.diagnosis},
                   {"suggestions", suggestions}});
  }
  return out;
}

std::string r2_table(const Solution& before, const Solution& after, const std::string& name) {
  std::string out = "  DOF   R² now    R² with " + name + "\n";
  for (std::size_t j = 0; j < before.dofs.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    out += "  " + std::string(dof_name(before.dofs[j])) + "     " + format_fixed(before.r2[i], 5) +
           "   " + format_fixed(after.r2[i], 5) +
           (after.dof_figures[j].poorly_observable ? "   (still poorly observable)" : "") + "\n";
  }
  out += "  total " + format_fixed(before.r2_total, 5) + "   " + format_fixed(after.r2_total, 5) +
         "\n";
  return out;
}

}  // namespace

CLI::App* add_advise_command(CLI::App& app, AdviseArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "advise",
      "For a training trace's poorly observable DOFs: what the signals do not see and a "
      "distance sensor on the tool that would see it; with --sensor, each DOF's R^2 as a "
      "training with that sensor added would give.");
  cmd->footer(
      "Exit codes: 0 advised (also: nothing to advise); 2 bad input (malformed trace or sensor, "
      "unknown DOF, a sensor named like a signal of the trace); 3 the trace gives no usable "
      "solution.\n"
      "Sensors: NAME:X,Y,Z:DX,DY,DZ[:SIGMA] - origin and beam direction in the tool frame at the "
      "TCP (mm; axes as the base frame at the nominal pose), noise sigma in mm (default 0.006). "
      "The prediction takes the surface square to the beam.");
  cmd->add_option("--trace", args.trace, "Training trace file (mpos-trace v1)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--dof", args.dof, "Only these DOFs of the trace, e.g. X,Y,Z,B (default: all)");
  cmd->add_option("--sensor", args.sensors,
                  "A proposed sensor NAME:X,Y,Z:DX,DY,DZ[:SIGMA]: predict each DOF's R^2 with "
                  "it (repeatable; each on its own)");
  cmd->add_flag("--json", args.json, "Print the advice and predictions as JSON");
  cmd->add_option("--min-r2", args.min_r2,
                  "A DOF whose R^2 is below this is named poorly observable")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--offset-mm", args.offset_mm,
                  "How far off the rotation axis a suggested sensor sits, mm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  return cmd;
}

int run_advise(const AdviseArgs& args) {
  Trace trace;
  SolveOptions options;
  options.min_r2 = args.min_r2;
  std::vector<PointSensor> sensors;
  try {
    for (const std::string& spec : args.sensors) {
      sensors.push_back(parse_point_sensor(spec));
    }
    trace = read_trace(args.trace);
    for (const std::string& w : trace.warnings) {
      std::cerr << "mpos advise: warning: " << w << "\n";
    }
    if (!args.dof.empty()) {
      options.dof_columns = select_dofs(trace, args.dof);
    }
    for (const PointSensor& s : sensors) {
      if (std::find(trace.signals.begin(), trace.signals.end(), s.name) != trace.signals.end()) {
        throw std::invalid_argument("--sensor " + s.name + ": the trace " + args.trace +
                                    " already has a signal of that name; name it otherwise");
      }
    }
  } catch (const FileError& e) {
    std::cerr << "mpos advise: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mpos advise: " << e.what() << "\n";
    return kExitBadInput;
  }

  Solution before;
  std::vector<Solution> after;
  try {
    before = solve(trace, options);
    for (const PointSensor& s : sensors) {
      after.push_back(solve_with_sensor(trace, before, s, options));
    }
  } catch (const NoSolution& e) {
    std::cerr << "mpos advise: no usable solution from " << args.trace << ": " << e.what() << "\n";
    return kExitNoSolution;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mpos advise: " << args.trace << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  AdviceOptions advice_options;
  advice_options.offset_mm = args.offset_mm;
  const std::vector<ObservabilityAdvice> advice = advise_observability(before, advice_options);

  if (args.json) {
    nlohmann::json out = {{"trace", args.trace},
                          {"dof", nlohmann::json::array()},
                          {"r2", per_dof_json(before.dofs, before.r2)},
                          {"advice", advice_json(advice, before.dofs)},
                          {"predictions", nlohmann::json::array()}};
    for (const Dof d : before.dofs) {
      out["dof"].push_back(std::string(dof_name(d)));
    }
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      out["predictions"].push_back(
          {{"sensor", sensor_json(sensors[k])},
           {"sensitivity",
            per_dof_json(before.dofs, point_sensor_sensitivity(sensors[k], before.dofs))},
           {"r2", per_dof_json(before.dofs, after[k].r2)},
           {"r2_total", after[k].r2_total}});
    }
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "mpos advise: " << args.trace << "\n";
  if (advice.empty()) {
    std::cout << "Every DOF is observable (R² >= " << format_significant(args.min_r2, 3)
              << "): nothing to advise.\n";
  } else {
    std::cout << format_advice(advice, before.dofs);
  }
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    const Eigen::VectorXd g = point_sensor_sensitivity(sensors[k], before.dofs);
    std::cout << "\nPredicted with " << format_point_sensor(sensors[k]) << " (row";
    for (std::size_t j = 0; j < before.dofs.size(); ++j) {
      std::cout << " " << dof_name(before.dofs[j]) << " "
                << format_significant(g[static_cast<Eigen::Index>(j)], 3);
    }
    std::cout << "):\n" << r2_table(before, after[k], sensors[k].name);
  }
  return kExitOk;
}

}  // namespace mpos::cli
