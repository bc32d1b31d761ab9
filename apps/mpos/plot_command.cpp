#include "plot_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "exit_codes.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/trace.hpp"
#include "name_lists.hpp"
#include "same_file.hpp"

extern char** environ;

#ifndef MPOS_PLOTS_DIR
#define MPOS_PLOTS_DIR ""
#endif
#ifndef MPOS_PYTHON3
#define MPOS_PYTHON3 "/usr/bin/python3"
#endif

namespace mpos::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kScriptName = "mpos_plot.py";
constexpr std::array<unsigned char, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// The script's exit codes besides 0 (apps/mpos/plots/mpos_plot.py).
constexpr int kScriptBadInput = 2;
constexpr int kScriptNoMatplotlib = 3;

// A file error in the form `mpos solve` prints them.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string locate(const std::string& file, std::size_t line, std::size_t column) {
  std::string where = file + ":" + std::to_string(line);
  if (column > 0) {
    where += ":" + std::to_string(column);
  }
  return where;
}

// The script: $MPOS_PLOTS_DIR, then plots/ next to the executable, then the source tree's.
std::optional<fs::path> find_script() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("MPOS_PLOTS_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path() / "plots");
  }
  if (!std::string_view(MPOS_PLOTS_DIR).empty()) {
    dirs.emplace_back(MPOS_PLOTS_DIR);
  }
  for (const fs::path& d : dirs) {
    const fs::path candidate = d / kScriptName;
    if (fs::is_regular_file(candidate, ec)) {
      return candidate;
    }
  }
  return std::nullopt;
}

std::string python_interpreter() {
  if (const char* env = std::getenv("MPOS_PYTHON"); env != nullptr && *env != '\0') {
    return env;
  }
  return MPOS_PYTHON3;
}

// One CSV line's fields (RFC 4180 quotes), each with its 1-based column.
std::vector<std::pair<std::string, std::size_t>> split_csv(std::string_view line) {
  std::vector<std::pair<std::string, std::size_t>> fields;
  std::size_t i = 0;
  for (;;) {
    std::string field;
    const std::size_t column = i + 1;
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
    }
    while (i < line.size() && line[i] != ',') {
      field += line[i++];
    }
    fields.emplace_back(std::move(field), column);
    if (i >= line.size()) {
      break;
    }
    ++i;  // the comma
  }
  return fields;
}

std::string strip_cr(std::string line) {
  if (!line.empty() && line.back() == '\r') {
    line.pop_back();
  }
  return line;
}

// Checks a cycles CSV of `mpos record`: the fixed columns, ds_/state_ pairs, each row's width,
// at least one row. Throws InputError with file:line[:column].
void check_cycles_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  }
  std::string line;
  if (!std::getline(in, line)) {
    throw InputError(path + ": empty file, expected the cycles CSV header of `mpos record`");
  }
  const auto header = split_csv(strip_cr(line));
  const auto fixed = split_csv(telemetry::cycle_csv_header({"x"}));
  const std::size_t fixed_count = fixed.size() - 2;  // without ds_x, state_x
  for (std::size_t i = 0; i < fixed_count; ++i) {
    if (i >= header.size() || header[i].first != fixed[i].first) {
      const std::size_t column = i < header.size() ? header[i].second : line.size() + 1;
      throw InputError(locate(path, 1, column) + ": expected column '" + fixed[i].first +
                       "' of a cycles CSV (mpos record), found " +
                       (i < header.size() ? "'" + header[i].first + "'" : "the end of the line"));
    }
  }
  const std::size_t signal_fields = header.size() - fixed_count;
  const std::size_t signals = signal_fields / 2;
  for (std::size_t i = 0; i < signal_fields; ++i) {
    const auto& [name, column] = header[fixed_count + i];
    const bool is_ds = i < signals;
    const std::string want_prefix = is_ds ? "ds_" : "state_";
    const bool matches =
        signal_fields % 2 == 0 && name.rfind(want_prefix, 0) == 0 &&
        (is_ds || name.substr(6) == header[fixed_count + i - signals].first.substr(3));
    if (!matches) {
      throw InputError(locate(path, 1, column) + ": expected " +
                       (is_ds ? "a ds_<signal> column" : "the state_<signal> column of each ds_") +
                       ", found '" + name + "'");
    }
  }
  std::size_t line_no = 1;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++line_no;
    line = strip_cr(std::move(line));
    if (line.empty()) {
      continue;
    }
    const std::size_t n = split_csv(line).size();
    if (n != header.size()) {
      throw InputError(locate(path, line_no, 0) + ": " + std::to_string(n) +
                       " fields, the header has " + std::to_string(header.size()));
    }
    ++rows;
  }
  if (rows == 0) {
    throw InputError(path + ": no cycles (only the header): nothing to plot");
  }
}

