// `mpos plot trace` and `mpos plot run`: the PNG is there and is a PNG of some size, and the
// script was given all the data (its --meta sidecar counts the points of every series, which
// is compared with counts made here from the input); malformed inputs exit 2 naming file:line
// (the script reads its inputs itself); outputs appear whole or not at all.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "mpos/telemetry/record_csv.hpp"
#include "mpos/telemetry/records.hpp"
#include "mpos/training/trace.hpp"

namespace mpos::cli::testing {
namespace {

using nlohmann::json;
using telemetry::CycleRecord;

constexpr std::uintmax_t kMinPngBytes = 8192;  // a plot with data, not a blank canvas

const fs::path kExamples = fs::path(MPOS_SOURCE_DIR) / "training" / "examples";

// Data rows of a trace file, counted as text: not '#', not blank, minus the header.
std::size_t trace_rows_as_text(const fs::path& path) {
  std::size_t n = 0;
  for (const std::string& line : read_lines(path)) {
    if (!line.empty() && line[0] != '#') {
      ++n;
    }
  }
  return n - 1;
}

void expect_png(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  EXPECT_TRUE(has_png_signature(png));
  EXPECT_GT(fs::file_size(png), kMinPngBytes);
}

// The documented rule: a row is in DOF j's forward (backward) move when r_j grew (fell) since
// the previous row; a series counts the rows whose signal sample is finite.
void expect_trace_meta(const fs::path& trace_path, const json& meta) {
  const Trace trace = read_trace(trace_path);
  EXPECT_EQ(meta.at("rows").get<std::size_t>(), trace_rows_as_text(trace_path));
  EXPECT_EQ(meta.at("rows").get<std::size_t>(), trace.samples());
  std::size_t panel = 0;
  for (std::size_t j = 0; j < trace.dofs.size(); ++j) {
    std::vector<int> dir(trace.samples(), 0);
    std::size_t forward = 0;
    std::size_t backward = 0;
    for (std::size_t i = 1; i < trace.samples(); ++i) {
      const double step = trace.r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) -
                          trace.r(static_cast<Eigen::Index>(i - 1), static_cast<Eigen::Index>(j));
      dir[i] = step > 0 ? 1 : (step < 0 ? -1 : 0);
      forward += step > 0 ? 1U : 0U;
      backward += step < 0 ? 1U : 0U;
    }
    if (forward + backward == 0) {
      continue;
    }
    ASSERT_LT(panel, meta.at("panels").size());
    const json& p = meta.at("panels")[panel++];
    const std::string name(dof_name(trace.dofs[j]));
    SCOPED_TRACE("DOF " + name);
    EXPECT_EQ(p.at("dof"), name);
    EXPECT_EQ(p.at("forward_rows").get<std::size_t>(), forward);
    EXPECT_EQ(p.at("backward_rows").get<std::size_t>(), backward);
    EXPECT_GT(forward, 100U);
    EXPECT_GT(backward, 100U);
    ASSERT_EQ(p.at("series").size(), trace.signals.size());
    for (std::size_t k = 0; k < trace.signals.size(); ++k) {
      std::size_t f = 0;
      std::size_t b = 0;
      for (std::size_t i = 0; i < trace.samples(); ++i) {
        if (std::isfinite(trace.s(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)))) {
          f += dir[i] > 0 ? 1U : 0U;
          b += dir[i] < 0 ? 1U : 0U;
        }
      }
      const json& s = p.at("series")[k];
      EXPECT_EQ(s.at("signal"), trace.signals[k]);
      EXPECT_EQ(s.at("forward").get<std::size_t>(), f);
      EXPECT_EQ(s.at("backward").get<std::size_t>(), b);
    }
  }
  EXPECT_EQ(panel, meta.at("panels").size());
}

