#pragma once
// The RSI stage's logic for one controller packet (the thread and socket are elsewhere): which
// session the packet belongs to (rsi_session.hpp), what the robot has applied (robot_books.hpp),
// the robot's real packet period (packet_period.hpp), the answer within every limit from there
// (answer_governor.hpp), the status outputs, silence, and the link's counters.
// No heap, no locks, no I/O.
//
// The safety rules it keeps (../shared/DESIGN.md, "Safety model of the RSI link"):
// - Only packets of the robot's session drive the loop and move the robot. A duplicate of the
//   newest packet gets the same answer again (whichever copy the controller takes, it applies
//   that correction once); a stale, out-of-sequence or opening packet gets no new correction.
// - Silence is the time since the last packet of the session, whatever else arrives.
// - Every correction is judged from what the robot holds, as its own Delay.D confirms.
// - The robot moves only while the books are trusted and its packet period matches the
//   configuration; otherwise it holds, and the compute stage raises the fault that names why.

#include <atomic>
#include <cstdint>

#include "mpos/hal/robot_link.hpp"
#include "mpos/rt/answer_governor.hpp"
#include "mpos/rt/correction.hpp"
#include "mpos/rt/packet_period.hpp"
#include "mpos/rt/robot_books.hpp"
#include "mpos/rt/rsi_session.hpp"

namespace mpos::rt {

struct RsiParams {
  std::int64_t cycle_ns = 12'000'000;
  bool relative = true;          // RSI relative mode: each RKorr adds to the robot's offset
  bool holdon = false;           // the RKorr channel's HOLDON in the robot's RSI config
  std::uint16_t robot_port = 0;  // the controller's UDP port; 0: learned per session
  int silence_cycles = 10;
  // The limits as the robot must see them, which DOFs are driven (others send 0) and what one
  // RKorr digit is worth (4 decimals: corrections go in whole digits, so the robot's sum is
  // exactly what the books hold).
  GovernorLimits limits;
  int status_output = -1;  // indices into RobotOutput::outputs, −1 when not configured
  int done_output = -1;
  int fault_output = -1;
  // Index among the input tags of the robot program's request flag (−1: none). While a packet
  // raises it and the commands have not seen it raised yet, its answer says neither done nor
  // fault: those belong to the motion before, and the program would end the new one on them.
  int request_input = -1;
};

// Written by the RSI thread only; read anywhere (relaxed).
struct LinkCounters {
  std::atomic<std::uint64_t> packets{0};     // packets from the robot's address that parsed
  std::atomic<std::uint64_t> answers{0};     // replies sent
  std::atomic<std::uint64_t> late{0};        // replies sent more than a cycle after the packet
  std::atomic<std::uint64_t> lost{0};        // packets of the session missing by IPOC
  std::atomic<std::uint64_t> foreign{0};     // datagrams from other addresses or ports
  std::atomic<std::uint64_t> malformed{0};   // datagrams from the robot that did not parse
  std::atomic<std::uint64_t> bad_values{0};  // packets with a value that was not a number
  std::atomic<std::uint64_t> send_errors{0};
  std::atomic<std::uint64_t> restarts{0};         // the robot began a new IPOC sequence
  std::atomic<std::uint64_t> stale{0};            // overtaken on the way: late, not lost
  std::atomic<std::uint64_t> duplicates{0};       // an IPOC that came before
  std::atomic<std::uint64_t> out_of_sequence{0};  // in no sequence of the session
  std::atomic<std::uint64_t> opening{0};          // answered while a session opened
  std::atomic<std::uint64_t> silences{0};         // no packet of the session for silence_cycles
  std::atomic<std::uint64_t> resumed{0};          // back after a silence, the same session
  std::atomic<std::int64_t> period_ns{0};         // the robot's measured packet period
  std::atomic<std::int64_t> delay{0};             // its Delay.D, as last read
};

// What one packet is to the loop.
struct PacketOutcome {
  PacketOrder order = PacketOrder::kOpening;
  bool answer = false;       // it gets an answer (all but foreign packets)
  bool repeat = false;       // the answer is the last one again (a duplicate of the newest)
  bool drives_loop = false;  // a packet of the session: the compute stage gets it
  bool new_session = false;  // it opened a session: the robot holds no correction
  bool resumed = false;      // the first after a silence, in the same session
};

class RsiAnswerer {
 public:
  explicit RsiAnswerer(const RsiParams& params) noexcept;

  // A packet from the robot's address: what it is, with the books settled by it.
  PacketOutcome on_packet(const RobotInput& in, LinkCounters& counters) noexcept;

  // The answer to the packet just judged (one with answer set and repeat not), from the
  // compute stage's latest command: a new correction only for a packet that drives the loop.
  void answer(const RobotInput& in, const PacketOutcome& outcome, const CorrectionCommand& latest,
              RobotOutput& out) noexcept;

  // Called on every wake-up: true when this makes the robot count as silent.
  bool check_silence(std::int64_t now_ns, LinkCounters& counters) noexcept;

  std::uint64_t session() const noexcept { return session_id_; }
  bool connected() const noexcept { return connected_; }
  // The robot's correction before the answer to the newest packet, mm and deg.
  PoseVector applied() const noexcept { return governor_.to_units(books_.applied()); }
  const Digits& applied_digits() const noexcept { return books_.applied(); }
  LinkFault fault() const noexcept;
  bool period_ready() const noexcept { return period_.ready(); }

 private:
  void open_session(const RobotInput& in) noexcept;

  RsiParams p_;
  RsiSession sequence_;
  RobotBooks books_;
  PacketPeriod period_;
  AnswerGovernor governor_;
  std::uint64_t session_id_ = 0;
  bool connected_ = false;
  bool silent_ = false;
  std::int64_t last_session_ns_ = 0;  // the last packet of the session arrived
};

}  // namespace mpos::rt
