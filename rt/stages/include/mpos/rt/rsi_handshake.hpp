#pragma once
// The handshake carried in the RSI packets (robot.request_tag, done_tag, fault_tag): the
// DigitalIo the pipeline uses unless the config names GPIO lines. The request is the input tag
// of the packet the compute thread is handling. Done and fault are not written here: the answer
// to each packet carries them from the very command it answers with (rsi_answer.cpp), so the
// flags the robot program reads and the correction it gets can never disagree.

#include "mpos/hal/digital_io.hpp"
#include "mpos/hal/robot_link.hpp"

namespace mpos::rt {

class RsiTagHandshake final : public DigitalIo {
 public:
  // `request_tag`: index among the robot's input tags (−1: no request tag).
  explicit RsiTagHandshake(int request_tag) noexcept : request_tag_(request_tag) {}

  std::string_view kind() const noexcept override { return "rsi"; }
  bool has(HandshakeLine line) const noexcept override {
    return line == HandshakeLine::kRequest && request_tag_ >= 0;
  }

  // The compute thread, for each robot packet in order.
  void take(const RobotInput& in) noexcept {
    const auto tag = static_cast<std::size_t>(request_tag_);
    present_ = request_tag_ >= 0 && ((in.tag_mask >> tag) & 1U) != 0;
    if (!present_) {
      return;
    }
    const bool high = in.tags[tag] >= 0.5;
    if (high != level_.high) {
      level_ = {high, in.received_ns};
    }
  }

  // The request tag of the packet taken last; false when that packet did not carry it.
  bool read(HandshakeLine line, LineLevel& out) noexcept override {
    if (line != HandshakeLine::kRequest || !present_) {
      return false;
    }
    out = level_;
    return true;
  }
  void write(HandshakeLine /*line*/, bool /*high*/) noexcept override {}

  // A new RSI session: its first raised flag is a new request.
  void reset() noexcept {
    level_ = {};
    present_ = false;
  }

 private:
  int request_tag_;
  LineLevel level_;
  bool present_ = false;
};

}  // namespace mpos::rt
