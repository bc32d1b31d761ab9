#include "monitor_command.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "exit_codes.hpp"
#include "mpos/telemetry/monitor_view.hpp"
#include "mpos/telemetry/records.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "telemetry_options.hpp"

namespace mpos::cli {

namespace {

using Clock = std::chrono::steady_clock;
using telemetry::CycleRecord;
using telemetry::FaultRecord;
using telemetry::LatencyRecord;
using telemetry::StatusRecord;
using telemetry::Subscriber;
using telemetry::TrainingRecord;

constexpr std::int64_t kRecentWindowNs = 1'000'000'000;  // the bars' "largest |Δr|" looks back 1 s
constexpr std::size_t kMaxRecent = 2048;
constexpr auto kStaleAfter = std::chrono::seconds(3);  // Status comes at least every second

// Everything the frame shows, kept up to date by drain().
struct View {
  std::optional<StatusRecord> status;
  std::optional<LatencyRecord> latency;
  std::vector<CycleRecord> recent;  // oldest first, the last second of cycles
  std::uint64_t faults = 0;
  std::string last_fault;
  Clock::time_point last_data{};

  // Takes what arrived on every topic (each reader must be emptied, or Subscriber::wait would
  // return at once from then on).
  void drain(Subscriber& sub) {
    StatusRecord s;
    if (sub.latest_status(s)) {
      if (!status || s != *status) {
        last_data = Clock::now();
      }
      status = std::move(s);
    }
    LatencyRecord l;
    if (sub.latest_latency(l)) {
      latency = std::move(l);
    }
    TrainingRecord t;
    sub.latest_training(t);  // not shown; taken so the reader does not stay readable
    std::vector<FaultRecord> fs;
    if (sub.take_faults(fs) > 0) {
      faults += fs.size();
      last_fault = fs.back().text;
    }
    if (sub.take_cycles(recent) > 0) {
      last_data = Clock::now();
      const std::int64_t newest = recent.back().t_ns;
      auto keep = std::find_if(recent.begin(), recent.end(), [&](const CycleRecord& c) {
        return newest - c.t_ns <= kRecentWindowNs;
      });
      if (recent.end() - keep > static_cast<std::ptrdiff_t>(kMaxRecent)) {
        keep = recent.end() - static_cast<std::ptrdiff_t>(kMaxRecent);
      }
      recent.erase(recent.begin(), keep);
    }
  }
};

int terminal_width(int requested) {
  if (requested > 0) {
    return requested;
  }
  winsize ws{};
  if (::isatty(STDOUT_FILENO) != 0 && ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 &&
      ws.ws_col > 0) {
    return ws.ws_col;
  }
  if (const char* columns = std::getenv("COLUMNS"); columns != nullptr) {
    const int n = std::atoi(columns);
    if (n > 0) {
      return n;
    }
  }
  return 80;
}

// A line below the frame, cut to the width and cleared to its end.
std::string footer_line(std::string text, int width) {
  if (text.size() > static_cast<std::size_t>(width)) {
    text.resize(static_cast<std::size_t>(width));
  }
  return text + "\x1b[K\n";
}

std::string frame(const View& view, const MonitorArgs& args, int width) {
  std::string out =
      telemetry::render_monitor(*view.status, view.latency ? &*view.latency : nullptr, view.recent,
                                args.tolerance_mm, args.tolerance_deg, width);
  if (view.faults > 0) {
    out += footer_line(
        "faults received: " + std::to_string(view.faults) + ", last: " + view.last_fault, width);
  }
  return out;
}

// The frame without terminal control sequences (ESC [ ... final byte) and trailing blanks.
std::string plain(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
      i += 2;
      while (i < text.size() && (text[i] < '@' || text[i] > '~')) {
        ++i;
      }
      continue;
    }
    if (text[i] == '\n') {
      while (!out.empty() && out.back() == ' ') {
        out.pop_back();
      }
    }
    out += text[i];
  }
  return out;
}

