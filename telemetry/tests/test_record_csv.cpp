// The CSV files of `mpos record`: header, fixed column order, exact numbers, quoting; read back
// with mpos's one CSV reader (training/csv.hpp).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "mpos/telemetry/record_csv.hpp"
#include "mpos/training/csv.hpp"
#include "mpos/training/number_text.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

std::vector<std::string> split(const std::string& line) {
  csv::Reader reader(line, "line");
  EXPECT_TRUE(reader.next_line());
  std::vector<std::string> out;
  for (const csv::Field& f : reader.fields()) {
    out.emplace_back(f.text);
  }
  return out;
}

double parse_double(const std::string& s) { return parse_number(s).value_or(-999.0); }

TEST(TelemetryCsv, CycleHeaderHasTheDocumentedColumns) {
  const std::vector<std::string> h = split(cycle_csv_header({"laser", "cam"}));
  const std::vector<std::string> expected{"ipoc",           "t_ns",        "packet_received_ns",
                                          "answer_sent_ns", "state",       "fault",
                                          "model_variant",  "signals",     "dr_X",
                                          "dr_Y",           "dr_Z",        "dr_A",
                                          "dr_B",           "dr_C",        "sent_X",
                                          "sent_Y",         "sent_Z",      "sent_A",
                                          "sent_B",         "sent_C",      "offset_X",
                                          "offset_Y",       "offset_Z",    "offset_A",
                                          "offset_B",       "offset_C",    "ds_laser",
                                          "ds_cam",         "state_laser", "state_cam"};
  EXPECT_EQ(h, expected);
  // Without names: s0 … s63.
  const std::vector<std::string> d = split(cycle_csv_header({}));
  ASSERT_EQ(d.size(), 26U + 2 * kMaxSignals);
  EXPECT_EQ(d[26], "ds_s0");
  EXPECT_EQ(d[26 + 63], "ds_s63");
  EXPECT_EQ(d[26 + 64], "state_s0");
}

TEST(TelemetryCsv, CycleRowValuesReadBackExactly) {
  CycleRecord r = testing::make_cycle(17, 3);
  r.delta_s[0] = 0.1;
  r.delta_s[1] = -1.0 / 3.0;
  r.delta_s[2] = std::numeric_limits<double>::quiet_NaN();
  r.delta_r[5] = 5e-324;  // the smallest denormal
  const std::vector<std::string> f = split(cycle_csv_row(r, 4));
  ASSERT_EQ(f.size(), 26U + 8U);
  EXPECT_EQ(f[0], std::to_string(r.ipoc));
  EXPECT_EQ(f[1], std::to_string(r.t_ns));
  EXPECT_EQ(f[4], std::to_string(r.state));
  EXPECT_EQ(f[6], std::to_string(r.model_variant));
  EXPECT_EQ(f[7], "3");
  for (std::size_t j = 0; j < kMaxDofs; ++j) {
    EXPECT_EQ(parse_double(f[8 + j]), r.delta_r[j]);
    EXPECT_EQ(parse_double(f[14 + j]), r.correction_sent[j]);
    EXPECT_EQ(parse_double(f[20 + j]), r.offset[j]);
  }
  EXPECT_EQ(f[26], "0.1");
  EXPECT_EQ(parse_double(f[27]), -1.0 / 3.0);
  EXPECT_EQ(f[28], "nan");
  EXPECT_EQ(f[29], "");  // 4 columns, 3 signals
  EXPECT_EQ(f[30], std::to_string(r.validity[0]));
  EXPECT_EQ(f[33], "");
}

TEST(TelemetryCsv, CycleWriterWritesHeaderAndCountsTruncatedRows) {
  std::ostringstream out;
  CycleCsvWriter w(out, {"a", "b"});
  w.write(testing::make_cycle(1, 2));
  w.write(testing::make_cycle(2, 5));  // 5 signals, 2 columns
  EXPECT_EQ(w.rows(), 2U);
  EXPECT_EQ(w.truncated_rows(), 1U);
  std::istringstream in(out.str());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0], cycle_csv_header({"a", "b"}));
  EXPECT_EQ(lines[1], cycle_csv_row(testing::make_cycle(1, 2), 2));
  EXPECT_EQ(split(lines[2]).size(), 30U);
}

TEST(TelemetryCsv, FaultRowsQuoteTextWithCommasAndQuotes) {
  std::ostringstream out;
  FaultCsvWriter w(out);
  FaultRecord f = testing::make_fault(3);
  w.write(f);
  f.daemon.clear();
  f.text = "plain";
  w.write(f);
  EXPECT_EQ(w.rows(), 2U);
  const std::string expected =
      "daemon,t_ns,ipoc,code,detail,text\n"
      "test-daemon,7000003,503,5,9,\"fault number 3, with a comma and a \"\"quote\"\"\"\n"
      ",7000003,503,5,9,plain\n";
  EXPECT_EQ(out.str(), expected);
  const std::vector<std::string> back = split(fault_csv_row(testing::make_fault(3)));
  ASSERT_EQ(back.size(), 6U);
  EXPECT_EQ(back[5], testing::make_fault(3).text);
}

}  // namespace
}  // namespace mpos::telemetry
