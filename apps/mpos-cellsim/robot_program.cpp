#include "robot_program.hpp"

#include <array>
#include <cstdio>

#include "stamped_receive.hpp"

namespace mpos::cellsim {

namespace {

double max_translation(const PoseVector& p) { return p.head<3>().cwiseAbs().maxCoeff(); }

}  // namespace

RobotProgram::RobotProgram(const CellSimConfig& config, std::vector<std::string>& events)
    : config_(config), events_(events) {
  program_.state = ProgramState::kIdle;
}

void RobotProgram::home(bool program, double timeout_s, std::uint64_t ipoc) {
  sending_ = false;
  pausing_ = true;
  pause_left_ = config_.pause_cycles;
  request_ = 0;
  if (!program &&
      (program_.state == ProgramState::kHoming || program_.state == ProgramState::kPositioning)) {
    program_.state = ProgramState::kIdle;
    program_.reason = "aborted by home";
    events_.emplace_back("program: aborted by home");
  }
  if (program) {
    program_ = ProgramInfo{};
    program_.state = ProgramState::kHoming;
    program_.timeout_s = timeout_s;
  }
  events_.push_back(std::string(program ? "program position: " : "") + "home: RSI off at IPOC " +
                    std::to_string(ipoc) + " for " + std::to_string(config_.pause_cycles) +
                    " cycles, robot program moves to the nominal pose");
}

bool RobotProgram::advance(std::uint64_t cycle, std::uint64_t ipoc, std::int64_t scheduled) {
  if (!pausing_) {
    return false;
  }
  if (pause_left_ > 0) {
    --pause_left_;
    return false;
  }
  ++session_;
  stopped_ = false;
  why_ = "";
  sending_ = true;
  pausing_ = false;
  std::string line =
      "session " + std::to_string(session_) + ": RSI on at IPOC " + std::to_string(ipoc);
  if (program_.state == ProgramState::kHoming) {
    program_.state = ProgramState::kPositioning;
    program_.started_ipoc = ipoc;
    start_cycle_ = cycle;
    start_ns_ = scheduled;
    request_ = 1;
    std::array<char, 64> timeout{};
    std::snprintf(timeout.data(), timeout.size(), "%g", program_.timeout_s);
    line += ", request = 1 (positioning, timeout " + std::string(timeout.data()) + " s)";
  }
  events_.push_back(std::move(line));
  return true;
}

void RobotProgram::check_timeout(std::uint64_t cycle, std::uint64_t ipoc, std::int64_t scheduled,
                                 const PoseVector& true_error) {
  const auto running = static_cast<double>(scheduled - start_ns_);
  if (positioning() && running >= program_.timeout_s * 1e9) {
    finish(ProgramState::kTimeout, "timeout", ipoc - static_cast<std::uint64_t>(config_.cycle_ms),
           cycle - 1, running / 1e9, true_error);
  }
}

void RobotProgram::packet_sent(std::uint64_t cycle, std::int64_t sent_rt_ns) {
  if (positioning() && cycle == start_cycle_) {
    start_rt_ns_ = sent_rt_ns;
  }
}

void RobotProgram::answered(const Flags& flags, std::uint64_t ipoc, std::uint64_t cycle,
                            std::int64_t arrival_rt_ns, const PoseVector& true_error) {
  if (!positioning()) {
    return;
  }
  const double seconds = static_cast<double>(arrival_rt_ns - start_rt_ns_) / 1e9;
  if (flags.fault != 0.0) {
    finish(ProgramState::kFault, "fault flag", ipoc, cycle, seconds, true_error);
  } else if (flags.done != 0.0) {
    finish(ProgramState::kDone, "done flag", ipoc, cycle, seconds, true_error);
  }
}

void RobotProgram::loaded(const PoseVector& true_error) {
  program_.loaded_error = true_error;
  program_.loaded = true;
  std::array<char, 200> line{};
  std::snprintf(line.data(), line.size(),
                "process force: true error X %.4f Y %.4f Z %.4f mm, A %.4f B %.4f C %.4f deg, max "
                "|XYZ| %.4f mm",
                true_error[0], true_error[1], true_error[2], true_error[3], true_error[4],
                true_error[5], max_translation(true_error));
  events_.emplace_back(line.data());
}

void RobotProgram::stop_rsi(const char* why, std::uint64_t late_in_a_row, std::uint64_t ipoc,
                            std::uint64_t cycle, const PoseVector& true_error) {
  sending_ = false;
  stopped_ = true;
  why_ = why;
  events_.push_back("stopped: " + std::string(why) + " (" + std::to_string(late_in_a_row) +
                    " in a row at IPOC " + std::to_string(ipoc) +
                    "; a KRC4 reports KSS29002 RSITimeout); `home` starts a new session");
  if (positioning()) {
    finish(ProgramState::kFault, "rsi stopped: too many late answers", ipoc, cycle,
           static_cast<double>(realtime_ns() - start_rt_ns_) / 1e9, true_error);
  }
  request_ = 0;
}

void RobotProgram::finish(ProgramState state, const char* reason, std::uint64_t ipoc,
                          std::uint64_t cycle, double seconds, const PoseVector& true_error) {
  program_.state = state;
  program_.reason = reason;
  program_.finished_ipoc = ipoc;
  program_.cycles = cycle >= start_cycle_ ? cycle - start_cycle_ + 1 : 0;
  program_.seconds = seconds;
  program_.true_error = true_error;
  program_.loaded = false;
  program_.finished = true;
  request_ = 0;
  const PoseVector& e = program_.true_error;
  std::array<char, 320> line{};
  std::snprintf(line.data(), line.size(),
                "program finished: %s (%s) after %llu cycles, %.3f s (IPOC %llu..%llu); true "
                "error X %.4f Y %.4f Z %.4f mm, A %.4f B %.4f C %.4f deg, max |XYZ| %.4f mm",
                std::string(to_string(state)).c_str(), reason,
                static_cast<unsigned long long>(program_.cycles), seconds,
                static_cast<unsigned long long>(program_.started_ipoc),
                static_cast<unsigned long long>(ipoc), e[0], e[1], e[2], e[3], e[4], e[5],
                max_translation(e));
  events_.emplace_back(line.data());
}

}  // namespace mpos::cellsim