int run_once(Subscriber& sub, const MonitorArgs& args) {
  View view;
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<std::int64_t>(args.timeout_s * 1000.0));
  while (!view.status && !StopOnSignal::requested()) {
    view.drain(sub);
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (view.status || left.count() <= 0) {
      break;
    }
    sub.wait(std::min(left, std::chrono::milliseconds(100)));
  }
  if (!view.status) {
    std::cerr << "mpos monitor: no status received within " << args.timeout_s << " s ("
              << describe_telemetry(sub.config()) << ")";
    if (!view.recent.empty()) {
      std::cerr << "; " << view.recent.size() << " cycles came, but no Status";
    }
    std::cerr << ". Is mposd running with telemetry on this domain and partition?\n";
    return kExitFailure;
  }
  // The Status comes at once (transient-local); give the cycles one refresh period to fill the
  // bars.
  const auto cycles_until = Clock::now() + std::chrono::milliseconds(args.refresh_ms);
  while (Clock::now() < cycles_until && !StopOnSignal::requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    view.drain(sub);
  }
  view.drain(sub);
  std::cout << plain(frame(view, args, terminal_width(args.width))) << std::flush;
  return kExitOk;
}

int run_live(Subscriber& sub, const MonitorArgs& args) {
  View view;
  const auto refresh = std::chrono::milliseconds(args.refresh_ms);
  std::cout << "\x1b[2J" << std::flush;
  auto next = Clock::now();
  while (!StopOnSignal::requested()) {
    view.drain(sub);
    const auto now = Clock::now();
    if (now >= next) {
      const int width = terminal_width(args.width);
      std::string out;
      if (view.status) {
        out = frame(view, args, width);
        if (now - view.last_data > kStaleAfter) {
          const auto quiet = std::chrono::duration_cast<std::chrono::seconds>(now - view.last_data);
          out += footer_line("(nothing new for " + std::to_string(quiet.count()) +
                                 " s: the daemon may have stopped)",
                             width);
        }
      } else {
        out = "\x1b[H" +
              footer_line(
                  "mpos monitor: waiting for the status of " + describe_telemetry(sub.config()),
                  width) +
              "\x1b[J";
      }
      out += footer_line("Ctrl-C quits", width);
      std::cout << out << std::flush;
      next += refresh;
      if (next < now) {
        next = now + refresh;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now());
    std::this_thread::sleep_for(
        std::clamp(left, std::chrono::milliseconds(1), std::chrono::milliseconds(50)));
  }
  std::cout << "\n" << std::flush;
  return kExitOk;
}

}  // namespace

CLI::App* add_monitor_command(CLI::App& app, MonitorArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "monitor",
      "Show a running mposd live from its DDS telemetry: state, fault, model, each DOF's "
      "newest Δr against the tolerance, the signals, latency and counters.");
  cmd->footer(
      "Exit codes: 0 ended with Ctrl-C (or --once printed a frame); 1 DDS could not start, or "
      "--once received no Status within --timeout; 2 bad option.");
  add_telemetry_options(cmd, args.telemetry);
  cmd->add_flag("--once", args.once,
                "Wait for the first Status, print one frame (no terminal control codes), exit");
  cmd->add_option("--timeout", args.timeout_s, "--once: seconds to wait for the first Status")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--refresh-ms", args.refresh_ms, "Redraw period, ms")
      ->capture_default_str()
      ->check(CLI::Range(10, 60'000));
  cmd->add_option("--tolerance-mm", args.tolerance_mm, "Tolerance of X, Y, Z for the bars, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance-deg", args.tolerance_deg, "Tolerance of A, B, C for the bars, deg")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--width", args.width, "Frame width in columns (default: the terminal's)")
      ->check(CLI::Range(50, 1000));
  return cmd;
}

int run_monitor(const MonitorArgs& args) {
  std::optional<Subscriber> sub;
  try {
    sub.emplace(args.telemetry);
  } catch (const telemetry::TelemetryError& e) {
    std::cerr << "mpos monitor: " << e.what() << "\n";
    return kExitFailure;
  }
  const StopOnSignal stop;
  return args.once ? run_once(*sub, args) : run_live(*sub, args);
}

}  // namespace mpos::cli
