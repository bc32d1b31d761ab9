// mpos-cellsim: a long-running simulated robot cell — the KUKA controller's side of RSI, the arm
// (dead time, servo lag, backlash, repeatability), the paper's Fig. 4 box and distance sensors
// (noise, faults), the robot program's hand-over to mposd, and the true positioning error that
// mposd cannot see. Controlled through a Unix socket; `mpos-cellsim ctl` is the client.

#include <pthread.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "cell_loop.hpp"
#include "commands.hpp"
#include "csv_log.hpp"
#include "extra_sensor.hpp"
#include "mpos/net/control_server.hpp"
#include "mpos/text/number_text.hpp"
#include "process_force.hpp"
#include "status_json.hpp"

namespace {

using mpos::cellsim::CellLoop;
using mpos::cellsim::CellSimConfig;
using mpos::cellsim::Command;
using mpos::cellsim::CommandKind;
using mpos::cellsim::ProgramState;

constexpr const char* kRequests = R"(Control requests (mpos-cellsim ctl --control PATH REQUEST...):
  status                       the state as JSON
  part DX DY DZ DA DB DC       a new part: rigid offset about the nominal TCP (mm, deg)
  fault SENSOR dead|freeze|nan|ok
                               dead reads 0, freeze repeats the last value, nan has no value
                               (its RSI tag is left out of <Rob>); from the next cycle
  zero SENSOR MM               the sensor is replaced by one that reads MM more (its zero)
  conveyor VX [VY VZ]          the part moves on at this speed (mm/s), every cycle; 0 stops it
  net lose N                   the next N <Rob> packets are not sent (IPOC still advances)
  net delay MS N               the next N <Rob> packets go out MS ms late
  net dup N                    the next N <Rob> packets arrive twice
  net reorder N DEPTH          the next N <Rob> packets are each held back 0..DEPTH cycles
  net stray OFFSET [same|other]  one copy of the next packet with IPOC + OFFSET, from another
                               port (other, the default) or the controller's own (same)
  net flood garbage|rob|foreign MS N  N datagrams, one every MS ms: not RSI, or a <Rob> with one
                               old IPOC, from another port; or a <Rob> from 127.0.0.2
  can error N                  --sensors can: each of the next N sensor periods sends an error
                               frame (a bus error) in place of its data frames
  can busoff MS                --sensors can: a bus-off error frame, MS ms of silence, then a
                               "restarted" error frame and data again
  home                         RSI off, the robot program moves to the nominal pose, RSI on
                               again after --pause-cycles (a new session)
  teach                        the tool's pose relative to the part now is the reference
  program position [TIMEOUT_S] home, then request = 1 until an answer has done = 1 or
                               fault = 1, or TIMEOUT_S (30) passes; then request = 0
  wait [TIMEOUT_S]             block until the program is not homing/positioning (60 s);
                               prints the status
  quit                         exit (as SIGTERM does))";

std::vector<double> parse_numbers(const std::string& text, std::size_t n, const char* what) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    if (mpos::text::parse_real(item, v) != mpos::text::NumberStatus::ok || !std::isfinite(v)) {
      throw CLI::ValidationError(what, "'" + item + "' is not a number");
    }
    out.push_back(v);
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  if (out.size() != n) {
    throw CLI::ValidationError(what, "needs " + std::to_string(n) + " comma-separated numbers");
  }
  return out;
}

// A standard CAN id, decimal or hexadecimal with 0x (as CAN ids are written).
std::uint32_t parse_can_id(const std::string& text, const char* what) {
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const std::string digits = hex ? text.substr(2) : text;
  std::uint64_t value = 0;
  const auto [end, ec] =
      std::from_chars(digits.data(), digits.data() + digits.size(), value, hex ? 16 : 10);
  if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size() ||
      value > 0x7FF) {
    throw CLI::ValidationError(what, "'" + text + "' is not a standard CAN id (0..0x7FF)");
  }
  return static_cast<std::uint32_t>(value);
}

