#pragma once
// --csv FILE: one row per cycle, written by the housekeeping thread through mpos's one atomic
// file write (training/atomic_file.hpp: a hidden temporary file beside FILE, renamed to FILE
// when the simulator exits), so FILE is always complete; lines made by its one CSV writer
// (training/csv.hpp: numbers in their shortest exact form).
//
// Columns: ipoc, t (s), session, sent (1: a <Rob> went out for this cycle), rist_X..C,
// tool_X..C, err_X..C (true error), one per sensor (empty: NaN), corr_X..C (held correction when
// the packet went out), latency_us (its answer; −1: none taken or received), late (1: no answer
// taken by the next packet's due time), request, status, done, fault (from its answer; empty:
// none taken).

#include <string>
#include <vector>

#include "cellsim_types.hpp"
#include "mpos/training/atomic_file.hpp"
#include "mpos/training/csv.hpp"

namespace mpos::cellsim {

class CsvLog {
 public:
  // Creates the temporary file and writes the header. Throws std::runtime_error naming the file.
  CsvLog(const std::string& path, const std::vector<std::string>& sensor_names);

  void write(const std::vector<CsvRow>& rows);
  // Flushes and renames onto the final path. Throws std::runtime_error on a write or rename
  // failure (the temporary file is removed then).
  void finish();

 private:
  AtomicFile file_;
  std::size_t sensors_;
  csv::Row row_;
};

}  // namespace mpos::cellsim
