#include "record_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "mpos/telemetry/records.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "mpos/training/atomic_file.hpp"
#include "name_lists.hpp"
#include "same_file.hpp"
#include "telemetry_options.hpp"

namespace mpos::cli {

namespace {

using Clock = std::chrono::steady_clock;
using telemetry::CycleCsvWriter;
using telemetry::CycleRecord;
using telemetry::FaultCsvWriter;
using telemetry::FaultRecord;
using telemetry::StatusRecord;
using telemetry::Subscriber;

// Without a Status (nor --signals) the columns are fixed from the cycles of this first stretch.
constexpr auto kNamesWait = std::chrono::seconds(1);
// A daemon whose Status matched but whose Cycle writer did not after this long is probably
// publishing cycles best-effort (which a reliable reader does not match).
constexpr auto kMismatchHintAfter = std::chrono::seconds(3);

std::size_t most_signals(const std::vector<CycleRecord>& cycles) {
  std::size_t n = 0;
  for (const CycleRecord& c : cycles) {
    n = std::max<std::size_t>(n, c.signals);
  }
  return std::min(n, kMaxSignals);
}

// The signal columns: --signals, else the Status's names, extended with s<i> to the most signals
// any cycle so far has. Empty (no names, no cycles) gives the writer's default s0 … s63.
std::vector<std::string> signal_columns(const RecordArgs& args,
                                        const std::optional<StatusRecord>& status,
                                        const std::vector<CycleRecord>& cycles) {
  std::vector<std::string> names;
  if (!args.signals.empty()) {
    names = split_list(args.signals);
  } else if (status) {
    for (const auto& s : status->signals) {
      names.push_back(s.name);
    }
  }
  for (std::size_t i = names.size(); i < most_signals(cycles); ++i) {
    names.push_back("s" + std::to_string(i));
  }
  return names;
}

class Recording {
 public:
  Recording(const RecordArgs& args, Subscriber& sub) : args_(args), sub_(sub), cycles_(args.out) {
    if (!args.faults.empty()) {
      faults_.emplace(args.faults);
      fault_csv_.emplace(faults_->stream());
    }
    if (!args.signals.empty()) {
      open_cycles();
    }
  }

  // Takes what arrived and writes it; false when a file cannot be written any more.
  bool step() {
    StatusRecord s;
    if (sub_.latest_status(s)) {
      status_ = std::move(s);
    }
    // Taken only so their readers do not stay readable (Subscriber::wait would return at once).
    telemetry::TrainingRecord training;
    sub_.latest_training(training);
    telemetry::LatencyRecord latency;
    sub_.latest_latency(latency);

    if (sub_.take_cycles(pending_) > 0 && !first_cycle_) {
      first_cycle_ = Clock::now();
    }
    std::vector<FaultRecord> faults;
    sub_.take_faults(faults);
    if (fault_csv_) {
      for (const FaultRecord& f : faults) {
        fault_csv_->write(f);
      }
    }
    if (!cycle_csv_ && (status_ || (first_cycle_ && Clock::now() - *first_cycle_ > kNamesWait))) {
      open_cycles();
    }
    flush_pending();
    return cycles_.good() && (!faults_ || faults_->good());
  }

  // Writes what is left and publishes the files; prints the summary.
  void finish() {
    if (!cycle_csv_) {
      open_cycles();
    }
    flush_pending();
    cycles_.commit();
    if (faults_) {
      faults_->commit();
    }
    std::cout << args_.out << ": " << cycle_csv_->rows() << " cycles, "
              << cycle_csv_->signal_columns() << " signal columns\n";
    if (faults_) {
      std::cout << args_.faults << ": " << fault_csv_->rows() << " fault events\n";
    }
    if (cycle_csv_->truncated_rows() > 0) {
      std::cerr << "mpos record: warning: " << cycle_csv_->truncated_rows()
                << " cycles had more signals than the " << cycle_csv_->signal_columns()
                << " columns; their extra signals are not in the file\n";
    }
    if (cycle_csv_->rows() == 0) {
      std::cerr << "mpos record: warning: no cycles received (" << describe_telemetry(sub_.config())
                << ", " << (sub_.config().reliable_cycles ? "reliable" : "best-effort")
                << " cycles)\n";
    }
  }

 private:
  void open_cycles() {
    cycle_csv_.emplace(cycles_.stream(), signal_columns(args_, status_, pending_));
  }

  void flush_pending() {
    if (!cycle_csv_) {
      return;
    }
    for (const CycleRecord& c : pending_) {
      cycle_csv_->write(c);
    }
    pending_.clear();
  }

