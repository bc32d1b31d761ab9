#pragma once
// A training trace (paper 4.2): tuples of robot pose and sensor signals recorded while the robot
// moves along each DOF, and the file format that carries it, `mpos-trace v1`:
//
//   # mpos-trace v1
//   # dof: X,Y,Z
//   # signals: s1,s2,s3,s4
//   # nominal_r: 1000.0,0.0,800.0
//   # nominal_s: 61.2,49.8,70.1,89.9
//   t,X,Y,Z,s1,s2,s3,s4
//   0.000,1000.0,0.0,800.0,61.21,49.80,70.09,89.91
//   # end: 1 rows
//
// Lines starting with '#' before the header row are metadata (`key: value`) or comments; after
// it they are comments. Data rows hold absolute values; an invalid signal sample is `nan` or
// empty. The last line, `# end: N rows` (N the number of data rows), tells a complete file from
// a cut one: one whose N disagrees is rejected, nothing may follow it but its newline, and a
// file without it (older or hand-made) is read with a warning that it may be cut. The format is
// plain CSV with '#' comments, read and written by mpos's one CSV reader and writer (csv.hpp:
// RFC 4180 quotes, numbers in their shortest exact form), so pandas.read_csv (comment='#'),
// numpy.genfromtxt (of the lines that are not '#' comments: the README's line, tested by
// tests/cli/test_readme_numpy.py) and spreadsheets read it as they are.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mpos/hal/dof.hpp"

namespace mpos {

inline constexpr const char* kTraceMagic = "# mpos-trace v1";

struct Trace {
  std::vector<Dof> dofs;             // m, in file order
  std::vector<std::string> signals;  // n, in file order
  Eigen::VectorXd nominal_r;         // r0 (m)
  Eigen::VectorXd nominal_s;         // s0 (n)
  // Keys other than the four required ones, in file order (units, cycle, date, config, ...).
  std::vector<std::pair<std::string, std::string>> metadata;
  Eigen::VectorXd t;  // k sample times, seconds
  Eigen::MatrixXd r;  // k x m absolute robot coordinates (always finite)
  Eigen::MatrixXd s;  // k x n absolute signal values; NaN marks an invalid sample
  // What reading the file found questionable without rejecting it (no end line: it may be cut),
  // each naming the file, for the caller to show. Not written back; solve() passes them on.
  std::vector<std::string> warnings;

  std::size_t samples() const { return static_cast<std::size_t>(t.size()); }
};

// True for names made of [A-Za-z0-9_.-]+, the rule for signal names.
bool is_valid_signal_name(std::string_view name);

// Parses the text of a trace. `source` names it in errors and warnings. Throws FileError with
// line and column (also for a byte-order mark or a NUL byte); Trace::warnings says the rest.
Trace parse_trace(std::string_view text, const std::string& source);

// Reads and parses a trace file. Throws FileError (also for a file that cannot be opened).
Trace read_trace(const std::filesystem::path& path);

// Formats a trace, ending with its `# end: N rows` line; numbers are written in their shortest
// exact form, so a re-read is lossless.
std::string format_trace(const Trace& trace);

// Checks the trace for internal consistency (sizes, names), then writes it atomically.
void write_trace(const std::filesystem::path& path, const Trace& trace);

}  // namespace mpos
