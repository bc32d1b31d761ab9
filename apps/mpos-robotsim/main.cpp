// mpos-robotsim: plays the KUKA controller's side of RSI against mposd — a <Rob> packet every
// 4 or 12 ms, the answer checked (IPOC echo, Type, on time) and its correction applied — then
// prints what it saw. The latency/jitter harness and the end-to-end tests use it.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "mpos/training/atomic_file.hpp"
#include "mpos/training/csv.hpp"
#include "robot_side.hpp"

namespace {

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < list.size()) {
    const std::size_t comma = list.find(',', start);
    out.push_back(
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  return out;
}

double micros(std::int64_t ns) { return static_cast<double>(ns) / 1000.0; }

int run(int argc, char** argv) {
  CLI::App app{"mpos-robotsim: the robot controller's side of KUKA RSI"};
  std::string target = "127.0.0.1";
  int port = 49152;
  std::string mode = "relative";
  std::string holdon = "auto";
  std::string outputs;
  std::string csv;
  bool strict = false;
  mpos::robotsim::RobotSideConfig cfg;
  app.add_option("--address", target, "mposd's address")->capture_default_str();
  app.add_option("--port", port, "mposd's RSI port")->capture_default_str();
  app.add_option("--cycle-ms", cfg.cycle_ms, "RSI cycle: 4 or 12")
      ->capture_default_str()
      ->check(CLI::IsMember({4, 12}));
  app.add_option("--seconds", cfg.seconds, "How long to run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--ipoc-step", cfg.ipoc_step,
                 "IPOC increment per packet (default: the cycle in ms)");
  app.add_option("--type", cfg.expect_type, "The Type mposd must answer with")
      ->capture_default_str();
  app.add_option("--outputs", outputs, "mposd's output tags, comma-separated (e.g. DiO,Out.o1)");
  app.add_option("--mode", mode, "How corrections are applied")
      ->check(CLI::IsMember({"relative", "absolute"}))
      ->capture_default_str();
  app.add_option("--holdon", holdon,
                 "On a late answer repeat the last RKorr (1) or reset it (0); auto: 0 in "
                 "relative, 1 in absolute mode")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "0", "1"}));
  app.add_option("--csv", csv, "Write every answer: ipoc, latency_us, RKorr and the total offset");
  app.add_flag("--strict", strict, "Exit 3 if any answer was late, missing or wrong");
  CLI11_PARSE(app, argc, argv);
  cfg.mposd = mpos::net::make_endpoint(target, port);
  cfg.relative = mode == "relative";
  cfg.holdon = holdon == "auto" ? !cfg.relative : holdon == "1";
  cfg.output_tags = outputs.empty() ? std::vector<std::string>{} : split(outputs);
  cfg.nominal << 1000.0, 0.0, 800.0, 0.0, 0.0, 0.0;

  const mpos::robotsim::RobotSideResult r = mpos::robotsim::run_robot_side(cfg);
  std::vector<std::int64_t> lat;
  for (const auto& rec : r.records) {
    if (rec.latency_ns >= 0) {
      lat.push_back(rec.latency_ns);
    }
  }
  std::sort(lat.begin(), lat.end());
  const auto pct = [&lat](double q) {
    return lat.empty()
               ? 0.0
               : micros(lat[std::min(lat.size() - 1, static_cast<std::size_t>(
                                                         q * static_cast<double>(lat.size())))]);
  };
  std::printf(
      "robotsim: %llu packets at %d ms, %llu answers, %llu late, %llu wrong IPOC, %llu wrong "
      "Type, %llu malformed; answer latency p50 %.1f us, p99 %.1f us, max %.1f us\n",
      static_cast<unsigned long long>(r.packets), cfg.cycle_ms,
      static_cast<unsigned long long>(r.answers), static_cast<unsigned long long>(r.late),
      static_cast<unsigned long long>(r.bad_ipoc), static_cast<unsigned long long>(r.bad_type),
      static_cast<unsigned long long>(r.malformed), pct(0.50), pct(0.99),
      lat.empty() ? 0.0 : micros(lat.back()));
  if (!csv.empty()) {
    // mpos's one CSV writer and atomic file write (training/): numbers in their shortest exact
    // form, the file complete or not there.
    try {
      mpos::AtomicFile file(csv);
      mpos::csv::Row row;
      for (const char* name : {"ipoc", "latency_us", "X", "Y", "Z", "A", "B", "C", "offset_X",
                               "offset_Y", "offset_Z", "offset_A", "offset_B", "offset_C"}) {
        row.field(name);
      }
      file.stream() << row.str() << '\n';
      for (const auto& rec : r.records) {
        row.clear();
        row.number(rec.ipoc).number(rec.latency_ns < 0 ? -1.0 : micros(rec.latency_ns));
        for (int d = 0; d < 6; ++d) {
          row.number(rec.correction[d]);
        }
        for (int d = 0; d < 6; ++d) {
          row.number(rec.offset[d]);
        }
        file.stream() << row.str() << '\n';
      }
      file.commit();
    } catch (const std::runtime_error& e) {
      std::cerr << "mpos-robotsim: " << e.what() << "\n";
      return 1;
    }
  }
  const bool clean = r.late == 0 && r.bad_ipoc == 0 && r.bad_type == 0 && r.malformed == 0 &&
                     r.answers == r.packets;
  return strict && !clean ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mpos-robotsim: " << e.what() << "\n";
    return 1;
  }
}
