#pragma once
// Which packets from the robot's address belong to its RSI session, judged by UDP port and
// IPOC alone. No heap, no I/O: the RSI stage calls judge() once per packet.
//
// The robot is one port of its address: the configured one, or, with robot_port 0, the one a
// session opened on. A session opens on a run of packets from one port, in whatever order
// they came (a duplicate is ignored): at least kRunPackets of them, three of them one step
// apart exactly, the step being the greatest common divisor of their IPOC differences, and at
// least half of the IPOCs between the run's ends present. A lone stray or a replayed packet
// cannot open one, reordering cannot make the step two steps, and one odd gap cannot make it
// anything.
// In an open session a packet is
//   kNext           newest + k·step, 1 ≤ k ≤ max_forward steps (k − 1 packets were lost)
//   kDuplicate      the newest IPOC again
//   kStale          older than the newest, within the window: overtaken on the way (late
//                   rather than lost), or, when `seen_before`, a duplicate of an older one
//   kOutOfSequence  anything else: far behind, far ahead, not a whole number of steps
//   kRestart        the kRunPackets-th out-of-sequence packet in a row that together form a
//                   sequence of their own, with no kNext between them: the controller began a
//                   new IPOC sequence
//   kForeign        from another port of the robot's address; while the robot is silent and
//                   its port was learned, such packets may open a new session (kOpening, then
//                   kRestart), since a controller that starts RSI again may use a new port
// Why four: two packets give one increment, which any stray pair can fake; three equal
// increments in a row, at the robot's own pace (they must span at least 1.5 cycles, so a burst
// of delayed packets released at once is not one) and with none of the session's packets
// between, are what a controller sends and what a stray, a duplicate burst or reordering does
// not.
// It costs three cycles (12 ms at 4 ms, 36 ms at 12 ms) of answers without correction when a
// session opens, when nothing moves anyway.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mpos::rt {

enum class PacketOrder : std::uint8_t {
  kForeign,
  kOpening,  // no session yet: this packet counts towards opening one
  kOpened,   // this packet opened a session (the kRunPackets-th of a run)
  kNext,
  kDuplicate,
  kStale,
  kOutOfSequence,
  kRestart,
};

const char* to_string(PacketOrder order) noexcept;

struct PacketVerdict {
  PacketOrder order = PacketOrder::kOpening;
  std::uint64_t missing = 0;  // kNext: packets skipped before this one
  bool seen_before = false;   // kStale: this IPOC came before (a duplicate of an older one)
};

class RsiSession {
 public:
  static constexpr int kRunPackets = 4;
  // How far back duplicates and late packets are recognised, in steps.
  static constexpr std::uint64_t kWindow = 64;

  // robot_port 0: learned when a session opens. max_forward: the largest IPOC jump, in steps,
  // that is still the same sequence (beyond it the robot would have been silent).
  RsiSession(std::uint16_t robot_port, std::uint64_t max_forward, std::int64_t cycle_ns) noexcept
      : robot_port_(robot_port),
        max_forward_(max_forward),
        min_run_ns_((kRunPackets - 1) * cycle_ns / 2) {}

  // [min_missing, max_missing]: how many packets can have been lost before this one, as far as
  // the caller knows (rsi_answer.cpp: from how much Delay.D rose). A jump forward outside it is
  // out of sequence: a copy of the robot's packet with a future IPOC carries the robot's own
  // Delay.D, which cannot have counted the packets it skips.
  PacketVerdict judge(std::uint64_t ipoc, std::uint16_t port, std::int64_t received_ns,
                      std::int64_t min_missing = 0,
                      std::int64_t max_missing = kAnyMissing) noexcept;
  static constexpr std::int64_t kAnyMissing = INT64_MAX;

  // The session ended (silence, or the robot came back with a new one): the next packets must
  // open a new session.
  void close() noexcept;
  // While the robot is silent any forward jump of whole steps within [min_missing, max_missing]
  // is kNext: the caller says by Delay.D whether it continues the session.
  void set_silent(bool silent) noexcept { silent_ = silent; }

  bool open() const noexcept { return open_; }
  std::uint64_t newest() const noexcept { return newest_; }
  std::uint64_t step() const noexcept { return step_; }
  std::uint16_t port() const noexcept { return port_; }

 private:
  // A candidate sequence: the newest packets that may open a session or restart one.
  static constexpr std::size_t kRunMax = 8;
  struct Run {
    std::array<std::uint64_t, kRunMax> ipoc{};
    std::array<std::int64_t, kRunMax> at{};  // arrival
    std::size_t count = 0;
    std::size_t oldest = 0;  // the slot the next packet replaces once the run is full
    std::uint16_t port = 0;
    std::uint64_t step = 0;    // once believed
    std::uint64_t newest = 0;  // once believed
  };

  // Adds the packet to the run; true when the run is long enough to be believed.
  bool extend_run(std::uint64_t ipoc, std::uint16_t port, std::int64_t received_ns) noexcept;
  void open_from_run() noexcept;
  PacketVerdict judge_in_session(std::uint64_t ipoc, std::uint16_t port, std::int64_t received_ns,
                                 std::int64_t min_missing, std::int64_t max_missing) noexcept;

  std::uint16_t robot_port_;
  std::uint64_t max_forward_;
  std::int64_t min_run_ns_;
  bool open_ = false;
  bool silent_ = false;
  std::uint16_t port_ = 0;
  std::uint64_t newest_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t seen_ = 0;  // bit k: the packet k steps before the newest was seen
  std::uint64_t span_ = 0;  // steps since the session opened (capped at kWindow)
  Run run_;
};

}  // namespace mpos::rt