mpos::net::Endpoint parse_host_port(const std::string& text, const char* what) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw CLI::ValidationError(what, "'" + text + "' is not ADDRESS:PORT (e.g. 127.0.0.1:49200)");
  }
  std::int64_t port = 0;
  if (mpos::text::parse_integer(text.substr(colon + 1), port) != mpos::text::NumberStatus::ok) {
    port = -1;
  }
  if (port < 1 || port > 65535) {
    throw CLI::ValidationError(what, "'" + text + "' has no port in 1..65535");
  }
  try {
    return mpos::net::make_endpoint(text.substr(0, colon), static_cast<int>(port));
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(what, e.what());
  }
}

// What the control socket calls it in its messages.
constexpr const char* kName = "mpos-cellsim";

// The request handler of the control socket (runs on the main thread). Requests the cycle thread
// must take, and `wait`, are answered later: the server checks them between its other clients.
mpos::net::ControlReply handle(CellLoop& loop, const CellSimConfig& cfg, std::atomic<bool>& quit,
                               const std::string& request) {
  using Pending = std::optional<std::string>;
  const Command c = mpos::cellsim::parse_command(request, loop.sensor_names());
  if ((c.kind == CommandKind::kCanError || c.kind == CommandKind::kCanBusOff) &&
      cfg.sensors != mpos::cellsim::SensorTransport::kCan) {
    throw std::invalid_argument("can: the sensors go via " +
                                std::string(mpos::cellsim::to_string(cfg.sensors)) +
                                ", not CAN (start with --sensors can)");
  }
  const auto now = [] { return std::chrono::steady_clock::now(); };
  const auto status = [&loop, &cfg] {
    return mpos::cellsim::status_json(loop.snapshot(), loop.sensor_names(), cfg).dump(2);
  };
  switch (c.kind) {
    case CommandKind::kStatus:
      return status();
    case CommandKind::kQuit:
      quit.store(true);
      return "ok";
    case CommandKind::kWait: {
      const std::uint64_t seq = loop.last_submitted();
      const auto deadline = now() + std::chrono::duration<double>(c.timeout_s);
      return mpos::net::ControlReply::later(
          [&loop, status, now, seq, deadline, timeout_s = c.timeout_s]() -> Pending {
            const mpos::cellsim::Snapshot s = loop.snapshot();
            const ProgramState st = s.program_info.state;
            if (s.applied_seq >= seq && st != ProgramState::kHoming &&
                st != ProgramState::kPositioning) {
              return status();
            }
            if (now() > deadline) {
              std::array<char, 64> t{};
              std::snprintf(t.data(), t.size(), "%g", timeout_s);
              return "error: the program is still " + std::string(mpos::cellsim::to_string(st)) +
                     " after " + t.data() + " s";
            }
            return std::nullopt;
          });
    }
    default: {
      const std::uint64_t seq = loop.submit(c);
      const auto deadline = now() + std::chrono::seconds(2);
      return mpos::net::ControlReply::later([&loop, now, seq, deadline]() -> Pending {
        if (loop.snapshot().applied_seq >= seq) {
          return "ok";
        }
        if (now() > deadline) {
          return "error: the cycle thread did not take the request within 2 s";
        }
        return std::nullopt;
      });
    }
  }
}

int run_ctl(const std::string& path, const std::vector<std::string>& words) {
  std::string request;
  for (const std::string& w : words) {
    request += (request.empty() ? "" : " ") + w;
  }
  // `wait T` blocks for up to T s on the simulator's side.
  int timeout_ms = 10000;
  try {
    const Command c = mpos::cellsim::parse_command(request, {});
    if (c.kind == CommandKind::kWait) {
      timeout_ms = static_cast<int>(c.timeout_s * 1000.0) + 10000;
    }
  } catch (const std::invalid_argument&) {
    // Sensor names are the simulator's to check; let it answer.
  }
  const std::string reply = mpos::net::control_request(path, request, timeout_ms, kName);
  if (reply.rfind("error: ", 0) == 0) {
    std::cerr << "mpos-cellsim ctl: " << reply.substr(7);
    return 1;
  }
  std::cout << reply;
  return 0;
}