void check_faults_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) {
    throw InputError(path + ": cannot read the fault events CSV");
  }
  if (strip_cr(line) != telemetry::fault_csv_header()) {
    throw InputError(locate(path, 1, 1) + ": expected the header '" +
                     telemetry::fault_csv_header() + "' of a faults CSV (mpos record --faults)");
  }
}

// Parses the trace and checks that the DOFs to plot move; returns what reading it warned of
// (no end line: it may be cut). Throws FileError or InputError.
std::vector<std::string> check_trace(const PlotArgs& args) {
  const Trace trace = read_trace(args.input);
  std::vector<std::size_t> dofs;
  if (args.dof.empty()) {
    for (std::size_t j = 0; j < trace.dofs.size(); ++j) {
      dofs.push_back(j);
    }
  } else {
    try {
      dofs = select_dofs(trace, args.dof);
    } catch (const std::invalid_argument& e) {
      throw InputError(args.input + ": --dof: " + e.what());
    }
  }
  bool any_moves = false;
  for (const std::size_t j : dofs) {
    const auto col = trace.r.col(static_cast<Eigen::Index>(j));
    const bool moves = trace.samples() > 1 && col.maxCoeff() > col.minCoeff();
    if (!args.dof.empty() && !moves) {
      throw InputError(args.input + ": DOF " + std::string(dof_name(trace.dofs[j])) +
                       " does not move in the trace: nothing to plot");
    }
    any_moves = any_moves || moves;
  }
  if (!any_moves) {
    throw InputError(args.input + ": no DOF moves in the trace: nothing to plot");
  }
  return trace.warnings;
}

// An output that is the same file as an input or as the other output would replace it (the PNG
// is renamed over --out; the script writes --meta). Throws InputError naming both.
void check_outputs_apart(const PlotArgs& args, bool is_trace) {
  std::vector<std::pair<std::string, std::string>> inputs{
      {is_trace ? "the trace" : "the cycles CSV", args.input}};
  if (!is_trace && !args.faults.empty()) {
    inputs.emplace_back("--faults", args.faults);
  }
  std::vector<std::pair<std::string, std::string>> outputs{{"--out", args.out}};
  if (!args.meta.empty()) {
    outputs.emplace_back("--meta", args.meta);
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [option, path] = outputs[i];
    std::vector<std::pair<std::string, std::string>> others = inputs;
    others.insert(others.end(), outputs.begin(), outputs.begin() + static_cast<std::ptrdiff_t>(i));
    for (const auto& [other, other_path] : others) {
      if (same_file(path, other_path)) {
        throw InputError(option + " " + path + " is the same file as " + other + " " + other_path +
                         ": writing it would replace that; choose another file");
      }
    }
  }
}

