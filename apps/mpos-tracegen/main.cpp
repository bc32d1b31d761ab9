// mpos-tracegen: writes a training trace recorded in the simulated cell of the paper's Fig. 4
// (drivers/sim). The shipped example traces in training/examples are made with it.

#include <CLI/CLI.hpp>
#include <iostream>

#include "mpos/sim/trace_simulator.hpp"
#include "mpos/training/trace.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"mpos-tracegen: a training trace from the simulated Fig. 4 cell"};
  std::string out;
  std::string dofs = "X,Y,Z";
  std::string cell_name = "fig4";
  double range_mm = 5.0;
  double range_deg = 0.5;
  mpos::sim::TraceSimConfig config;
  app.add_option("--out", out, "Trace file to write (mpos-trace v1)")->required();
  app.add_option("--dof", dofs, "DOFs to move, in order")->capture_default_str();
  app.add_option("--range-mm", range_mm, "Training range of X, Y, Z (±mm)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--range-deg", range_deg, "Training range of A, B, C (±degrees)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--samples", config.samples, "Number of samples k over all DOFs")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000000));
  app.add_option("--cycle", config.cycle, "Seconds between samples")->capture_default_str();
  app.add_option("--delay", config.sensor_delay,
                 "Seconds by which a sensor sample precedes its robot pose")
      ->capture_default_str();
  app.add_option("--backlash", config.mechanics.backlash[0], "Backlash of X, Y, Z in mm")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", config.seed, "Seed of the simulated noise")->capture_default_str();
  app.add_option("--cell", cell_name,
                 "The cell: fig4 (the paper's, linear), saturating (s3's output saturates above "
                 "X = +2.5 mm) or edge (s1's beam runs off the box's edge at X = +2.5 mm)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fig4", "saturating", "edge"}));
  CLI11_PARSE(app, argc, argv);
  config.mechanics.backlash[1] = config.mechanics.backlash[0];
  config.mechanics.backlash[2] = config.mechanics.backlash[0];

  try {
    std::size_t start = 0;
    while (start <= dofs.size()) {
      const std::size_t comma = dofs.find(',', start);
      const std::string name =
          dofs.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto dof = mpos::dof_from_name(name);
      if (!dof) {
        std::cerr << "mpos-tracegen: --dof: unknown DOF '" << name << "'\n";
        return 2;
      }
      config.ranges.push_back({*dof, mpos::is_rotational(*dof) ? range_deg : range_mm, 0.0});
      if (comma == std::string::npos) {
        break;
      }
      start = comma + 1;
    }
    mpos::Trace trace =
        mpos::sim::simulate_training_trace(mpos::sim::CellGeometry::by_name(cell_name), config);
    if (cell_name != "fig4") {  // the paper cell's traces stay as they were (training/examples)
      trace.metadata.emplace_back("cell", cell_name);
    }
    mpos::write_trace(out, trace);
    std::cout << "mpos-tracegen: wrote " << trace.samples() << " samples of " << dofs << " to "
              << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mpos-tracegen: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mpos-tracegen: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "mpos-tracegen: unknown error\n";
  }
  return 1;
}
