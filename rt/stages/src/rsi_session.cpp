#include "mpos/rt/rsi_session.hpp"

#include <algorithm>
#include <array>
#include <numeric>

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
  if (run_.count > 0 && port != run_.port) {
    run_ = Run{};
  }
  for (std::size_t i = 0; i < run_.count; ++i) {
    if (run_.ipoc[i] == ipoc) {
      return false;  // a duplicate: it neither helps nor breaks the run
    }
  }
  // The newest kRunMax packets, whatever their order: an overtaken one still belongs.
  const std::size_t slot = run_.count < kRunMax ? run_.count++ : run_.oldest++ % kRunMax;
  run_.ipoc[slot] = ipoc;
  run_.at[slot] = received_ns;
  run_.port = port;
  if (run_.count < static_cast<std::size_t>(kRunPackets)) {
    return false;
  }
  // The step is the greatest common divisor of the IPOC differences, so one reordered or lost
  // packet cannot make it two steps; it must separate three neighbours exactly (a stray with an
  // odd IPOC makes it small and then nothing is that close), and the run must be dense (at least
  // half of the IPOCs between its ends came), so that one far stray cannot open it.
  std::array<std::uint64_t, kRunMax> sorted{};
  for (std::size_t i = 0; i < run_.count; ++i) {  // insertion: at most eight
    std::size_t j = i;
    for (; j > 0 && sorted[j - 1] > run_.ipoc[i]; --j) {
      sorted[j] = sorted[j - 1];
    }
    sorted[j] = run_.ipoc[i];
  }
  std::uint64_t step = 0;
  for (std::size_t i = 1; i < run_.count; ++i) {
    step = std::gcd(step, sorted[i] - sorted[0]);
  }
  if (step == 0) {
    return false;  // cannot be: the run holds no IPOC twice
  }
  int exact = 0;
  for (std::size_t i = 1; i < run_.count; ++i) {
    exact += sorted[i] - sorted[i - 1] == step ? 1 : 0;
  }
  const std::uint64_t span = (sorted[run_.count - 1] - sorted[0]) / step;
  const auto [first, last] = std::minmax_element(
      run_.at.begin(), run_.at.begin() + static_cast<std::ptrdiff_t>(run_.count));
  // It opens on its newest packet, never on one overtaken on the way: the session goes on from
  // the packet it opened on (its answer, its Delay.D).
  if (exact < kRunPackets - 1 || 2 * run_.count < span + 1 || *last - *first < min_run_ns_ ||
      ipoc != sorted[run_.count - 1]) {
    return false;
  }
  run_.step = step;
  run_.newest = sorted[run_.count - 1];
  return true;
}

void RsiSession::open_from_run() noexcept {
  open_ = true;
  silent_ = false;
  port_ = run_.port;
  newest_ = run_.newest;
  step_ = run_.step;
  seen_ = 0;
  span_ = 0;
  for (std::size_t i = 0; i < run_.count; ++i) {
    const std::uint64_t k = (newest_ - run_.ipoc[i]) / step_;
    span_ = std::max(span_, k);
    if (k < kWindow) {
      seen_ |= std::uint64_t{1} << k;
    }
  }
  run_ = Run{};
}

PacketVerdict RsiSession::judge(std::uint64_t ipoc, std::uint16_t port, std::int64_t received_ns,
                                std::int64_t min_missing, std::int64_t max_missing) noexcept {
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
  return judge_in_session(ipoc, port, received_ns, min_missing, max_missing);
}

PacketVerdict RsiSession::judge_in_session(std::uint64_t ipoc, std::uint16_t port,
                                           std::int64_t received_ns, std::int64_t min_missing,
                                           std::int64_t max_missing) noexcept {
  if (ipoc == newest_) {
    return {PacketOrder::kDuplicate, 0};
  }
  if (ipoc > newest_ && (ipoc - newest_) % step_ == 0) {
    const std::uint64_t k = (ipoc - newest_) / step_;
    const auto lost = static_cast<std::int64_t>(std::min<std::uint64_t>(k - 1, INT64_MAX));
    const bool explained = lost >= min_missing && lost <= max_missing;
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
