#include "mpos/telemetry/record_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <string_view>
#include <system_error>
#include <utility>

namespace mpos::telemetry {

namespace {

// Builds one CSV line field by field.
class Row {
 public:
  explicit Row(std::size_t reserve = 0) { text_.reserve(reserve); }

  void field(std::string_view text) {
    separate();
    if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
      text_ += text;
      return;
    }
    text_ += '"';
    for (const char c : text) {
      if (c == '"') {
        text_ += '"';
      }
      text_ += c;
    }
    text_ += '"';
  }

  void empty() { separate(); }

  template <typename T>
  void number(T value) {
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
    field(ec == std::errc()
              ? std::string_view(buf.data(), static_cast<std::size_t>(end - buf.data()))
              : std::string_view("?"));
  }
  void number(std::uint8_t value) { number(static_cast<unsigned>(value)); }

  std::string take() { return std::move(text_); }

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

std::vector<std::string> column_names(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  if (names.empty()) {
    for (std::size_t i = 0; i < kMaxSignals; ++i) {
      out.push_back("s" + std::to_string(i));
    }
  } else {
    out.assign(names.begin(),
               names.begin() + static_cast<std::ptrdiff_t>(std::min(names.size(), kMaxSignals)));
  }
  return out;
}

}  // namespace

std::string cycle_csv_header(const std::vector<std::string>& signal_names) {
  Row row;
  for (const char* name : {"ipoc", "t_ns", "packet_received_ns", "answer_sent_ns", "state", "fault",
                           "model_variant", "signals"}) {
    row.field(name);
  }
  for (const char* prefix : {"dr_", "sent_", "offset_"}) {
    for (const std::string_view dof : kDofNames) {
      row.field(std::string(prefix) + std::string(dof));
    }
  }
  const std::vector<std::string> names = column_names(signal_names);
  for (const std::string& n : names) {
    row.field("ds_" + n);
  }
  for (const std::string& n : names) {
    row.field("state_" + n);
  }
  return row.take();
}

std::string cycle_csv_row(const CycleRecord& r, std::size_t signal_columns) {
  Row row(64 + 24 * (18 + signal_columns));
  row.number(r.ipoc);
  row.number(r.t_ns);
  row.number(r.packet_received_ns);
  row.number(r.answer_sent_ns);
  row.number(r.state);
  row.number(r.fault);
  row.number(r.model_variant);
  row.number(r.signals);
  for (const auto* values : {&r.delta_r, &r.correction_sent, &r.offset}) {
    for (const double v : *values) {
      row.number(v);
    }
  }
  const std::size_t used = std::min<std::size_t>(r.signals, kMaxSignals);
  for (std::size_t i = 0; i < signal_columns; ++i) {
    if (i < used) {
      row.number(r.delta_s[i]);
    } else {
      row.empty();
    }
  }
  for (std::size_t i = 0; i < signal_columns; ++i) {
    if (i < used) {
      row.number(r.validity[i]);
    } else {
      row.empty();
    }
  }
  return row.take();
}

std::string fault_csv_header() { return "daemon,t_ns,ipoc,code,detail,text"; }

std::string fault_csv_row(const FaultRecord& r) {
  Row row;
  row.field(r.daemon);
  row.number(r.t_ns);
  row.number(r.ipoc);
  row.number(r.code);
  row.number(r.detail);
  row.field(r.text);
  return row.take();
}

CycleCsvWriter::CycleCsvWriter(std::ostream& out, const std::vector<std::string>& signal_names)
    : out_(out), columns_(column_names(signal_names).size()) {
  out_ << cycle_csv_header(signal_names) << '\n';
}

void CycleCsvWriter::write(const CycleRecord& record) {
  if (record.signals > columns_) {
    ++truncated_;
  }
  out_ << cycle_csv_row(record, columns_) << '\n';
  ++rows_;
}

FaultCsvWriter::FaultCsvWriter(std::ostream& out) : out_(out) {
  out_ << fault_csv_header() << '\n';
}

void FaultCsvWriter::write(const FaultRecord& record) {
  out_ << fault_csv_row(record) << '\n';
  ++rows_;
}

}  // namespace mpos::telemetry
