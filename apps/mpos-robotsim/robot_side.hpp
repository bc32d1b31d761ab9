#pragma once
// The robot controller's side of RSI, as mpos-robotsim plays it: every cycle a <Rob> packet with
// IPOC and the pose (nominal plus the corrections received), then the wait for the <Sen> answer
// until the next cycle is due. Answers are checked the way the controller would: the IPOC must
// be echoed, the Type must match, and an answer that misses its cycle is late, not applied, and
// counted in the next packets' Delay.D.

#include <cstdint>
#include <string>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/net/udp_socket.hpp"

namespace mpos::robotsim {

struct RobotSideConfig {
  net::Endpoint mposd;
  int cycle_ms = 4;
  double seconds = 10.0;
  std::uint64_t first_ipoc = 1000;
  std::uint64_t ipoc_step = 0;  // 0: the cycle in ms, as a KRC4 does
  std::string expect_type = "ImFree";
  std::vector<std::string> output_tags;  // as mposd writes them (for parsing the answers)
  bool relative = true;
  bool holdon = false;  // a late answer repeats the last RKorr (HOLDON=1) or resets it
  PoseVector nominal = PoseVector::Zero();
};

struct AnswerRecord {
  std::uint64_t ipoc = 0;
  std::int64_t latency_ns = -1;  // packet sent → answer arrived (kernel time); −1: none
  PoseVector correction = PoseVector::Zero();
  PoseVector offset = PoseVector::Zero();  // the robot's total correction after applying it
  bool taken = false;                      // it came before the next packet went out
};

struct RobotSideResult {
  std::uint64_t packets = 0;
  std::uint64_t answers = 0;
  std::uint64_t late = 0;       // answered more than a cycle after the packet, or never
  std::uint64_t bad_ipoc = 0;   // an answer echoing another packet's IPOC
  std::uint64_t bad_type = 0;   // Type not as expected
  std::uint64_t malformed = 0;  // did not parse
  std::vector<AnswerRecord> records;
};

RobotSideResult run_robot_side(const RobotSideConfig& config);

}  // namespace mpos::robotsim
