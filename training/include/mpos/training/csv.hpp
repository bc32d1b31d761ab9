#pragma once
// CSV as mpos reads and writes it: the one reader and the one writer behind traces (trace.hpp),
// `mpos record`'s cycles and faults (telemetry/record_csv.hpp) and the simulated cell's log
// (apps/mpos-cellsim/csv_log.hpp).
//
// One record per line, LF or CRLF; fields separated by commas; RFC 4180 quoting: a field that
// holds a comma, a quote or a line break is written in quotes with each quote doubled. Numbers
// are written in their shortest exact form (number_text.hpp), so a file read back holds the same
// doubles; NaN is `nan`, infinities `inf` and `-inf`.
//
// Reading: a field that starts with a quote runs to its closing quote, `""` inside standing for
// one quote, and only a comma or the end of the line may follow it. A quote inside an unquoted
// field, text after a closing quote and a quote not closed on its line (a record is one line:
// a quoted line break is not read back) are errors, located as file:line:column (FileError).
// Blanks around a field are kept (callers trim what they parse as numbers). '#' lines mean
// nothing to the reader: each format says what its comments are.

#include <concepts>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/text/number_text.hpp"

namespace mpos::csv {

struct Field {
  std::string_view text;  // without its quotes; `""` read as `"`
  std::size_t column;     // 1-based, where the field starts in its line
};

class Reader {
 public:
  // `text` is the whole file, kept by the caller while the reader is used; `file` names it in
  // errors.
  Reader(std::string_view text, std::string file);

  // Moves to the next line (without its LF or CRLF); false after the last one. A final line
  // break ends the last line, it does not start an empty one.
  bool next_line();
  std::string_view line() const { return line_; }
  std::size_t line_number() const { return line_number_; }
  const std::string& file() const { return file_; }

  // The fields of the current line. The views stay valid until the next split.
  const std::vector<Field>& fields() { return split(line_, 1, line_number_); }
  // The fields of `part`, a piece of line `line` that starts at its 1-based `first_column`
  // (e.g. the value of a trace's `# nominal_r: 1,2,3`, split when the header is reached).
  const std::vector<Field>& split(std::string_view part, std::size_t first_column,
                                  std::size_t line);

  // Throws unless the last split gave `count` fields: "<what> has N columns, expected M", at
  // the first field too many or at the end of the split text.
  void expect_fields(std::size_t count, std::string_view what = "row") const;
  // Throws FileError(file, line, column, message); column 0: the line as a whole.
  [[noreturn]] void fail(std::size_t column, const std::string& message) const {
    fail_at(line_number_, column, message);
  }
  [[noreturn]] void fail_at(std::size_t line, std::size_t column, const std::string& message) const;

 private:
  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::size_t line_number_ = 0;
  std::vector<Field> fields_;
  std::string unquoted_;              // the text of quoted fields that held `""`
  std::size_t split_line_ = 0;        // the line of the last split
  std::size_t split_end_column_ = 1;  // the column just after its text
};

// Appends `text` to `line` as one field, quoted when it holds a comma, a quote or a line break.
void append_field(std::string& line, std::string_view text);

// One line of CSV (no line break), built field by field.
class Row {
 public:
  Row() = default;
  explicit Row(std::size_t reserve) { text_.reserve(reserve); }

  Row& field(std::string_view text) {
    separate();
    append_field(text_, text);
    return *this;
  }
  // Shortest exact; nan, inf, -inf.
  Row& number(double value);
  template <std::integral Integer>
  Row& number(Integer value) {
    separate();
    char buf[text::kIntegerChars];
    text_.append(buf, text::format_integer(value, buf, sizeof buf));
    return *this;
  }
  Row& empty() {
    separate();
    return *this;
  }

  const std::string& str() const { return text_; }
  std::string take() {
    std::string out = std::move(text_);
    clear();
    return out;
  }
  void clear() {
    text_.clear();
    first_ = true;
  }

 private:
  void separate() {
    if (!first_) {
      text_ += ',';
    }
    first_ = false;
  }

  std::string text_;
  bool first_ = true;
};

}  // namespace mpos::csv
