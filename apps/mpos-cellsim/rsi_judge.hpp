#pragma once
// The robot side of RSI: what the simulated controller does with mposd's answers.
//
// It remembers every <Rob> packet it sent, by cycle, and takes the <Sen> datagrams waiting on
// the controller's socket (kernel arrival stamps): an answer is taken when it parses, echoes the
// IPOC of a packet that went out, has the expected Type and arrived before the next packet was
// due. Once a packet's deadline has passed it is judged: a taken answer's RKorr moves the held
// correction (relative: added; absolute: it is the correction; a missing RKorr is zero) and is
// checked against the controller's own limits (robot_monitor.hpp); a packet without one counts
// late (Delay.D), leaves the correction as HOLDON says, and `late_limit` of them in a row ask
// for RSI to stop. It owns no socket it sends on and nothing of the robot program.

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "cellsim_types.hpp"
#include "mpos/hal/pose.hpp"
#include "mpos/rsi/reply_layout.hpp"
#include "robot_monitor.hpp"

namespace mpos::cellsim {

// One <Rob> packet of the recent past and what became of its answer.
struct SentPacket {
  PoseVector rkorr = PoseVector::Zero();                            // of the answer taken
  Flags flags;                                                      // of the answer taken
  std::uint64_t cycle = std::numeric_limits<std::uint64_t>::max();  // none
  std::uint64_t ipoc = 0;
  std::int64_t sent_rt_ns = 0;
  std::int64_t due_rt_ns = 0;  // the next packet's due time
  std::int64_t arrival_rt_ns = 0;
  std::int64_t latency_ns = -1;
  int request = 0;
  bool expected = false;   // RSI was on: the controller waits for its answer
  bool on_wire = false;    // it went out (a lost one never does, a delayed one later)
  bool abandoned = false;  // RSI went off before its deadline: never judged
  bool decided = false;    // its deadline has been judged
  bool answered = false;   // an answer with its IPOC came, taken or not
  bool taken = false;      // that answer was on time with the right Type
};

enum class Verdict {
  kTaken,      // the answer moved the held correction
  kLate,       // none taken: Delay.D counts it
  kLateLimit,  // late, and the run of late packets reached the limit: RSI must stop
};

class RsiJudge {
 public:
  // Packets remembered for matching answers: 8 s at 4 ms, more than the longest `net delay`.
  static constexpr std::size_t kRingSize = 2048;

  // Counts into `counters` (answers, late, missing, wrong IPOC/Type, duplicates, malformed) and
  // logs limit violations into `events`; both must outlive the judge.
  RsiJudge(const CellSimConfig& config, Counters& counters, std::vector<std::string>& events);

  // The packet of `cycle` with `ipoc`, forgotten what the ring held in its place before.
  SentPacket& open(std::uint64_t cycle, std::uint64_t ipoc);
  // The packet of `cycle`, or nullptr once the ring has forgotten it.
  SentPacket* packet_of_cycle(std::uint64_t cycle);

  // Takes every datagram waiting on the controller's socket `fd`, without blocking.
  void drain(int fd);
  // Takes one datagram that arrived at `arrival_rt_ns` (CLOCK_REALTIME).
  void take(std::string_view datagram, std::int64_t arrival_rt_ns);

  // Judges `p` at its deadline: `p` must be expected and neither decided nor abandoned.
  // `now_ns` is the scheduled time of the cycle judging it (for the rate limit).
  Verdict judge(SentPacket& p, std::int64_t now_ns);
  // RSI went off: packets still in flight are no longer waited for.
  void abandon_pending();
  // A new session: Delay.D and the run of late packets start from 0.
  void new_session();
  // The robot program moved home: no correction is held.
  void reset_correction();

  const PoseVector& held() const { return held_; }
  const PoseVector& max_step() const { return max_step_; }
  const PoseVector& max_total() const { return max_total_; }
  const Flags& flags() const { return flags_; }  // of the latest answer taken
  std::int64_t delay() const { return session_late_; }
  std::int64_t last_latency_ns() const { return last_latency_ns_; }
  std::int64_t max_latency_ns() const { return max_latency_ns_; }
  const MonitorReport& monitor() const { return monitor_.report(); }

 private:
  SentPacket* find_packet(std::uint64_t ipoc);

  // Eigen's 16-byte types first, to keep the padding down.
  PoseVector held_ = PoseVector::Zero();        // the correction the controller holds
  PoseVector last_rkorr_ = PoseVector::Zero();  // the last RKorr taken (for HOLDON)
  PoseVector max_step_ = PoseVector::Zero();
  PoseVector max_total_ = PoseVector::Zero();
  const CellSimConfig& config_;
  Counters& counters_;
  std::vector<std::string>& events_;
  rsi::ReplyLayout layout_;
  RobotMonitor monitor_;
  std::vector<SentPacket> ring_;
  std::vector<char> rx_;
  Flags flags_;
  std::int64_t session_late_ = 0;
  std::int64_t last_latency_ns_ = -1;
  std::int64_t max_latency_ns_ = -1;
  int status_index_ = -1;
  int done_index_ = -1;
  int fault_index_ = -1;
};

}  // namespace mpos::cellsim