TEST(PlotTrace, XyzTraceGivesAPngOfEveryRow) {
  const TempDir dir;
  const fs::path trace = kExamples / "xyz.trace.csv";
  const RunResult r =
      run_mpos({"plot", "trace", trace.string(), "--out", (dir / "fig3.png").string(), "--meta",
                (dir / "fig3.json").string()},
               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Plot written to " + (dir / "fig3.png").string()), std::string::npos)
      << r.out;
  expect_png(dir / "fig3.png");
  const json meta = json::parse(read_text(dir / "fig3.json"));
  EXPECT_EQ(meta.at("kind"), "trace");
  EXPECT_EQ(meta.at("panels").size(), 3U);
  expect_trace_meta(trace, meta);
  EXPECT_EQ(meta.at("rows").get<std::size_t>(), 2750U);  // the paper's k
  EXPECT_TRUE(hidden_files(dir.path()).empty());
}

TEST(PlotTrace, XyzbTraceHasAPanelForEachMovedDof) {
  const TempDir dir;
  const fs::path trace = kExamples / "xyzb.trace.csv";
  const RunResult r = run_mpos({"plot", "trace", trace.string(), "--out", (dir / "b.png").string(),
                                "--meta", (dir / "b.json").string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_png(dir / "b.png");
  const json meta = json::parse(read_text(dir / "b.json"));
  std::vector<std::string> dofs;
  for (const json& p : meta.at("panels")) {
    dofs.push_back(p.at("dof"));
  }
  EXPECT_EQ(dofs, (std::vector<std::string>{"X", "Y", "Z", "B"}));
  EXPECT_EQ(meta.at("panels")[3].at("unit"), "deg");
  expect_trace_meta(trace, meta);
}

TEST(PlotTrace, BrokenTraceExits2NamingFileAndLine) {
  const TempDir dir;
  const fs::path broken = dir / "broken.trace.csv";
  // Line 9 has a word where a number belongs.
  write_text(broken,
             "# mpos-trace v1\n# dof: X\n# signals: s1,s2\n# nominal_r: 0\n# nominal_s: 1,2\n"
             "t,X,s1,s2\n0,0,1,2\n0.01,0.1,1.1,2\n0.02,0.2,oops,2\n");
  const RunResult r =
      run_mpos({"plot", "trace", broken.string(), "--out", (dir / "x.png").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(broken.string() + ":9:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// The script reads the trace by the trace format's rules: the end line's count, CSV quotes.
TEST(PlotTrace, AnEndLineThatDisagreesOrBadQuotingExits2NamingLineAndColumn) {
  const TempDir dir;
  const std::string head =
      "# mpos-trace v1\n# dof: X\n# signals: s1,s2\n# nominal_r: 0\n# nominal_s: 1,2\n"
      "t,X,s1,s2\n0,0,1,2\n0.01,0.1,\"1.1\",2\n";
  write_text(dir / "end.csv", head + "# end: 3 rows\n");
  RunResult r = run_mpos(
      {"plot", "trace", (dir / "end.csv").string(), "--out", (dir / "x.png").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "end.csv").string() +
                       ":9:8: the end line says 3 rows, but the trace has 2 data rows"),
            std::string::npos)
      << r.err;
  write_text(dir / "quote.csv", head + "0.02,0.2,1\"2,2\n");
  r = run_mpos({"plot", "trace", (dir / "quote.csv").string(), "--out", (dir / "x.png").string()},
               dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "quote.csv").string() + ":9:11: a quote inside an unquoted field"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_TRUE(hidden_files(dir.path()).empty());
  // Quoted numbers are numbers: with a right end line the same trace plots.
  write_text(dir / "ok.csv", head + "0.02,0.2,1.2,2\n# end: 3 rows\n");
  r = run_mpos({"plot", "trace", (dir / "ok.csv").string(), "--out", (dir / "x.png").string()},
               dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(PlotTrace, UnknownDofExits2) {
  const TempDir dir;
  const RunResult r = run_mpos({"plot", "trace", (kExamples / "xyz.trace.csv").string(), "--out",
                                (dir / "x.png").string(), "--dof", "B"},
                               dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find('B'), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// An output that names the input (or another output) would be renamed or written over it.
TEST(PlotTrace, AnOutputNamingTheInputExits2AndLeavesItAlone) {
  const TempDir dir;
  const fs::path trace = dir / "own.trace.csv";
  fs::copy_file(kExamples / "xyz.trace.csv", trace);
  const std::string before = read_text(trace);
  for (const std::vector<std::string>& outputs :
       {std::vector<std::string>{"--out", trace.string()},
        std::vector<std::string>{"--out", (dir / "." / "own.trace.csv").string()},
        std::vector<std::string>{"--out", (dir / "x.png").string(), "--meta", trace.string()},
        std::vector<std::string>{"--out", (dir / "x.png").string(), "--meta",
                                 (dir / "x.png").string()}}) {
    std::vector<std::string> args{"plot", "trace", trace.string()};
    args.insert(args.end(), outputs.begin(), outputs.end());
    const RunResult r = run_mpos(args, dir.path());
    EXPECT_EQ(r.code, 2) << outputs[1] << " " << outputs.back() << ": " << r.err;
    EXPECT_NE(r.err.find("is the same file as"), std::string::npos) << r.err;
    EXPECT_EQ(read_text(trace), before);
    EXPECT_FALSE(fs::exists(dir / "x.png"));
  }
}

// A copy cut at a row boundary plots, but says it may be cut.
TEST(PlotTrace, ACutTraceIsPlottedWithAWarning) {
  const TempDir dir;
  const std::string text = read_text(kExamples / "xyz.trace.csv");
  std::size_t pos = text.find("\nt,") + 1;
  for (int i = 0; i < 1857; ++i) {  // the header row and 1856 data rows
    pos = text.find('\n', pos) + 1;
  }
  write_text(dir / "cut.csv", text.substr(0, pos));
  const RunResult r =
      run_mpos({"plot", "trace", (dir / "cut.csv").string(), "--out", (dir / "cut.png").string()},
               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.err.find("mpos plot trace: warning: " + (dir / "cut.csv").string() +
                 ": no end line ('# end: N rows'): the file may be cut short (1856 data rows"),
      std::string::npos)
      << r.err;
}

// A positioning run as mposd would record it: idle, positioning with Δr decaying to within
// tolerance, done, then a signal fault with s3 invalid.
struct RunFixture {
  static constexpr std::uint64_t kRows = 500;
  static constexpr std::uint64_t kFaultFrom = 480;
  std::vector<CycleRecord> cycles;
  telemetry::FaultRecord fault;

  RunFixture() {
    for (std::uint64_t i = 0; i < kRows; ++i) {
      CycleRecord c;
      c.ipoc = 70'000 + i;
      c.t_ns = 2'000'000'000 + static_cast<std::int64_t>(i) * 4'000'000;
      c.packet_received_ns = c.t_ns - 100'000;
      c.answer_sent_ns = c.t_ns + 30'000;
      c.signals = 3;
      const double decay = i < 20 ? 1.0 : std::exp(-static_cast<double>(i - 20) / 60.0);
      for (std::size_t j = 0; j < 3; ++j) {
        c.delta_r[j] = (0.4 - 0.25 * static_cast<double>(j)) * decay;
        c.correction_sent[j] = 0.2 * c.delta_r[j];
        c.offset[j] = 0.4 - c.delta_r[j];
      }
      for (std::size_t k = 0; k < 3; ++k) {
        c.delta_s[k] = (0.3 * static_cast<double>(k) - 0.35) * decay + 1e-4 * std::sin(i);
      }
      const bool faulted = i >= kFaultFrom;
      c.validity[2] = faulted ? 2 : 0;
      c.state = i < 20 ? 0 : (i < 400 ? 1 : (faulted ? 4 : 3));
      c.fault = faulted ? 2 : 0;
      cycles.push_back(c);
    }
    fault.daemon = "cli-test";
    fault.t_ns = cycles[kFaultFrom].t_ns;
    fault.ipoc = cycles[kFaultFrom].ipoc;
    fault.code = 2;
    fault.detail = 2;
    fault.text = "signal s3 invalid: timeout";
  }

  void write(const fs::path& cycles_csv, const fs::path& faults_csv) const {
    std::ofstream out(cycles_csv);
    telemetry::CycleCsvWriter writer(out, {"s1", "s2", "s3"});
    for (const CycleRecord& c : cycles) {
      writer.write(c);
    }
    std::ofstream fout(faults_csv);
    telemetry::FaultCsvWriter faults(fout);
    faults.write(fault);
  }
};

TEST(PlotRun, RecordedCsvGivesAPngOfEveryCycle) {
  const TempDir dir;
  const RunFixture run;
  run.write(dir / "cycles.csv", dir / "faults.csv");
  const RunResult r =
      run_mpos({"plot", "run", (dir / "cycles.csv").string(), "--out", (dir / "run.png").string(),
                "--meta", (dir / "run.json").string(), "--tolerance-mm", "0.01", "--faults",
                (dir / "faults.csv").string()},
               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Plot written to"), std::string::npos) << r.out;
  expect_png(dir / "run.png");
  const json meta = json::parse(read_text(dir / "run.json"));
  EXPECT_EQ(meta.at("kind"), "run");
  EXPECT_EQ(meta.at("rows").get<std::uint64_t>(), RunFixture::kRows);
  EXPECT_DOUBLE_EQ(meta.at("tolerance_mm").get<double>(), 0.01);
  // X, Y, Z move; A, B, C are all zero, so they are not drawn.
  EXPECT_EQ(meta.at("dofs"),
            (json{{"X", RunFixture::kRows}, {"Y", RunFixture::kRows}, {"Z", RunFixture::kRows}}));
  // s3 is invalid while faulted: those samples are left out.
  EXPECT_EQ(
      meta.at("signals"),
      (json{{"s1", RunFixture::kRows}, {"s2", RunFixture::kRows}, {"s3", RunFixture::kFaultFrom}}));
  EXPECT_EQ(meta.at("state_changes").get<int>(), 3);  // idle→positioning→done→fault
  EXPECT_EQ(meta.at("fault_markers").get<int>(), 1);
  EXPECT_EQ(meta.at("fault_events").get<int>(), 1);
  EXPECT_TRUE(hidden_files(dir.path()).empty());
}

TEST(PlotRun, WrongHeaderExits2NamingLineAndColumn) {
  const TempDir dir;
  const RunFixture run;
  run.write(dir / "cycles.csv", dir / "faults.csv");
  std::string text = read_text(dir / "cycles.csv");
  text.replace(text.find("t_ns"), 4, "time");
  write_text(dir / "bad.csv", text);
  const RunResult r = run_mpos(
      {"plot", "run", (dir / "bad.csv").string(), "--out", (dir / "x.png").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "bad.csv").string() + ":1:6: expected column 't_ns'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(PlotRun, ShortRowExits2NamingTheLine) {
  const TempDir dir;
  const RunFixture run;
  run.write(dir / "cycles.csv", dir / "faults.csv");
  std::vector<std::string> lines = read_lines(dir / "cycles.csv");
  lines[3] = lines[3].substr(0, lines[3].rfind(','));
  std::string text;
  for (const std::string& l : lines) {
    text += l + "\n";
  }
  write_text(dir / "short.csv", text);
  const RunResult r = run_mpos(
      {"plot", "run", (dir / "short.csv").string(), "--out", (dir / "x.png").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "short.csv").string() + ":4: "), std::string::npos) << r.err;
}

// '#' lines are comments, a `# end: N rows` trailer must count the rows; a value that is not a
// number is named with its line and column.
TEST(PlotRun, CommentsAndAnEndTrailerAreReadAndBadValuesNamed) {
  const TempDir dir;
  const RunFixture run;
  run.write(dir / "cycles.csv", dir / "faults.csv");
  const std::string text = read_text(dir / "cycles.csv");
  write_text(dir / "commented.csv", "# recorded by a test\n" + text +
                                        "# end: " + std::to_string(RunFixture::kRows) + " rows\n");
  RunResult r = run_mpos({"plot", "run", (dir / "commented.csv").string(), "--out",
                          (dir / "x.png").string(), "--meta", (dir / "x.json").string()},
                         dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(read_text(dir / "x.json")).at("rows").get<std::uint64_t>(),
            RunFixture::kRows);

  write_text(dir / "miscounted.csv", text + "# end: 7 rows\n");
  r = run_mpos(
      {"plot", "run", (dir / "miscounted.csv").string(), "--out", (dir / "y.png").string()},
      dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the end line says 7 rows, but the file has 500 data rows"),
            std::string::npos)
      << r.err;

  std::vector<std::string> lines = read_lines(dir / "cycles.csv");
  const std::size_t dr_x = lines[5].find(',', lines[5].find(',', 0) + 1);  // after t_ns
  lines[5].replace(0, dr_x, "70004,abc");
  std::string bad;
  for (const std::string& l : lines) {
    bad += l + "\n";
  }
  write_text(dir / "bad.csv", bad);
  r = run_mpos({"plot", "run", (dir / "bad.csv").string(), "--out", (dir / "y.png").string()},
               dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "bad.csv").string() + ":6:7: column 't_ns': 'abc' is not an integer"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "y.png"));
  EXPECT_TRUE(hidden_files(dir.path()).empty());
}

TEST(PlotRun, AnOutputNamingAnInputExits2AndLeavesItAlone) {
  const TempDir dir;
  const RunFixture run;
  run.write(dir / "cycles.csv", dir / "faults.csv");
  const std::string cycles = read_text(dir / "cycles.csv");
  const std::string faults = read_text(dir / "faults.csv");
  for (const std::vector<std::string>& outputs :
       {std::vector<std::string>{"--out", (dir / "cycles.csv").string()},
        std::vector<std::string>{"--out", (dir / "faults.csv").string()},
        std::vector<std::string>{"--out", (dir / "x.png").string(), "--meta",
                                 (dir / "faults.csv").string()}}) {
    std::vector<std::string> args{"plot", "run", (dir / "cycles.csv").string(), "--faults",
                                  (dir / "faults.csv").string()};
    args.insert(args.end(), outputs.begin(), outputs.end());
    const RunResult r = run_mpos(args, dir.path());
    EXPECT_EQ(r.code, 2) << outputs.back() << ": " << r.err;
    EXPECT_NE(r.err.find("is the same file as"), std::string::npos) << r.err;
    EXPECT_EQ(read_text(dir / "cycles.csv"), cycles);
    EXPECT_EQ(read_text(dir / "faults.csv"), faults);
  }
}

TEST(PlotRun, HeaderOnlyExits2) {
  const TempDir dir;
  write_text(dir / "empty.csv", telemetry::cycle_csv_header({"s1"}) + "\n");
  const RunResult r = run_mpos(
      {"plot", "run", (dir / "empty.csv").string(), "--out", (dir / "x.png").string()}, dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no cycles"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mpos::cli::testing