int run_cell(const CellSimConfig& cfg, const std::string& control_path,
             const std::string& csv_path) {
  // Signals are taken by the main thread only (sigtimedwait); every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  CellLoop loop(cfg);
  std::unique_ptr<mpos::cellsim::CsvLog> csv;
  if (!csv_path.empty()) {
    csv = std::make_unique<mpos::cellsim::CsvLog>(csv_path, loop.sensor_names());
  }
  std::atomic<bool> quit{false};
  std::unique_ptr<mpos::net::ControlServer> server;
  if (!control_path.empty()) {
    server = std::make_unique<mpos::net::ControlServer>(control_path, kName);
  }
  const mpos::net::ControlServer::Handler handler = [&](const std::string& request) {
    return handle(loop, cfg, quit, request);
  };

  // Housekeeping: the cycle thread's log lines to stderr, its CSV rows to the file.
  std::atomic<bool> housekeeping_done{false};
  bool csv_ok = true;
  const auto drain = [&] {
    std::vector<std::string> events;
    std::vector<mpos::cellsim::CsvRow> rows;
    loop.take_output(events, rows);
    for (const std::string& e : events) {
      std::cerr << "mpos-cellsim: " << e << "\n";
    }
    if (csv && csv_ok) {
      csv->write(rows);
    }
  };
  std::thread housekeeping([&] {
    while (!housekeeping_done.load()) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });

  loop.start();
  if (server) {
    std::cerr << "mpos-cellsim: control socket " << control_path << "\n";
  }
  // The main thread serves the control socket and takes the signals: with a socket it looks
  // for a signal after each serve() (which waits up to 50 ms), without one it waits for them.
  const timespec tick = server ? timespec{0, 0} : timespec{0, 100'000'000};
  while (!quit.load() && !loop.failed()) {
    if (server) {
      server->serve(50, handler);
    }
    const int sig = sigtimedwait(&signals, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      std::cerr << "mpos-cellsim: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ", exiting\n";
      break;
    }
  }
  if (server) {
    server->finish_pending("error: the cell simulator is shutting down");
    server.reset();
  }
  loop.stop();
  housekeeping_done.store(true);
  housekeeping.join();
  drain();
  int rc = loop.failed() ? 1 : 0;
  if (csv) {
    try {
      csv->finish();
    } catch (const std::exception& e) {
      std::cerr << "mpos-cellsim: " << e.what() << "\n";
      rc = 1;
    }
  }
  const mpos::cellsim::Snapshot s = loop.snapshot();
  const mpos::cellsim::Counters& c = s.counters;
  std::fprintf(
      stderr,
      "mpos-cellsim: exiting after %llu cycles, %llu sessions: %llu packets, %llu "
      "answers, %llu late (%llu missing), %llu wrong IPOC, %llu wrong Type, %llu "
      "malformed; max answer latency %.1f us%s\n",
      static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.session),
      static_cast<unsigned long long>(c.packets), static_cast<unsigned long long>(c.answers),
      static_cast<unsigned long long>(c.late), static_cast<unsigned long long>(c.missing),
      static_cast<unsigned long long>(c.wrong_ipoc), static_cast<unsigned long long>(c.wrong_type),
      static_cast<unsigned long long>(c.malformed),
      s.max_latency_ns < 0 ? 0.0 : static_cast<double>(s.max_latency_ns) / 1000.0,
      s.stopped ? "; RSI was stopped: too many late answers" : "");
  return rc;
}