  const RecordArgs& args_;
  Subscriber& sub_;
  AtomicFile cycles_;
  std::optional<AtomicFile> faults_;
  std::optional<CycleCsvWriter> cycle_csv_;
  std::optional<FaultCsvWriter> fault_csv_;
  std::optional<StatusRecord> status_;
  std::vector<CycleRecord> pending_;
  std::optional<Clock::time_point> first_cycle_;
};

}  // namespace

CLI::App* add_record_command(CLI::App& app, RecordArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Record mposd's per-cycle telemetry (Δs, Δr, corrections, state) and its fault events "
      "to CSV files, until Ctrl-C or --seconds.");
  cmd->footer(
      "Cycle columns: ipoc, t_ns, packet_received_ns, answer_sent_ns, state, fault, "
      "model_variant, signals, dr_X..dr_C, sent_X..sent_C, offset_X..offset_C, ds_<signal>..., "
      "state_<signal>... (telemetry/README.md). Fault columns: daemon, t_ns, ipoc, code, "
      "detail, text; the file starts with up to 64 faults from before the recording (DDS keeps "
      "them for late joiners).\n"
      "Cycles come over reliable DDS (lossless while mposd's writer history holds them) unless "
      "--best-effort; a reliable recorder matches only a daemon publishing reliable cycles.\n"
      "The files are written to a temporary file and renamed when the recording ends.\n"
      "Exit codes: 0 written (a warning says when no cycle came); 1 DDS could not start or a "
      "file could not be written; 2 bad option (also --out and --faults naming one file).");
  add_telemetry_options(cmd, args.telemetry);
  cmd->add_option("--out", args.out, "Cycles CSV to write")->required();
  cmd->add_option("--faults", args.faults, "Also write the fault events to this CSV");
  cmd->add_option("--seconds", args.seconds, "Stop after this many seconds (default: Ctrl-C)")
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_flag("--best-effort", args.best_effort,
                "Take cycles best-effort (matches any daemon; may lose cycles)");
  cmd->add_option("--signals", args.signals,
                  "Signal column names, e.g. s1,s2,s3 (default: the daemon's, from its Status)");
  cmd->add_option("--history", args.telemetry.cycle_history,
                  "Cycles the reader holds between takes (per daemon)")
      ->capture_default_str()
      ->check(CLI::Range(16, 1'000'000));
  return cmd;
}

int run_record(const RecordArgs& args) {
  telemetry::TelemetryConfig config = args.telemetry;
  config.reliable_cycles = !args.best_effort;
  if (!args.signals.empty() && split_list(args.signals).size() > kMaxSignals) {
    std::cerr << "mpos record: --signals: at most " << kMaxSignals << " names\n";
    return kExitBadInput;
  }
  if (!args.faults.empty() && same_file(args.out, args.faults)) {
    std::cerr << "mpos record: --out " << args.out << " and --faults " << args.faults
              << " are the same file: one would be renamed over the other; give two files\n";
    return kExitBadInput;
  }
  // Before the temporary files exist: a Ctrl-C from now on ends the recording, not the process.
  const StopOnSignal stop;
  std::optional<Subscriber> sub;
  try {
    sub.emplace(config);
  } catch (const telemetry::TelemetryError& e) {
    std::cerr << "mpos record: " << e.what() << "\n";
    return kExitFailure;
  }
  std::optional<Recording> recording;
  try {
    recording.emplace(args, *sub);
  } catch (const std::runtime_error& e) {
    std::cerr << "mpos record: " << e.what() << "\n";
    return kExitFailure;
  }

  const auto start = Clock::now();
  const auto until =
      start + std::chrono::milliseconds(static_cast<std::int64_t>(args.seconds * 1000.0));
  std::cerr << "mpos record: recording " << describe_telemetry(config) << " to " << args.out
            << (args.seconds > 0.0 ? "" : "; Ctrl-C stops") << "\n";
  bool matched = false;
  bool hinted = false;
  bool ok = true;
  while (!StopOnSignal::requested()) {
    const auto now = Clock::now();
    if (args.seconds > 0.0 && now >= until) {
      break;
    }
    auto slice = std::chrono::milliseconds(100);
    if (args.seconds > 0.0) {
      slice = std::min(slice, std::chrono::duration_cast<std::chrono::milliseconds>(until - now) +
                                  std::chrono::milliseconds(1));
    }
    sub->wait(slice);
    if (!recording->step()) {
      ok = false;
      break;
    }
    if (!matched && sub->cycle_publishers() > 0) {
      matched = true;
      std::cerr << "mpos record: cycle publisher matched\n";
    }
    if (!matched && !hinted && config.reliable_cycles && sub->status_publishers() > 0 &&
        Clock::now() - start > kMismatchHintAfter) {
      hinted = true;
      std::cerr << "mpos record: a daemon's Status arrives but no reliable Cycle writer matched; "
                   "if it publishes cycles best-effort, record with --best-effort\n";
    }
  }
  try {
    if (!ok) {
      throw std::runtime_error("cannot write " + args.out +
                               (args.faults.empty() ? "" : " or " + args.faults) +
                               ": a write failed (disk full?)");
    }
    recording->step();  // what arrived during the last wait
    recording->finish();
  } catch (const std::runtime_error& e) {
    std::cerr << "mpos record: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace mpos::cli
