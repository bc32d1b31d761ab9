#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "mpos/training/file_error.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {
namespace {

const std::string kGood =
    "# mpos-trace v1\n"
    "# dof: X,Y,Z\n"
    "# signals: s1,s2,s3,s4\n"
    "# nominal_r: 1000.0,0.0,800.0\n"
    "# nominal_s: 61.2,49.8,70.1,89.9\n"
    "# units: mm\n"
    "# a comment without a key\n"
    "t,X,Y,Z,s1,s2,s3,s4\n"
    "0.000,1000.0,0.0,800.0,61.21,49.80,70.09,89.91\n"
    "0.012,999.9,0.0,800.0,61.11,,nan,NaN\n";

// Parses `text` expecting a FileError at line:column whose message contains `what`.
void expect_error(const std::string& text, std::size_t line, std::size_t column,
                  const std::string& what) {
  try {
    parse_trace(text, "bad.csv");
    FAIL() << "accepted a malformed trace; expected: " << what;
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.csv:", 0), 0U) << e.what();
  }
}

// kGood with one line (1-based) replaced.
std::string with_line(std::size_t number, const std::string& replacement) {
  std::string out;
  std::size_t line = 1;
  std::size_t start = 0;
  while (start < kGood.size()) {
    const std::size_t end = kGood.find('\n', start);
    out += (line == number ? replacement : kGood.substr(start, end - start)) + "\n";
    start = end + 1;
    ++line;
  }
  return out;
}

TEST(TraceFile, ParsesMetadataHeaderAndRows) {
  const Trace t = parse_trace(kGood, "good.csv");
  ASSERT_EQ(t.dofs.size(), 3U);
  EXPECT_EQ(t.dofs[2], Dof::Z);
  EXPECT_EQ(t.signals, (std::vector<std::string>{"s1", "s2", "s3", "s4"}));
  EXPECT_DOUBLE_EQ(t.nominal_r[0], 1000.0);
  EXPECT_DOUBLE_EQ(t.nominal_s[3], 89.9);
  ASSERT_EQ(t.samples(), 2U);
  EXPECT_DOUBLE_EQ(t.t[1], 0.012);
  EXPECT_DOUBLE_EQ(t.r(1, 0), 999.9);
  EXPECT_DOUBLE_EQ(t.s(0, 2), 70.09);
  EXPECT_DOUBLE_EQ(t.s(1, 0), 61.11);
  EXPECT_TRUE(std::isnan(t.s(1, 1)));  // empty
  EXPECT_TRUE(std::isnan(t.s(1, 2)));  // nan
  EXPECT_TRUE(std::isnan(t.s(1, 3)));  // NaN
  ASSERT_EQ(t.metadata.size(), 1U);
  EXPECT_EQ(t.metadata[0].first, "units");
  EXPECT_EQ(t.metadata[0].second, "mm");
}

TEST(TraceFile, AcceptsWindowsLineEndingsAndCommentsAfterTheHeader) {
  std::string crlf;
  for (char c : kGood) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  }
  crlf += "# a late comment\r\n\r\n0.024,999.8,0,800,61.0,49.8,70.1,89.9\r\n";
  const Trace t = parse_trace(crlf, "crlf.csv");
  EXPECT_EQ(t.samples(), 3U);
  EXPECT_DOUBLE_EQ(t.r(2, 0), 999.8);
}

TEST(TraceFile, RoundTripIsLossless) {
  Trace t = parse_trace(kGood, "good.csv");
  t.r(0, 1) = 0.1 + 0.2;  // a value with no short decimal form
  t.s(0, 0) = 1.0 / 3.0;
  const Trace back = parse_trace(format_trace(t), "again.csv");
  EXPECT_EQ(back.dofs, t.dofs);
  EXPECT_EQ(back.signals, t.signals);
  EXPECT_EQ(back.metadata, t.metadata);
  EXPECT_EQ(back.r, t.r);
  EXPECT_EQ(back.t, t.t);
  for (Eigen::Index i = 0; i < t.s.size(); ++i) {
    const double a = t.s.data()[i];
    const double b = back.s.data()[i];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i;
  }
}

TEST(TraceFile, RejectsAWrongFirstLine) {
  expect_error("", 1, 1, "first line");
  expect_error(with_line(1, "# mpos-trace v2"), 1, 1, "# mpos-trace v1");
  expect_error("t,X\n", 1, 1, "first line");
}

TEST(TraceFile, RejectsMissingRequiredMetadata) {
  expect_error(with_line(3, "# just a comment"), 8, 0, "'# signals: ...'");
  expect_error(with_line(2, "#"), 8, 0, "'# dof: ...'");
  expect_error(with_line(5, ""), 8, 0, "'# nominal_s: ...'");
}

TEST(TraceFile, RejectsBadDofLists) {
  expect_error(with_line(2, "# dof: X,Q,Z"), 2, 10, "unknown DOF 'Q'");
  expect_error(with_line(2, "# dof: X,X,Z"), 2, 10, "listed twice");
}

