#include "mpos/training/csv.hpp"

#include <array>

#include "mpos/training/file_error.hpp"

namespace mpos::csv {

Reader::Reader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

bool Reader::next_line() {
  if (pos_ > text_.size() || (pos_ == text_.size() && !text_.empty() && text_.back() == '\n')) {
    return false;
  }
  const std::size_t nl = text_.find('\n', pos_);
  const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
  line_ = text_.substr(pos_, end - pos_);
  if (!line_.empty() && line_.back() == '\r') {
    line_.remove_suffix(1);
  }
  pos_ = end + 1;
  ++line_number_;
  fields_.clear();
  return true;
}

const std::vector<Field>& Reader::split(std::string_view part, std::size_t first_column,
                                        std::size_t line) {
  fields_.clear();
  split_line_ = line;
  split_end_column_ = first_column + part.size();
  unquoted_.clear();
  // Unquoted text is never longer than its source: no reallocation, so the views stay valid.
  unquoted_.reserve(part.size());
  std::size_t i = 0;
  for (;;) {
    const std::size_t start = i;
    const std::size_t column = first_column + start;
    if (i < part.size() && part[i] == '"') {
      ++i;
      const std::size_t from = unquoted_.size();
      std::size_t run = i;  // the start of the text not yet copied
      bool escaped = false;
      for (;;) {
        const std::size_t quote = part.find('"', i);
        if (quote == std::string_view::npos) {
          fail_at(line, column,
                  "the quote that opens this field is not closed on its line (a field in "
                  "quotes ends with a quote; a quote inside it is written \"\")");
        }
        if (quote + 1 < part.size() && part[quote + 1] == '"') {
          unquoted_.append(part.substr(run, quote + 1 - run));  // with one of the two quotes
          i = quote + 2;
          run = i;
          escaped = true;
          continue;
        }
        i = quote + 1;
        if (escaped) {
          unquoted_.append(part.substr(run, quote - run));
          fields_.push_back({std::string_view(unquoted_).substr(from), column});
        } else {
          fields_.push_back({part.substr(start + 1, quote - start - 1), column});
        }
        break;
      }
      if (i < part.size() && part[i] != ',') {
        fail_at(line, first_column + i,
                "text after the closing quote of the field at column " + std::to_string(column) +
                    " (expected ',' or the end of the line)");
      }
    } else {
      const std::size_t comma = part.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? part.size() : comma;
      const std::size_t quote = part.substr(i, end - i).find('"');
      if (quote != std::string_view::npos) {
        fail_at(line, first_column + i + quote,
                "a quote inside an unquoted field (put the whole field in quotes and write the "
                "quote as \"\")");
      }
      fields_.push_back({part.substr(i, end - i), column});
      i = end;
    }
    if (i >= part.size()) {
      return fields_;
    }
    ++i;  // the comma
  }
}

void Reader::expect_fields(std::size_t count, std::string_view what) const {
  if (fields_.size() == count) {
    return;
  }
  const std::size_t column = fields_.size() > count ? fields_[count].column : split_end_column_;
  fail_at(split_line_, column,
          std::string(what) + " has " + std::to_string(fields_.size()) + " columns, expected " +
              std::to_string(count));
}

void Reader::fail_at(std::size_t line, std::size_t column, const std::string& message) const {
  throw FileError(file_, line, column, message);
}

void append_field(std::string& line, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    line += text;
    return;
  }
  line += '"';
  for (const char c : text) {
    if (c == '"') {
      line += '"';
    }
    line += c;
  }
  line += '"';
}

Row& Row::number(double value) {
  separate();
  std::array<char, text::kShortestChars> buf{};
  text_.append(buf.data(), text::format_shortest(value, buf.data(), buf.size()));
  return *this;
}

}  // namespace mpos::csv
