// mpos's one CSV reader and writer (traces, `mpos record`, the cell simulator's log): fields and
// their columns, RFC 4180 quotes both ways, errors located as file:line:column, numbers exact.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mpos/training/csv.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/number_text.hpp"

namespace mpos::csv {
namespace {

std::vector<std::pair<std::string, std::size_t>> fields_of(const std::string& line) {
  Reader reader(line, "f.csv");
  EXPECT_TRUE(reader.next_line());
  std::vector<std::pair<std::string, std::size_t>> out;
  for (const Field& f : reader.fields()) {
    out.emplace_back(std::string(f.text), f.column);
  }
  return out;
}

// The message of the FileError that splitting `line` (line 1 of f.csv) throws.
std::string error_of(const std::string& line) {
  try {
    fields_of(line);
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no error)";
}

using Fields = std::vector<std::pair<std::string, std::size_t>>;

TEST(CsvReader, SplitsFieldsWithTheirColumns) {
  EXPECT_EQ(fields_of("a,bc,,d"), (Fields{{"a", 1}, {"bc", 3}, {"", 6}, {"d", 7}}));
  EXPECT_EQ(fields_of(""), (Fields{{"", 1}}));
  EXPECT_EQ(fields_of(","), (Fields{{"", 1}, {"", 2}}));
  EXPECT_EQ(fields_of(" 1 , 2"), (Fields{{" 1 ", 1}, {" 2", 5}}));  // blanks are kept
}

TEST(CsvReader, ReadsQuotedFields) {
  EXPECT_EQ(fields_of(R"("a,b",c)"), (Fields{{"a,b", 1}, {"c", 7}}));
  EXPECT_EQ(fields_of(R"(x,"say ""hi""","")"), (Fields{{"x", 1}, {"say \"hi\"", 3}, {"", 16}}));
  EXPECT_EQ(fields_of(R"("""")"), (Fields{{"\"", 1}}));
  EXPECT_EQ(fields_of(R"("a""b","c""d")"), (Fields{{"a\"b", 1}, {"c\"d", 8}}));
}

TEST(CsvReader, NamesFileLineAndColumnOfBadQuoting) {
  EXPECT_EQ(error_of(R"(a,b"c)"),
            "f.csv:1:4: a quote inside an unquoted field (put the whole field in quotes and "
            "write the quote as \"\")");
  EXPECT_EQ(error_of(R"(a,"b"c,d)")
                .rfind("f.csv:1:6: text after the closing quote of the field "
                       "at column 3",
                       0),
            0U);
  EXPECT_EQ(error_of(R"(a,"b,c)")
                .rfind("f.csv:1:3: the quote that opens this field is not "
                       "closed on its line",
                       0),
            0U);
}

TEST(CsvReader, ReadsLinesWithTheirNumbers) {
  Reader reader("h1,h2\r\n1,2\n\n3,4", "t.csv");
  std::vector<std::string> lines;
  while (reader.next_line()) {
    lines.push_back(std::to_string(reader.line_number()) + ":" + std::string(reader.line()));
  }
  EXPECT_EQ(lines, (std::vector<std::string>{"1:h1,h2", "2:1,2", "3:", "4:3,4"}));
  Reader ended("a\n", "t.csv");  // a final line break ends the last line
  EXPECT_TRUE(ended.next_line());
  EXPECT_FALSE(ended.next_line());
}

TEST(CsvReader, ExpectFieldsPointsAtTheFirstExtraFieldOrTheEnd) {
  Reader reader("a,b,c\na,b,c,d,e\n", "t.csv");
  ASSERT_TRUE(reader.next_line());
  reader.fields();
  EXPECT_NO_THROW(reader.expect_fields(3));
  try {
    reader.expect_fields(4);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_STREQ(e.what(), "t.csv:1:6: row has 3 columns, expected 4");
  }
  ASSERT_TRUE(reader.next_line());
  reader.fields();
  try {
    reader.expect_fields(3, "header");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_STREQ(e.what(), "t.csv:2:7: header has 5 columns, expected 3");
    EXPECT_EQ(e.line(), 2U);
    EXPECT_EQ(e.column(), 7U);
  }
}

TEST(CsvReader, SplitsAPartOfAnEarlierLine) {
  Reader reader("# nominal_r: 1,x\nt,X\n", "t.csv");
  ASSERT_TRUE(reader.next_line());
  const std::string value = "1,\"x";
  ASSERT_TRUE(reader.next_line());
  try {
    reader.split(value, 14, 1);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 1U);
    EXPECT_EQ(e.column(), 16U);
  }
  const auto& f = reader.split("1,2", 14, 1);
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[1].column, 16U);
}

TEST(CsvWriter, QuotesOnlyWhatNeedsIt) {
  Row row;
  row.field("plain").field("a,b").field("say \"hi\"").field("two\nlines").field("cr\r").empty();
  EXPECT_EQ(row.str(), "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\"cr\r\",");
  std::string line;
  append_field(line, "x y");
  EXPECT_EQ(line, "x y");
}

TEST(CsvWriter, WritesNumbersShortestAndExact) {
  Row row;
  row.number(0.1).number(-1.0 / 3.0).number(std::numeric_limits<double>::quiet_NaN());
  row.number(-std::numeric_limits<double>::infinity()).number(5e-324);
  row.number(std::uint8_t{7}).number(std::int64_t{-9'000'000'000}).number(true);
  row.number(std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(row.str(),
            "0.1,-0.3333333333333333,nan,-inf,5e-324,7,-9000000000,1,18446744073709551615");
  const std::string text = row.take();
  EXPECT_TRUE(row.str().empty());
  row.field("again");
  EXPECT_EQ(row.str(), "again");
}

// What the writer writes, the reader reads back: the same text, the same doubles.
TEST(Csv, RoundTrip) {
  const std::vector<std::string> texts{"", "a", "a,b", "\"", "\"\"x", " lead", "trail ", "#x"};
  const std::vector<double> numbers{0.0, -0.0, 1e-300, 123456.789, -2.5e17, 1.0 / 7.0};
  Row row;
  for (const std::string& t : texts) {
    row.field(t);
  }
  for (const double v : numbers) {
    row.number(v);
  }
  const std::string line = row.take();
  Reader reader(line, "r.csv");
  ASSERT_TRUE(reader.next_line());
  const auto& fields = reader.fields();
  ASSERT_EQ(fields.size(), texts.size() + numbers.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    EXPECT_EQ(fields[i].text, texts[i]);
  }
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const auto v = parse_number(fields[texts.size() + i].text);
    ASSERT_TRUE(v);
    EXPECT_EQ(*v, numbers[i]);
    EXPECT_EQ(std::signbit(*v), std::signbit(numbers[i]));
  }
}

}  // namespace
}  // namespace mpos::csv