TEST(TraceFile, RejectsBadSignalNames) {
  expect_error(with_line(3, "# signals: s1,s 2,s3,s4"), 3, 15, "[A-Za-z0-9_.-]+");
  expect_error(with_line(3, "# signals: s1,X,s3,s4"), 3, 15, "collide");
  expect_error(with_line(3, "# signals: s1,s1,s3,s4"), 3, 15, "listed twice");
}

TEST(TraceFile, RejectsBadNominalValues) {
  expect_error(with_line(4, "# nominal_r: 1000.0,0.0"), 4, 14, "2 values, expected 3");
  expect_error(with_line(5, "# nominal_s: 61.2,abc,70.1,89.9"), 5, 19, "finite number");
  expect_error(with_line(5, "# nominal_s: 61.2,nan,70.1,89.9"), 5, 19, "finite number");
}

TEST(TraceFile, RejectsADuplicateKey) {
  expect_error(with_line(6, "# dof: X"), 6, 3, "given twice");
}

TEST(TraceFile, RejectsAHeaderThatDoesNotMatchTheMetadata) {
  expect_error(with_line(8, "t,X,Y,Z,s1,s2,s4,s3"), 8, 15, "expected 's3'");
  expect_error(with_line(8, "t,X,Y,Z,s1,s2,s3"), 8, 0, "7 columns, expected 8");
  expect_error(with_line(8, "time,X,Y,Z,s1,s2,s3,s4"), 8, 1, "expected 't'");
  expect_error("# mpos-trace v1\n# dof: X\n# signals: a\n# nominal_r: 1\n# nominal_s: 2\n", 6, 0,
               "found the end of the file");
}

TEST(TraceFile, RejectsRowsWithTheWrongColumnCount) {
  expect_error(with_line(9, "0.000,1000.0,0.0,800.0,61.21,49.80,70.09"), 9, 41, "7 columns");
  expect_error(with_line(9, "0.000,1000.0,0.0,800.0,61.21,49.80,70.09,89.91,1"), 9, 48,
               "9 columns");
}

TEST(TraceFile, RejectsNumbersThatDoNotParse) {
  expect_error(with_line(9, "0.000,1000.0,0.0,800.0,61.21,4x9.80,70.09,89.91"), 9, 30,
               "column 's2': '4x9.80' is not a number");
  expect_error(with_line(9, "0.000,1000..0,0.0,800.0,61.21,49.80,70.09,89.91"), 9, 7, "column 'X'");
  expect_error(with_line(9, "0.000,1000.0,,800.0,61.21,49.80,70.09,89.91"), 9, 14,
               "column 'Y': '' is not a number");
  expect_error(with_line(9, "0.000,1e999,0.0,800.0,61.21,49.80,70.09,89.91"), 9, 7,
               "is not a number");
}

TEST(TraceFile, RejectsNonFiniteRobotCoordinatesAndTimes) {
  expect_error(with_line(9, "0.000,nan,0.0,800.0,61.21,49.80,70.09,89.91"), 9, 7,
               "column 'X': expected a finite number");
  expect_error(with_line(9, "0.000,1000.0,0.0,inf,61.21,49.80,70.09,89.91"), 9, 18,
               "column 'Z': expected a finite number");
  expect_error(with_line(9, "nan,1000.0,0.0,800.0,61.21,49.80,70.09,89.91"), 9, 1, "column 't'");
}

TEST(TraceFile, RejectsInfiniteSignals) {
  expect_error(with_line(9, "0.000,1000.0,0.0,800.0,61.21,-inf,70.09,89.91"), 9, 30,
               "write an invalid sample as nan");
}

TEST(TraceFile, ReadReportsAMissingFile) {
  try {
    read_trace("/nonexistent/trace.csv");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/trace.csv: cannot open"), std::string::npos)
        << e.what();
  }
}

