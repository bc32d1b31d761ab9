#pragma once
// A KUKA controller as the RSI stage's unit tests need it: it stamps packets with IPOC, the
// arrival time and Delay.D, and applies an answer the way RSI does (relative: added;
// absolute: taken as the offset), or, for an answer it did not take, what HOLDON says. It keeps
// the robot's correction in wire digits, so a test compares it exactly with mposd's books.

#include <cmath>
#include <cstdint>

#include "mpos/hal/robot_link.hpp"
#include "mpos/rt/robot_books.hpp"

namespace mpos::rt::test {

class FakeController {
 public:
  FakeController(bool relative, bool holdon, std::int64_t cycle_ns = 4'000'000,
                 std::uint64_t ipoc_step = 4, std::uint64_t first_ipoc = 1000)
      : relative_(relative),
        holdon_(holdon),
        cycle_ns_(cycle_ns),
        step_(ipoc_step),
        ipoc_(first_ipoc),
        now_ns_(1'000'000'000) {}

  // The next packet, one cycle after the last (its answer must come before the one after).
  RobotInput next() {
    RobotInput in;
    in.ipoc = ipoc_;
    in.received_ns = now_ns_;
    in.arrival_ns = now_ns_;
    in.source_port = port;
    in.has_delay = send_delay;
    in.delay = delay_;
    ipoc_ += step_;
    now_ns_ += cycle_ns_;
    return in;
  }

  // The answer came in time: the robot applies it.
  void take(const RobotOutput& out) {
    Digits rkorr;
    for (Eigen::Index d = 0; d < 6; ++d) {
      rkorr[d] = std::llround(out.correction[d] / 1e-4);
    }
    held = relative_ ? Digits(held + rkorr) : rkorr;
    last_ = rkorr;
  }
  // No answer in time (late, lost, or a packet lost on the way there): Delay.D counts it.
  void miss() {
    ++delay_;
    if (relative_) {
      if (holdon_) {
        held += last_;
      }
    } else if (!holdon_) {
      held.setZero();
    }
  }
  // A packet that never reaches mposd: the robot waited for its answer in vain.
  void lose() {
    next();
    miss();
  }
  void pause(std::int64_t ns) { now_ns_ += ns; }
  std::int64_t now_ns() const { return now_ns_; }
  std::uint64_t ipoc() const { return ipoc_; }
  void set_ipoc(std::uint64_t ipoc) { ipoc_ = ipoc; }
  void restart() {  // RSI_OFF, RSI_ON: nothing held, Delay.D counts from zero
    held.setZero();
    last_.setZero();
    delay_ = 0;
  }

  Digits held = Digits::Zero();
  std::uint16_t port = 50000;
  bool send_delay = true;

 private:
  bool relative_;
  bool holdon_;
  std::int64_t cycle_ns_;
  std::uint64_t step_;
  std::uint64_t ipoc_;
  std::int64_t now_ns_;
  std::int64_t delay_ = 0;
  Digits last_ = Digits::Zero();
};

}  // namespace mpos::rt::test
