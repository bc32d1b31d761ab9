#pragma once
// The RSI stage's logic for one controller packet (the thread and socket are elsewhere): echo
// the IPOC, turn the compute stage's wanted offset into RKorr for the configured correction
// mode, write the status outputs, and keep the link's books — sessions, lost packets, late
// answers, silence. No heap, no locks, no I/O.

#include <atomic>
#include <cstdint>

#include "mpos/hal/robot_link.hpp"
#include "mpos/rt/correction.hpp"

namespace mpos::rt {

struct RsiParams {
  std::int64_t cycle_ns = 12'000'000;
  bool relative = true;          // RSI relative mode: each RKorr adds to the robot's offset
  std::uint8_t dof_mask = 0x07;  // bit d: DOF d is driven (X=bit 0 … C=bit 5); others send 0
  double max_step_mm = 0.5;      // at most this much new correction per packet
  double max_step_deg = 0.05;
  int silence_cycles = 10;
  // What one RKorr digit is worth on the wire (4 decimals). Corrections are sent in whole
  // steps of it and the rest kept for later, so the robot's sum is exactly what mposd counts.
  double resolution = 1e-4;
  int status_output = -1;  // indices into RobotOutput::outputs, −1 when not configured
  int done_output = -1;
  int fault_output = -1;
};

// Written by the RSI thread only; read anywhere (relaxed).
struct LinkCounters {
  std::atomic<std::uint64_t> packets{0};    // valid packets from the robot
  std::atomic<std::uint64_t> answers{0};    // replies sent
  std::atomic<std::uint64_t> late{0};       // replies sent more than a cycle after the packet
  std::atomic<std::uint64_t> lost{0};       // packets missing by the IPOC sequence
  std::atomic<std::uint64_t> foreign{0};    // datagrams from other addresses
  std::atomic<std::uint64_t> malformed{0};  // datagrams from the robot that did not parse
  std::atomic<std::uint64_t> send_errors{0};
  std::atomic<std::uint64_t> restarts{0};  // the robot's IPOC went back: a new RSI session
  std::atomic<std::uint64_t> stale{0};     // a packet older than one already seen (reordered)
  std::atomic<std::uint64_t> silences{0};  // the robot stopped sending for silence_cycles
  std::atomic<std::uint64_t> max_answer_ns{0};
};

class RsiAnswerer {
 public:
  explicit RsiAnswerer(const RsiParams& params) noexcept : p_(params) {}

  // A valid packet arrived. Returns true when it starts a new link session (first packet, a
  // restart, or the first after a silence): the robot's offset is then zero again.
  bool on_packet(const RobotInput& in, LinkCounters& counters) noexcept;

  // Builds the answer to the packet just accepted from the compute stage's latest command.
  void answer(const RobotInput& in, const CorrectionCommand& latest, RobotOutput& out) noexcept;

  // Nothing arrived for `waited_ns`. Returns true when this makes the robot count as silent.
  bool on_silence(std::int64_t waited_ns, LinkCounters& counters) noexcept;

  // The packet just accepted is older than one seen before (delayed on the way): it is answered
  // with no new correction and does not drive the loop.
  bool stale() const noexcept { return stale_; }
  std::uint64_t session() const noexcept { return session_; }
  bool connected() const noexcept { return connected_; }
  const PoseVector& sent_offset() const noexcept { return sent_; }

 private:
  RsiParams p_;
  std::uint64_t session_ = 0;
  bool connected_ = false;
  bool stale_ = false;
  std::uint64_t last_ipoc_ = 0;
  std::uint64_t ipoc_step_ = 0;  // the smallest positive IPOC increment seen (ms or counts)
  std::int64_t silent_ns_ = 0;
  PoseVector sent_ = PoseVector::Zero();  // correction the robot has received this session
};

}  // namespace mpos::rt