TEST(TraceFile, WriteIsAtomicAndLeavesNoTemporaryFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mpos_trace_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "t.csv";
  const Trace t = parse_trace(kGood, "good.csv");
  write_trace(path, t);
  EXPECT_EQ(read_trace(path).samples(), 2U);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
  }
  EXPECT_EQ(files, 1U);
  // A write that fails leaves the old file as it was.
  Trace broken = t;
  broken.r(0, 0) = std::nan("");
  EXPECT_THROW(write_trace(path, broken), std::invalid_argument);
  EXPECT_EQ(read_trace(path).r(0, 0), 1000.0);
  EXPECT_THROW(write_trace(dir / "missing" / "t.csv", t), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// kGood's data rows are lines 9 and 10; line 11 is where the end line goes.
const std::string kEnd = "# end: 2 rows\n";

TEST(TraceFile, RejectsAByteOrderMarkNamingIt) {
  expect_error("\xEF\xBB\xBF" + kGood, 1, 1, "UTF-8 byte-order mark: save the file without BOM");
  expect_error(std::string("\xFF\xFE#\0", 4), 1, 1, "UTF-16 byte-order mark");
}

TEST(TraceFile, RejectsANulByteNamingLineAndColumn) {
  std::string in_row = kGood + kEnd;
  in_row[in_row.find("61.21") + 2] = '\0';  // line 9, column 26
  expect_error(in_row, 9, 26, "NUL byte");
  // In a comment, where the parser would not look at the characters.
  expect_error(with_line(7, std::string("# a comment\0", 12)) + kEnd, 7, 12, "NUL byte");
  // A file that ends in zeros (as some file systems leave one after a crash).
  expect_error(kGood + std::string(4, '\0'), 11, 1, "NUL byte");
}

TEST(TraceFile, WriterEndsTheTraceWithItsRowCount) {
  const std::string text = format_trace(parse_trace(kGood + kEnd, "good.csv"));
  ASSERT_GE(text.size(), kEnd.size());
  EXPECT_EQ(text.substr(text.size() - kEnd.size()), kEnd);
  EXPECT_EQ(text.find("# end:"), text.size() - kEnd.size());
  EXPECT_EQ(parse_trace(text, "again.csv").samples(), 2U);
}

TEST(TraceFile, RejectsAnEndLineThatDisagreesWithTheRows) {
  expect_error(kGood + "# end: 3 rows\n", 11, 8, "the end line says 3 rows, but the trace has 2");
  expect_error(kGood + "# end: 0 rows\n", 11, 8, "says 0 rows");
  // Rows lost from the middle of a file whose end line survived.
  expect_error(with_line(9, "# (row lost)") + kEnd, 11, 8, "says 2 rows, but the trace has 1");
}

TEST(TraceFile, RejectsAMalformedOrCutEndLine) {
  expect_error(kGood + "# end: 2", 11, 1, "expected '# end: 2 rows'");
  expect_error(kGood + "# end: 2 ro\n", 11, 1, "the end line is incomplete or malformed");
  expect_error(kGood + "# end: two rows\n", 11, 1, "expected '# end: 2 rows'");
  expect_error(kGood + "# end: -2 rows\n", 11, 1, "expected '# end: 2 rows'");
  expect_error(kGood + "# end: 99999999999999999999999 rows\n", 11, 1, "malformed");
}

TEST(TraceFile, RejectsAnythingAfterTheEndLine) {
  expect_error(kGood + kEnd + "0.024,999.8,0,800,61.0,49.8,70.1,89.9\n", 12, 1,
               "nothing may follow the end line (line 11)");
  expect_error(kGood + kEnd + "# a comment\n", 12, 1, "nothing may follow the end line");
  expect_error(kGood + kEnd + "\n", 12, 1, "nothing may follow the end line");
  expect_error(kGood + kEnd + kEnd, 12, 1, "nothing may follow the end line");
}

TEST(TraceFile, RejectsTheEndLineBeforeTheHeader) {
  expect_error(with_line(6, "# end: 2 rows") + kEnd, 6, 3, "'end' is not a metadata key");
}

TEST(TraceFile, AcceptsTheEndLineWithOrWithoutItsNewlineAndWithCrLf) {
  EXPECT_EQ(parse_trace(kGood + kEnd, "good.csv").samples(), 2U);
  EXPECT_EQ(parse_trace(kGood + "# end: 2 rows", "good.csv").samples(), 2U);
  EXPECT_EQ(parse_trace(kGood + "# end: 2 rows\r\n", "good.csv").samples(), 2U);
  // Comments and blank lines between the rows and the end line are not rows.
  EXPECT_EQ(parse_trace(kGood + "# late\n\n" + kEnd, "good.csv").samples(), 2U);
}

TEST(TraceFile, WarnsWithoutTheEndLineThatTheFileMayBeCut) {
  const Trace t = parse_trace(kGood, "old.csv");
  EXPECT_EQ(t.samples(), 2U);
  ASSERT_EQ(t.warnings.size(), 1U);
  EXPECT_EQ(t.warnings[0],
            "old.csv: no end line ('# end: N rows'): the file may be cut short (2 data rows read, "
            "up to line 10); traces written by mpos end with one");
  EXPECT_TRUE(parse_trace(kGood + kEnd, "good.csv").warnings.empty());
  // The warning is not written back; the written trace has its end line instead.
  EXPECT_TRUE(parse_trace(format_trace(t), "again.csv").warnings.empty());
}

TEST(TraceFile, WriteRejectsEndAsAMetadataKey) {
  Trace t = parse_trace(kGood + kEnd, "good.csv");
  t.metadata.emplace_back("end", "2 rows");
  EXPECT_THROW(format_trace(t), std::invalid_argument);
}

TEST(TraceFile, WriteRejectsInfiniteSignals) {
  Trace t = parse_trace(kGood, "good.csv");
  t.s(0, 0) = INFINITY;
  EXPECT_THROW(format_trace(t), std::invalid_argument);
}

}  // namespace
}  // namespace mpos
