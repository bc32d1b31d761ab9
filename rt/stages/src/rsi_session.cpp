#include "mpos/rt/rsi_session.hpp"

namespace mpos::rt {

const char* to_string(PacketOrder order) noexcept {
  switch (order) {
    case PacketOrder::kForeign:
      return "foreign";
    case PacketOrder::kOpening:
      return "opening";
    case PacketOrder::kOpened:
      return "opened";
    case PacketOrder::kNext:
      return "next";
    case PacketOrder::kDuplicate:
      return "duplicate";
    case PacketOrder::kStale:
      return "stale";
    case PacketOrder::kOutOfSequence:
      return "out_of_sequence";
    case PacketOrder::kRestart:
      return "restart";
  }
  return "unknown";
}

void RsiSession::close() noexcept {
  open_ = false;
  silent_ = false;
  run_ = Run{};
}

bool RsiSession::extend_run(std::uint64_t ipoc, std::uint16_t port,
                            std::int64_t received_ns) noexcept {
  if (run_.count > 0 && port == run_.port && ipoc <= run_.last) {
    return false;  // a duplicate or an overtaken packet of the run: neither helps nor breaks it
  }
  if (run_.count == 0 || port != run_.port) {
    run_ = Run{ipoc, 0, received_ns, 1, 0, port};
    return false;
  }
  // A run tolerates a lost or reordered packet (an increment of two or three steps); its step
  // is the smallest increment, and it must have come three times.
  constexpr std::uint64_t kMaxMultiple = 3;
  const std::uint64_t inc = ipoc - run_.last;
  if (run_.count == 1) {
    run_.step = inc;
    run_.exact = 1;
  } else if (inc == run_.step) {
    ++run_.exact;
  } else if (inc % run_.step == 0 && inc / run_.step <= kMaxMultiple) {
    // a packet of the run was lost or is still on its way
  } else if (run_.step % inc == 0 && run_.step / inc <= kMaxMultiple) {
    run_.step = inc;  // the first increment spanned a lost packet
    run_.exact = 1;
  } else {
    run_ = Run{ipoc, 0, received_ns, 1, 0, port};
    return false;
  }
  run_.last = ipoc;
  ++run_.count;
  return run_.count >= kRunPackets && run_.exact >= kRunPackets - 1 &&
         received_ns - run_.first_ns >= min_run_ns_;
}

void RsiSession::open_from_run() noexcept {
  open_ = true;
  silent_ = false;
  port_ = run_.port;
  newest_ = run_.last;
  step_ = run_.step;
  seen_ = 1;
  span_ = 0;
  run_ = Run{};
}

PacketVerdict RsiSession::judge(std::uint64_t ipoc, std::uint16_t port, std::int64_t received_ns,
                                std::int64_t max_missing) noexcept {
  if (robot_port_ != 0 && port != robot_port_) {
    return {PacketOrder::kForeign, 0};
  }
  if (!open_) {
    if (extend_run(ipoc, port, received_ns)) {
      open_from_run();
      return {PacketOrder::kOpened, 0};
    }
    return {PacketOrder::kOpening, 0};
  }
  if (port != port_) {
    if (!silent_ || robot_port_ != 0) {
      return {PacketOrder::kForeign, 0};
    }
    if (extend_run(ipoc, port, received_ns)) {
      open_from_run();
      return {PacketOrder::kRestart, 0};
    }
    return {PacketOrder::kOpening, 0};
  }
  return judge_in_session(ipoc, port, received_ns, max_missing);
}

PacketVerdict RsiSession::judge_in_session(std::uint64_t ipoc, std::uint16_t port,
                                           std::int64_t received_ns,
                                           std::int64_t max_missing) noexcept {
  if (ipoc == newest_) {
    return {PacketOrder::kDuplicate, 0};
  }
  if (ipoc > newest_ && (ipoc - newest_) % step_ == 0) {
    const std::uint64_t k = (ipoc - newest_) / step_;
    const bool explained = max_missing >= 0 && k - 1 <= static_cast<std::uint64_t>(max_missing);
    if ((k <= max_forward_ || silent_) && explained) {
      seen_ = (k >= kWindow ? 0 : seen_ << k) | 1U;
      span_ = k >= kWindow || span_ + k >= kWindow ? kWindow : span_ + k;
      newest_ = ipoc;
      run_ = Run{};  // a packet of the session: strays before it do not make a restart
      return {PacketOrder::kNext, k - 1};
    }
  }
  if (ipoc < newest_ && (newest_ - ipoc) % step_ == 0) {
    const std::uint64_t k = (newest_ - ipoc) / step_;
    if (k <= span_ && k < kWindow) {
      const std::uint64_t bit = std::uint64_t{1} << k;
      const bool seen = (seen_ & bit) != 0;
      seen_ |= bit;
      return {PacketOrder::kStale, 0, seen};
    }
  }
  if (extend_run(ipoc, port, received_ns)) {
    open_from_run();
    return {PacketOrder::kRestart, 0};
  }
  return {PacketOrder::kOutOfSequence, 0};
}

}  // namespace mpos::rt
