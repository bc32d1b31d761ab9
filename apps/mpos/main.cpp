// mpos: the command line of the mpos positioning system.

#include <CLI/CLI.hpp>
#include <iostream>

#include "advise_command.hpp"
#include "daemon_commands.hpp"
#include "doctor_command.hpp"
#include "exit_codes.hpp"
#include "monitor_command.hpp"
#include "mpos/version.hpp"
#include "plot_command.hpp"
#include "record_command.hpp"
#include "robot_config_command.hpp"
#include "solve_command.hpp"
#include "tune_irqs_command.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"mpos: multi-sensor positioning for industrial robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mpos ") + mpos::kVersion);
  app.footer(mpos::cli::exit_codes_help());
  mpos::cli::SolveArgs solve_args;
  CLI::App* solve = mpos::cli::add_solve_command(app, solve_args);
  mpos::cli::DaemonArgs daemon_args;
  const std::vector<CLI::App*> daemon_commands = mpos::cli::add_daemon_commands(app, daemon_args);
  mpos::cli::MonitorArgs monitor_args;
  CLI::App* monitor = mpos::cli::add_monitor_command(app, monitor_args);
  mpos::cli::RecordArgs record_args;
  CLI::App* record = mpos::cli::add_record_command(app, record_args);
  mpos::cli::PlotArgs plot_args;
  CLI::App* plot = mpos::cli::add_plot_command(app, plot_args);
  mpos::cli::RobotConfigArgs robot_config_args;
  CLI::App* robot_config = mpos::cli::add_robot_config_command(app, robot_config_args);
  mpos::cli::DoctorArgs doctor_args;
  CLI::App* doctor = mpos::cli::add_doctor_command(app, doctor_args);
  mpos::cli::TuneIrqsArgs tune_irqs_args;
  CLI::App* tune_irqs = mpos::cli::add_tune_irqs_command(app, tune_irqs_args);
  mpos::cli::AdviseArgs advise_args;
  CLI::App* advise = mpos::cli::add_advise_command(app, advise_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return mpos::cli::kExitBadInput;
  }
  try {
    if (solve->parsed()) {
      return mpos::cli::run_solve(solve_args);
    }
    if (monitor->parsed()) {
      return mpos::cli::run_monitor(monitor_args);
    }
    if (record->parsed()) {
      return mpos::cli::run_record(record_args);
    }
    if (plot->parsed()) {
      return mpos::cli::run_plot(plot_args);
    }
    if (robot_config->parsed()) {
      return mpos::cli::run_robot_config(robot_config_args);
    }
    if (doctor->parsed()) {
      return mpos::cli::run_doctor(doctor_args);
    }
    if (tune_irqs->parsed()) {
      return mpos::cli::run_tune_irqs(tune_irqs_args);
    }
    if (advise->parsed()) {
      return mpos::cli::run_advise(advise_args);
    }
    for (CLI::App* cmd : daemon_commands) {
      if (cmd->parsed()) {
        return mpos::cli::run_daemon_command(cmd->get_name(), daemon_args);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "mpos: internal error: " << e.what() << "\n";
    return mpos::cli::kExitFailure;
  }
  return mpos::cli::kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    // Only an allocation failure or a broken output stream gets here.
    return mpos::cli::kExitFailure;
  }
}