// Runs the interpreter on argv (no shell), MPLBACKEND=Agg; returns its exit status or throws.
int run_script(const std::vector<std::string>& argv_strings) {
  std::vector<std::string> env_strings{"MPLBACKEND=Agg"};
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::string_view(*e).rfind("MPLBACKEND=", 0) != 0) {
      env_strings.emplace_back(*e);
    }
  }
  std::vector<std::string> args = argv_strings;  // posix_spawn takes char* const*
  std::vector<char*> argv;
  std::vector<char*> envp;
  argv.reserve(args.size() + 1);
  envp.reserve(env_strings.size() + 1);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  for (std::string& e : env_strings) {
    envp.push_back(e.data());
  }
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data());
  if (rc != 0) {
    throw std::runtime_error("cannot run " + args[0] + ": " + std::strerror(rc) +
                             " (Debian: apt-get install python3-matplotlib; or set MPOS_PYTHON "
                             "to a python3 that has matplotlib)");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
  }
  if (WIFSIGNALED(status)) {
    throw std::runtime_error(args[0] + " " + args[1] + " was killed by signal " +
                             std::to_string(WTERMSIG(status)));
  }
  return WEXITSTATUS(status);
}

// True when `path` is a non-empty file starting with the PNG signature.
bool is_png(const fs::path& path, std::uintmax_t& size) {
  std::error_code ec;
  size = fs::file_size(path, ec);
  if (ec || size < kPngSignature.size()) {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::array<char, kPngSignature.size()> head{};
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && std::memcmp(head.data(), kPngSignature.data(), head.size()) == 0;
}

// The shortest text that reads back as `v` (to_string would print 1e-7 as 0.000000).
std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::to_string(v);
}

// Removes the temporary PNG unless released.
class TempPath {
 public:
  explicit TempPath(fs::path p) : path_(std::move(p)) {}
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  ~TempPath() {
    if (!released_) {
      std::error_code ignored;
      fs::remove(path_, ignored);
    }
  }
  const fs::path& path() const { return path_; }
  void release() { released_ = true; }

 private:
  fs::path path_;
  bool released_ = false;
};

void add_common_options(CLI::App* cmd, PlotArgs& args, const char* input_help) {
  cmd->add_option("input", args.input, input_help)->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args.out, "PNG file to write (written whole or not at all)")->required();
  cmd->add_option("--meta", args.meta,
                  "Also write what was plotted (panels, points per series) as JSON here");
  cmd->add_option("--title", args.title, "Figure title (default: from the file name)");
}

}  // namespace

CLI::App* add_plot_command(CLI::App& app, PlotArgs& args) {
  CLI::App* plot = app.add_subcommand(
      "plot", "Draw a training trace (paper Fig. 3) or a recorded run (Figs. 6-7) as a PNG.");
  plot->require_subcommand(1);
  plot->footer(
      "Needs python3 with matplotlib (Debian: python3-matplotlib; MPOS_PYTHON overrides the "
      "interpreter " MPOS_PYTHON3
      ", MPOS_PLOTS_DIR the directory of mpos_plot.py).\n"
      "Exit codes: 0 written; 2 bad input (malformed file, unknown DOF, nothing to plot, an "
      "output naming an input); "
      "1 the plot could not be made.");

  CLI::App* trace = plot->add_subcommand(
      "trace",
      "Fig. 3: each signal's deviation s - s0 against the moved DOF's deviation r - r0, one "
      "panel per moved DOF; forward (r increasing) and backward moves apart, so hysteresis "
      "shows.");
  add_common_options(trace, args, "Training trace (mpos-trace v1)");
  trace->add_option("--dof", args.dof,
                    "Only these DOFs' panels, e.g. X,Z (default: every moved DOF)");
  trace->callback([&args] { args.kind = PlotArgs::Kind::kTrace; });

  CLI::App* run = plot->add_subcommand(
      "run",
      "Figs. 6-7: the actuation per controlled DOF (±tolerance band) and the signal deviations "
      "Δs over time, from a cycles CSV of `mpos record`; state changes and faults marked.");
  add_common_options(run, args, "Cycles CSV written by `mpos record`");
  run->add_option("--tolerance-mm", args.tolerance_mm, "Tolerance band of X, Y, Z, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--tolerance-deg", args.tolerance_deg, "Tolerance band of A, B, C, deg")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--actuation", args.actuation,
                  "Top panel: dr (Δr = J^T Δs, what the stop criterion tests; with the band), "
                  "sent (the correction each answer carried) or offset (total correction)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dr", "sent", "offset"}));
  run->add_option("--dof", args.dof,
                  "DOFs to draw, e.g. X,Y,Z (default: those whose actuation is not all zero)");
  run->add_option("--faults", args.faults, "Fault events CSV (mpos record --faults) to mark")
      ->check(CLI::ExistingFile);
  run->callback([&args] { args.kind = PlotArgs::Kind::kRun; });
  return plot;
}

