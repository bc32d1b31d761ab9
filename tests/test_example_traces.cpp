// The shipped example traces solve as the foundation issue and the paper say they should.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "mpos/training/file_error.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {
namespace {

const std::string kExamples = std::string(MPOS_SOURCE_DIR) + "/training/examples/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The example's text up to and with its header row, then its first `rows` data rows, as a
// copy cut at a row boundary would be.
std::string first_rows(const std::string& text, std::size_t rows) {
  std::size_t pos = text.find("\nt,");
  pos = text.find('\n', pos + 1) + 1;  // after the header row
  for (std::size_t i = 0; i < rows; ++i) {
    pos = text.find('\n', pos) + 1;
  }
  return text.substr(0, pos);
}

bool has_warning(const Solution& s, const std::string& text) {
  for (const std::string& w : s.warnings) {
    if (w.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(ExampleTraces, XyzIsWellObservable) {
  const Trace trace = read_trace(kExamples + "xyz.trace.csv");
  EXPECT_EQ(trace.samples(), 2750U);  // k of the paper's example
  const Solution s = solve(trace);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_GT(s.r2[j], 0.99) << j;
  }
  EXPECT_TRUE(s.all_observable());
  EXPECT_EQ(s.rank, 4U);
  // Paper eq. 9–10: X from signal 3, Z from signal 2, Y from signals 1 and 4 with the quieter
  // signal 4 weighted more.
  EXPECT_GT(s.jacobian(2, 0), 0.9);
  EXPECT_GT(s.jacobian(1, 2), 0.9);
  EXPECT_GT(s.jacobian(3, 1), s.jacobian(0, 1));
  EXPECT_NEAR(s.jacobian(0, 1) + s.jacobian(3, 1), 1.0, 0.05);
}

TEST(ExampleTraces, WithoutSignalFourYComesFromSignalOne) {
  SolveOptions drop4;
  drop4.signal_columns = {0, 1, 2};
  const Solution s = solve(read_trace(kExamples + "xyz.trace.csv"), drop4);
  EXPECT_GT(s.jacobian(0, 1), 0.95);  // eq. 9: Y ≈ signal 1
  EXPECT_NEAR(s.jacobian(0, 0), 0.1, 0.03);
  EXPECT_GT(s.r2.minCoeff(), 0.99);
}

TEST(ExampleTraces, RotationAboutYIsFlagged) {
  const Solution s = solve(read_trace(kExamples + "xyzb.trace.csv"));
  ASSERT_EQ(s.dofs.size(), 4U);
  EXPECT_EQ(s.dofs[3], Dof::B);
  EXPECT_TRUE(s.dof_figures[3].poorly_observable);
  EXPECT_LT(s.r2[3], 0.5);  // the paper got 0.053
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_GT(s.r2[j], 0.99) << j;
    EXPECT_FALSE(s.dof_figures[static_cast<std::size_t>(j)].poorly_observable);
  }
}

TEST(ExampleTraces, EndWithTheirRowCount) {
  const std::string xyz = read_text(kExamples + "xyz.trace.csv");
  const std::string xyzb = read_text(kExamples + "xyzb.trace.csv");
  const std::string xyz_end = "\n# end: 2750 rows\n";
  const std::string xyzb_end = "\n# end: 3666 rows\n";
  ASSERT_GT(xyz.size(), xyz_end.size());
  ASSERT_GT(xyzb.size(), xyzb_end.size());
  EXPECT_EQ(xyz.substr(xyz.size() - xyz_end.size()), xyz_end);
  EXPECT_EQ(xyzb.substr(xyzb.size() - xyzb_end.size()), xyzb_end);
}

// The reproduction: a copy of xyz.trace.csv cut after 1856 of its 2750 rows solved
// without a word, to a visibly wrong J.
TEST(ExampleTraces, ACutCopySolvesWithAWarningThatItMayBeCut) {
  const std::string text = read_text(kExamples + "xyz.trace.csv");
  const std::string at_row = first_rows(text, 1856);
  const Trace cut = parse_trace(at_row, "cut.csv");
  EXPECT_EQ(cut.samples(), 1856U);
  const Solution s = solve(cut);
  EXPECT_TRUE(has_warning(s, "cut.csv: no end line")) << s.warnings.size();
  EXPECT_TRUE(has_warning(s, "may be cut short"));
  EXPECT_TRUE(has_warning(s, "1856 data rows"));

  // Cut inside the last field of row 1857: still a number, so still a row.
  std::string in_field = first_rows(text, 1857);
  in_field.resize(in_field.size() - 3);  // the newline and the last two digits
  ASSERT_GT(in_field.rfind(','), at_row.size());
  const Solution s2 = solve(parse_trace(in_field, "cut2.csv"));
  EXPECT_TRUE(has_warning(s2, "cut2.csv: no end line")) << s2.warnings.size();
}

TEST(ExampleTraces, ACutCopyWhoseEndLineSurvivedIsRejectedWithBothCounts) {
  const std::string text = read_text(kExamples + "xyz.trace.csv");
  try {
    parse_trace(first_rows(text, 1856) + "# end: 2750 rows\n", "cut.csv");
    FAIL() << "accepted 1856 rows under an end line of 2750";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("says 2750 rows, but the trace has 1856"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mpos
