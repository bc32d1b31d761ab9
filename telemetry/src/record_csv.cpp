#include "mpos/telemetry/record_csv.hpp"

#include <algorithm>
#include <string_view>

#include "mpos/training/csv.hpp"

namespace mpos::telemetry {

namespace {

using csv::Row;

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