int run(int argc, char** argv) {
  CLI::App app{"mpos-cellsim: a simulated robot cell (KUKA RSI controller, arm, Fig. 4 sensors)"};
  app.footer(kRequests);
  CellSimConfig cfg;
  std::string address = "127.0.0.1";
  int port = 49152;
  std::string mode = "relative";
  std::string holdon = "auto";
  std::string sensors = "rsi";
  std::vector<std::string> sensor_tags{"AK.A1", "AK.A2", "AK.A3", "AK.A4"};
  std::string udp_target = "127.0.0.1:49200";
  std::string can_base_id = "0x180";
  std::string control_path;
  std::string csv_path;
  std::string part;
  int delay_cycles = cfg.cell.robot.delay_cycles;
  double lag_ms = cfg.cell.robot.lag_s * 1000.0;
  double backlash_mm = cfg.cell.robot.mechanics.backlash[0];
  double jitter_mm = cfg.cell.robot.mechanics.jitter_sigma[0];
  double repeatability_mm = cfg.cell.robot.repeatability_mm;
  double repeatability_deg = cfg.cell.robot.repeatability_deg;
  std::uint64_t seed = 1;
  std::string cell_name = "fig4";
  cfg.request_tag = "In.i1";
  cfg.status_tag = "DiO";
  cfg.done_tag = "Out.o1";
  cfg.fault_tag = "Out.o2";

  app.add_option("--address", address, "mposd's address (IPv4)")->capture_default_str();
  app.add_option("--port", port, "mposd's RSI port")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  app.add_option("--local-port", cfg.local_port, "The controller's own UDP port (0: any)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--cycle-ms", cfg.cycle_ms, "RSI cycle: 4 (IPO_FAST) or 12 (IPO); IPOC step")
      ->capture_default_str()
      ->check(CLI::IsMember({4, 12}));
  app.add_option("--first-ipoc", cfg.first_ipoc, "IPOC of the first packet")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 52U));
  app.add_option("--type", cfg.sensor_type, "The <Sen Type> mposd must answer with (SENTYPE)")
      ->capture_default_str();
  app.add_option("--late-limit", cfg.late_limit,
                 "Consecutive late answers that stop RSI (the ETHERNET Timeout; 0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1'000'000));
  app.add_option("--mode", mode, "How RKorr is applied: relative (adds) or absolute (is)")
      ->capture_default_str()
      ->check(CLI::IsMember({"relative", "absolute"}));
  app.add_option("--holdon", holdon,
                 "On a late answer repeat the last RKorr (1) or reset it (0); auto: 0 in "
                 "relative, 1 in absolute mode")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "0", "1"}));
  app.add_option("--sensors", sensors,
                 "How the sensor values reach mposd: rsi tags, udp datagrams or can frames")
      ->capture_default_str()
      ->check(CLI::IsMember({"rsi", "udp", "can"}));
  bool added_sensor = false;
  app.add_flag("--added-sensor", added_sensor,
               "A fifth sensor s5 on the box's +X face (one an integrator adds after the "
               "training; it can stand in for s3); its default tag is AK.A5");
  std::vector<std::string> extra_sensors;
  app.add_option("--extra-sensor", extra_sensors,
                 "Add a sensor NAME:X,Y,Z:DX,DY,DZ[:SIGMA] (tool frame, mm; as mpos advise "
                 "--sensor); repeatable; its default tag is the next AK.An");
  app.add_option("--sensor-tags", sensor_tags, "RSI input tags, one per sensor in order")
      ->capture_default_str()
      ->delimiter(',');
  app.add_option("--udp-target", udp_target, "Where the MPSG datagrams go (--sensors udp)")
      ->capture_default_str();
  app.add_option("--can-interface", cfg.can_interface,
                 "The CAN interface the frames go out on (--sensors can); must be up")
      ->capture_default_str();
  app.add_option("--can-base-id", can_base_id,
                 "Sensor i sends standard CAN id BASE + i, its value in bytes 0..3 as a "
                 "little-endian int32 in um (--sensors can)")
      ->capture_default_str();
  app.add_flag("--can-fd", cfg.can_fd,
               "Send CAN FD frames (--sensors can; the interface needs mtu 72)");
  app.add_option("--sensor-hz", cfg.sensor_hz,
                 "MPSG datagrams or CAN frame sets per second (--sensors udp, can)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 10000.0));
  app.add_option("--request-tag", cfg.request_tag,
                 "Tag in <Rob> with the robot program's request (1: mpos may correct); '' none")
      ->capture_default_str();
  app.add_option("--status-tag", cfg.status_tag, "mposd's status tag in <Sen>; '' none")
      ->capture_default_str();
  app.add_option("--done-tag", cfg.done_tag, "mposd's done tag in <Sen>; '' none")
      ->capture_default_str();
  app.add_option("--fault-tag", cfg.fault_tag, "mposd's fault tag in <Sen>; '' none")
      ->capture_default_str();
  app.add_option("--control", control_path, "Unix socket for control requests (default: none)");
  app.add_option("--pause-cycles", cfg.pause_cycles,
                 "Cycles RSI stays off during `home` (more than mposd's silence_cycles)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--part", part, "Initial part offset DX,DY,DZ,DA,DB,DC (mm, deg)");
  app.add_option("--csv", csv_path,
                 "Write one row per cycle (to a temporary file, renamed at exit)");
  app.add_option("--delay-cycles", delay_cycles, "Dead time from an RKorr to it acting, cycles")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  app.add_option("--lag-ms", lag_ms, "Servo lag: first-order time constant, ms (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--backlash-mm", backlash_mm, "Backlash play per X/Y/Z, full width, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--jitter-mm", jitter_mm, "Servo jitter per X/Y/Z, standard deviation, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--repeatability-mm", repeatability_mm,
                 "Each program move lands within ± this per X/Y/Z, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--repeatability-deg", repeatability_deg, "The same per A/B/C, deg")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--rt-priority", cfg.rt_priority,
                 "SCHED_FIFO priority of the cycle thread (0: normal scheduling)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--nan-as-text", cfg.nan_as_text,
                 "Send a NaN sensor reading as \"nan\" (default: leave its tag out)")
      ->capture_default_str();
  const auto limit = [&app](const char* name, double& value, const char* what) {
    app.add_option(name, value, what)->capture_default_str()->check(CLI::NonNegativeNumber);
  };
  limit("--limit-step-mm", cfg.limits.step_mm,
        "The controller's limit on one answer's change of X/Y/Z, mm (0: none)");
  limit("--limit-step-deg", cfg.limits.step_deg, "The same for A/B/C, deg (0: none)");
  limit("--limit-speed-mm-s", cfg.limits.speed_mm_s,
        "One answer's change over the cycle, mm/s (0: none)");
  limit("--limit-speed-deg-s", cfg.limits.speed_deg_s, "The same for A/B/C, deg/s (0: none)");
  limit("--limit-rate-mm-s", cfg.limits.rate_mm_s,
        "Change summed over any one second, mm (0: none)");
  limit("--limit-rate-deg-s", cfg.limits.rate_deg_s, "The same for A/B/C, deg (0: none)");
  limit("--limit-offset-mm", cfg.limits.offset_mm, "The whole correction held, mm (0: none)");
  limit("--limit-offset-deg", cfg.limits.offset_deg, "The same for A/B/C, deg (0: none)");
  app.add_option("--conveyor-encoder", cfg.encoder_tag,
                 "An RSI tag after the sensor tags with a conveyor encoder's reading: the "
                 "conveyor's travel along X since start, mm in 0.01 mm steps (--sensors rsi)");
  std::string force;
  app.add_option("--process-force", force,
                 "After a positioning program ends done, a force pushes the tool this way across "
                 "the play, and the program's loaded_error is judged: signed DOFs, written with "
                 "'=' (--process-force=-X,+Z; default none)");
  app.add_option("--seed", seed, "Seed of the mechanics, repeatability and sensor noise")
      ->capture_default_str();
  app.add_option("--cell", cell_name,
                 "The sensors: fig4 (the paper's, linear), saturating (s3 saturates above "
                 "X = +2.5 mm) or edge (s1's beam runs off the box's edge at X = +2.5 mm)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fig4", "saturating", "edge"}));

  std::string ctl_path;
  std::vector<std::string> ctl_words;
  CLI::App* ctl = app.add_subcommand("ctl", "Send one control request and print the reply");
  ctl->add_option("--control", ctl_path, "The cell simulator's control socket")->required();
  ctl->add_option("request", ctl_words, "The request words (see below)")->required();
  ctl->footer(kRequests);
  ctl->prefix_command();  // everything after the first request word is the request's

  CLI11_PARSE(app, argc, argv);
  if (ctl->parsed()) {
    std::vector<std::string> words = ctl_words;
    for (const std::string& extra : ctl->remaining()) {
      words.push_back(extra);
    }
    return run_ctl(ctl_path, words);
  }

  try {
    cfg.mposd = mpos::net::make_endpoint(address, port);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--address", e.what());
  }
  cfg.relative = mode == "relative";
  cfg.holdon = holdon == "auto" ? !cfg.relative : holdon == "1";
  cfg.sensors = sensors == "rsi"   ? mpos::cellsim::SensorTransport::kRsi
                : sensors == "udp" ? mpos::cellsim::SensorTransport::kUdp
                                   : mpos::cellsim::SensorTransport::kCan;
  cfg.can_base_id = parse_can_id(can_base_id, "--can-base-id");
  // The cell first: the added sensors go onto it.
  cfg.cell.geometry = mpos::sim::CellGeometry::by_name(cell_name);
  if (added_sensor) {
    cfg.cell.geometry.sensors.push_back(mpos::sim::CellGeometry::added_x_sensor());
    if (app.count("--sensor-tags") == 0) {
      sensor_tags.emplace_back("AK.A5");
    }
  }
  for (const std::string& spec : extra_sensors) {
    try {
      cfg.cell.geometry.sensors.push_back(mpos::cellsim::extra_sensor(spec));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--extra-sensor", e.what());
    }
    if (app.count("--sensor-tags") == 0) {
      sensor_tags.push_back("AK.A" + std::to_string(sensor_tags.size() + 1));
    }
  }
  cfg.sensor_tags = sensor_tags;
  if (cfg.sensors == mpos::cellsim::SensorTransport::kUdp) {
    cfg.udp_target = parse_host_port(udp_target, "--udp-target");
  }
  if (!part.empty()) {
    const std::vector<double> v = parse_numbers(part, 6, "--part");
    for (Eigen::Index d = 0; d < 6; ++d) {
      cfg.initial_part[d] = v[static_cast<std::size_t>(d)];
    }
  }
  if (!force.empty()) {
    try {
      cfg.process_force = mpos::cellsim::process_force(force);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--process-force", e.what());
    }
  }
  cfg.csv = !csv_path.empty();
  cfg.cell.seed = seed;
  cfg.net_seed = seed;
  cfg.cell.robot.delay_cycles = delay_cycles;
  cfg.cell.robot.lag_s = lag_ms / 1000.0;
  cfg.cell.robot.mechanics.backlash.head<3>().setConstant(backlash_mm);
  cfg.cell.robot.mechanics.jitter_sigma.head<3>().setConstant(jitter_mm);
  cfg.cell.robot.repeatability_mm = repeatability_mm;
  cfg.cell.robot.repeatability_deg = repeatability_deg;
  return run_cell(cfg, control_path, csv_path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mpos-cellsim: " << e.what() << "\n";
    return 1;
  }
}
