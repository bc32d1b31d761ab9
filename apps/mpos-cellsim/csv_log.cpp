#include "csv_log.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mpos::cellsim {

namespace {

void pose_header(std::ofstream& out, const char* prefix) {
  for (const std::string_view d : kDofNames) {
    out << ',' << prefix << d;
  }
}

void value(std::ofstream& out, double v) {
  out << ',';
  if (std::isfinite(v)) {
    out << v;
  }
}

void pose(std::ofstream& out, const PoseVector& p) {
  for (Eigen::Index d = 0; d < 6; ++d) {
    value(out, p[d]);
  }
}

}  // namespace

CsvLog::CsvLog(std::string path, const std::vector<std::string>& sensor_names)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), sensors_(sensor_names.size()) {
  out_.open(tmp_, std::ios::out | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error("cannot write " + tmp_);
  }
  out_.precision(10);
  out_ << "ipoc,t,session,sent";
  pose_header(out_, "rist_");
  pose_header(out_, "tool_");
  pose_header(out_, "err_");
  for (const std::string& name : sensor_names) {
    out_ << ',' << name;
  }
  pose_header(out_, "corr_");
  out_ << ",latency_us,late,request,status,done,fault\n";
}

void CsvLog::write(const std::vector<CsvRow>& rows) {
  for (const CsvRow& r : rows) {
    out_ << r.ipoc << ',' << r.t << ',' << r.session << ',' << (r.sent ? 1 : 0);
    pose(out_, r.reported);
    pose(out_, r.tool);
    pose(out_, r.true_error);
    for (std::size_t i = 0; i < sensors_; ++i) {
      value(out_, r.sensors[i]);
    }
    pose(out_, r.correction);
    out_ << ',' << (r.latency_ns < 0 ? -1.0 : static_cast<double>(r.latency_ns) / 1000.0) << ','
         << (r.late ? 1 : 0) << ',' << r.request;
    if (r.flags.received) {
      value(out_, r.flags.status);
      value(out_, r.flags.done);
      value(out_, r.flags.fault);
    } else {
      out_ << ",,,";
    }
    out_ << '\n';
  }
}

void CsvLog::finish() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) {
    throw std::runtime_error("cannot write " + tmp_);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + tmp_ + " to " + path_);
  }
}

}  // namespace mpos::cellsim
