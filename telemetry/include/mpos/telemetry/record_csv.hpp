#pragma once
// CSV files of telemetry, for `mpos record`: one file of cycles, one of fault events (two
// files, because the two have nothing in common but time; join them on ipoc or t_ns).
//
// Cycle file, one header line and then one row per CycleRecord, columns in this fixed order:
//   ipoc, t_ns, packet_received_ns, answer_sent_ns, state, fault, model_variant, signals,
//   dr_X … dr_C (Δr), sent_X … sent_C (correction sent), offset_X … offset_C,
//   ds_<signal> for each signal column (Δs), then state_<signal> for each (mpos::SignalState).
// The signal columns are fixed when the writer is made (the daemon's signal names, e.g. from
// the Status topic, or s0 … s63). A record's entries beyond its `signals` are empty cells;
// entries beyond the columns are not written (the row counts in truncated_rows()).
//
// Fault file: daemon, t_ns, ipoc, code, detail, text.
//
// The lines are made by mpos's one CSV writer (training/csv.hpp): numbers in the shortest form
// that reads back to the same double, so a file read back gives the exact values; nan and inf
// are written as nan, inf, -inf. Fields are quoted (RFC 4180) only when they hold a comma, a
// quote or a line break.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "mpos/telemetry/records.hpp"

namespace mpos::telemetry {

// The header line (no line break) for these signal columns; empty names: s0 … s63.
std::string cycle_csv_header(const std::vector<std::string>& signal_names);
// One row (no line break) with `signal_columns` signal columns.
std::string cycle_csv_row(const CycleRecord& record, std::size_t signal_columns);

std::string fault_csv_header();
std::string fault_csv_row(const FaultRecord& record);

class CycleCsvWriter {
 public:
  // Writes the header at once.
  explicit CycleCsvWriter(std::ostream& out, const std::vector<std::string>& signal_names = {});
  void write(const CycleRecord& record);
  std::uint64_t rows() const noexcept { return rows_; }
  std::uint64_t truncated_rows() const noexcept { return truncated_; }
  std::size_t signal_columns() const noexcept { return columns_; }

 private:
  std::ostream& out_;
  std::size_t columns_;
  std::uint64_t rows_ = 0;
  std::uint64_t truncated_ = 0;
};

class FaultCsvWriter {
 public:
  // Writes the header at once.
  explicit FaultCsvWriter(std::ostream& out);
  void write(const FaultRecord& record);
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  std::ostream& out_;
  std::uint64_t rows_ = 0;
};

}  // namespace mpos::telemetry