int run_plot(const PlotArgs& args) {
  const bool is_trace = args.kind == PlotArgs::Kind::kTrace;
  const std::string name = is_trace ? "mpos plot trace" : "mpos plot run";
  try {
    check_outputs_apart(args, is_trace);
    if (is_trace) {
      for (const std::string& w : check_trace(args)) {
        std::cerr << name << ": warning: " << w << "\n";
      }
    } else {
      check_cycles_csv(args.input);
      if (!args.faults.empty()) {
        check_faults_csv(args.faults);
      }
      if (!args.dof.empty()) {
        for (const std::string& d : split_list(args.dof)) {
          if (!dof_from_name(d)) {
            throw InputError("--dof: unknown DOF '" + d + "' (X, Y, Z, A, B, C)");
          }
        }
      }
    }
  } catch (const FileError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  const std::optional<fs::path> script = find_script();
  if (!script) {
    std::cerr << name << ": " << kScriptName
              << " not found (looked in $MPOS_PLOTS_DIR, plots/ next to mpos, " MPOS_PLOTS_DIR
                 ")\n";
    return kExitFailure;
  }
  const fs::path out(args.out);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::string temp_name(1, '.');  // (not "." + string: GCC 12 warns falsely, -Wrestrict)
  temp_name += out.filename().string();
  temp_name += ".tmp-" + std::to_string(::getpid()) + ".png";
  TempPath temp(dir / temp_name);

  std::vector<std::string> argv{python_interpreter(), script->string(), is_trace ? "trace" : "run",
                                args.input,           "--out",          temp.path().string()};
  const auto pass = [&argv](const char* option, const std::string& value) {
    if (!value.empty()) {
      argv.emplace_back(option);
      argv.push_back(value);
    }
  };
  pass("--meta", args.meta);
  pass("--title", args.title);
  pass("--dof", args.dof);
  if (!is_trace) {
    pass("--tolerance-mm", number_text(args.tolerance_mm));
    pass("--tolerance-deg", number_text(args.tolerance_deg));
    pass("--actuation", args.actuation);
    pass("--faults", args.faults);
  }

  int status = 0;
  try {
    status = run_script(argv);
  } catch (const std::runtime_error& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitFailure;
  }
  if (status == kScriptBadInput) {
    return kExitBadInput;  // the script said why
  }
  if (status == kScriptNoMatplotlib) {
    return kExitFailure;  // the script said which interpreter lacks matplotlib
  }
  if (status != 0) {
    std::cerr << name << ": " << kScriptName << " failed (exit " << status << ")\n";
    return kExitFailure;
  }
  std::uintmax_t size = 0;
  if (!is_png(temp.path(), size)) {
    std::cerr << name << ": " << kScriptName << " wrote no PNG (" << temp.path().string()
              << " is missing, empty or not a PNG)\n";
    return kExitFailure;
  }
  std::error_code ec;
  fs::rename(temp.path(), out, ec);
  if (ec) {
    std::cerr << name << ": cannot write " << args.out << ": " << ec.message() << "\n";
    return kExitFailure;
  }
  temp.release();
  std::cout << "Plot written to " << args.out << " (" << size << " bytes)\n";
  if (!args.meta.empty()) {
    std::cout << "What was plotted: " << args.meta << "\n";
  }
  return kExitOk;
}

}  // namespace mpos::cli
