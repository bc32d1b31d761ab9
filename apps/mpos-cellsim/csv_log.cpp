#include "csv_log.hpp"

#include <cmath>
#include <ostream>

namespace mpos::cellsim {

namespace {

void pose_header(csv::Row& row, const char* prefix) {
  for (const std::string_view d : kDofNames) {
    row.field(std::string(prefix) + std::string(d));
  }
}

// A value; NaN and infinities as an empty cell.
void value(csv::Row& row, double v) {
  if (std::isfinite(v)) {
    row.number(v);
  } else {
    row.empty();
  }
}

void pose(csv::Row& row, const PoseVector& p) {
  for (Eigen::Index d = 0; d < 6; ++d) {
    value(row, p[d]);
  }
}

}  // namespace

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& sensor_names)
    : file_(path), sensors_(sensor_names.size()) {
  for (const char* name : {"ipoc", "t", "session", "sent"}) {
    row_.field(name);
  }
  pose_header(row_, "rist_");
  pose_header(row_, "tool_");
  pose_header(row_, "err_");
  for (const std::string& name : sensor_names) {
    row_.field(name);
  }
  pose_header(row_, "corr_");
  for (const char* name : {"latency_us", "late", "request", "status", "done", "fault"}) {
    row_.field(name);
  }
  file_.stream() << row_.str() << '\n';
}

void CsvLog::write(const std::vector<CsvRow>& rows) {
  std::ostream& out = file_.stream();
  for (const CsvRow& r : rows) {
    row_.clear();
    row_.number(r.ipoc).number(r.t).number(r.session).number(r.sent);
    pose(row_, r.reported);
    pose(row_, r.tool);
    pose(row_, r.true_error);
    for (std::size_t i = 0; i < sensors_; ++i) {
      value(row_, r.sensors[i]);
    }
    pose(row_, r.correction);
    row_.number(r.latency_ns < 0 ? -1.0 : static_cast<double>(r.latency_ns) / 1000.0)
        .number(r.late)
        .number(r.request);
    if (r.flags.received) {
      value(row_, r.flags.status);
      value(row_, r.flags.done);
      value(row_, r.flags.fault);
    } else {
      row_.empty().empty().empty();
    }
    out << row_.str() << '\n';
  }
}

void CsvLog::finish() { file_.commit(); }

}  // namespace mpos::cellsim
