#pragma once
// --csv FILE: one row per cycle, written with buffered I/O by the housekeeping thread into
// FILE.tmp and renamed to FILE when the simulator exits, so FILE is always complete.
//
// Columns: ipoc, t (s), session, sent (1: a <Rob> went out for this cycle), rist_X..C,
// tool_X..C, err_X..C (true error), one per sensor (empty: NaN), corr_X..C (held correction when
// the packet went out), latency_us (its answer; −1: none taken or received), late (1: no answer
// taken by the next packet's due time), request, status, done, fault (from its answer; empty:
// none taken).

#include <fstream>
#include <string>
#include <vector>

#include "cellsim_types.hpp"

namespace mpos::cellsim {

class CsvLog {
 public:
  // Opens path + ".tmp" and writes the header. Throws std::runtime_error naming the file.
  CsvLog(std::string path, const std::vector<std::string>& sensor_names);

  void write(const std::vector<CsvRow>& rows);
  // Flushes, closes and renames onto the final path. Throws std::runtime_error on a write or
  // rename failure.
  void finish();

 private:
  std::string path_;
  std::string tmp_;
  std::size_t sensors_;
  std::ofstream out_;
};

}  // namespace mpos::cellsim
