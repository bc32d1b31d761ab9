#pragma once
// The robot program around RSI, as a KRL program runs it on the controller: it switches RSI on
// (a new session) and off, moves the arm home (`home`: RSI off for --pause-cycles, then on
// again), and runs the positioning program (`program position`: home, then request = 1 in every
// <Rob> until an answer sets the done or fault flag, the timeout passes or RSI stops; then
// request = 0). It owns the tags the program sets and the program's outcome; the loop moves the
// arm and tells it what the RSI judge decided.

#include <cstdint>
#include <string>
#include <vector>

#include "cellsim_types.hpp"
#include "mpos/hal/pose.hpp"

namespace mpos::cellsim {

class RobotProgram {
 public:
  // Logs into `events`, which must outlive the program. The first cycle switches RSI on.
  RobotProgram(const CellSimConfig& config, std::vector<std::string>& events);

  // `home` (program false) or `program position` (true, with its timeout) at `ipoc`: RSI off
  // for the pause; `home` aborts a program that is running. The caller moves the arm home.
  void home(bool program, double timeout_s, std::uint64_t ipoc);
  // At the start of cycle `cycle` (scheduled at `scheduled`): counts the pause down. True when
  // RSI goes on in this cycle: a new session (and, after `program position`, the request).
  bool advance(std::uint64_t cycle, std::uint64_t ipoc, std::int64_t scheduled);
  // In cycle `cycle` (`ipoc`, scheduled at `scheduled`), before its packet: ends a positioning
  // program whose timeout has passed (the previous packet is the last one it ran for).
  void check_timeout(std::uint64_t cycle, std::uint64_t ipoc, std::int64_t scheduled,
                     const PoseVector& true_error);
  // The packet of `cycle` went out at `sent_rt_ns` (or would have): the program's clock starts
  // with its first request packet.
  void packet_sent(std::uint64_t cycle, std::int64_t sent_rt_ns);
  // An answer to a packet of the program (request = 1) was taken with `flags`, arriving at
  // `arrival_rt_ns`: a done or fault flag finishes the program.
  void answered(const Flags& flags, std::uint64_t ipoc, std::uint64_t cycle,
                std::int64_t arrival_rt_ns, const PoseVector& true_error);
  // The process force acted on the tool of a program that ended done: its error now.
  void loaded(const PoseVector& true_error);
  // RSI stopped for `why` (static text) after `late_in_a_row` late packets: a running program
  // fails.
  void stop_rsi(const char* why, std::uint64_t late_in_a_row, std::uint64_t ipoc,
                std::uint64_t cycle, const PoseVector& true_error);

  bool sending() const { return sending_; }  // RSI on
  bool stopped() const { return stopped_; }  // RSI stopped by the late limit
  const char* why() const { return why_; }
  std::uint64_t session() const { return session_; }
  int request() const { return request_; }                       // the request tag's value
  int pause_left() const { return pausing_ ? pause_left_ : 0; }  // cycles of a pause to go
  const ProgramInfo& info() const { return program_; }
  bool positioning() const { return program_.state == ProgramState::kPositioning; }

 private:
  void finish(ProgramState state, const char* reason, std::uint64_t ipoc, std::uint64_t cycle,
              double seconds, const PoseVector& true_error);

  const CellSimConfig& config_;
  std::vector<std::string>& events_;
  ProgramInfo program_;
  std::uint64_t session_ = 0;
  std::uint64_t start_cycle_ = 0;
  std::int64_t start_ns_ = 0;     // scheduled time of the first request packet
  std::int64_t start_rt_ns_ = 0;  // when it went out (CLOCK_REALTIME)
  const char* why_ = "";
  int pause_left_ = 0;
  int request_ = 0;
  bool sending_ = false;
  bool pausing_ = true;  // the first cycle switches RSI on
  bool stopped_ = false;
};

}  // namespace mpos::cellsim
