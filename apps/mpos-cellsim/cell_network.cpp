#include "cell_network.hpp"

#include <algorithm>
#include <array>
#include <string_view>

namespace mpos::cellsim {

namespace {

constexpr std::size_t kMaxRobBytes = 8192;

}  // namespace

CellNetwork::CellNetwork(const CellSimConfig& config, const RobPacketWriter& writer,
                         Counters& counters)
    : config_(config),
      writer_(writer),
      counters_(counters),
      stray_socket_(net::make_endpoint("0.0.0.0", 0)),
      foreign_socket_(net::make_endpoint("127.0.0.2", 0)),
      socket_(net::make_endpoint("0.0.0.0", config.local_port)),
      faults_(config.net_seed, static_cast<std::int64_t>(config.cycle_ms) * 1'000'000) {
  enable_receive_stamps(socket_.fd());
}

bool CellNetwork::send(const RobValues& v, const char* bytes, std::size_t n, SentPacket& p,
                       std::int64_t scheduled, std::int64_t rt_ns) {
  bool sent = true;
  const PacketFate fate = faults_.next_packet();
  if (n > 0 && fate.lost) {
    ++counters_.lost;
    sent = false;
  } else if (n > 0 && fate.delay_ns > 0) {
    ++counters_.delayed;
    for (int copy = 0; copy < fate.copies; ++copy) {
      HeldBack d{scheduled + fate.delay_ns, p.cycle, std::string(bytes, n)};
      const auto at = std::upper_bound(
          held_back_.begin(), held_back_.end(), d.due_ns,
          [](std::int64_t due, const HeldBack& other) { return due < other.due_ns; });
      held_back_.insert(at, std::move(d));
    }
    counters_.duplicated += fate.copies > 1 ? 1 : 0;
  } else if (n > 0 && socket_.send_to(bytes, n, config_.mposd)) {
    // Stamped before the call: on loopback the answer can arrive before send_to returns.
    p.sent_rt_ns = rt_ns;
    p.on_wire = true;
    ++counters_.packets;
    if (fate.copies > 1 && socket_.send_to(bytes, n, config_.mposd)) {
      ++counters_.duplicated;
    }
  } else {
    ++counters_.send_errors;
    sent = false;
  }
  Stray stray;
  if (n > 0 && faults_.take_stray(stray)) {
    send_stray(v, stray);  // right behind the packet it copies
  }
  return sent;
}

void CellNetwork::send_stray(const RobValues& v, const Stray& stray) {
  RobValues copy = v;
  const auto offset =
      static_cast<std::uint64_t>(stray.ipoc_offset < 0 ? -stray.ipoc_offset : stray.ipoc_offset);
  copy.ipoc = stray.ipoc_offset < 0 ? (v.ipoc > offset ? v.ipoc - offset : 1) : v.ipoc + offset;
  std::array<char, kMaxRobBytes> buf{};
  const std::size_t n = writer_.format(copy, buf.data(), buf.size());
  if (send_beside(stray.same_port ? socket_ : stray_socket_, buf.data(), n)) {
    ++counters_.strays;
  }
}

void CellNetwork::send_floods(std::int64_t now_ns, const sim::SimulatedCell& cell) {
  FloodKind kind = FloodKind::kGarbage;
  while (faults_.take_flood(now_ns, kind)) {
    send_flood(kind, cell);
  }
}

void CellNetwork::send_flood(FloodKind kind, const sim::SimulatedCell& cell) {
  std::array<char, kMaxRobBytes> buf{};
  std::size_t n = 0;
  if (kind == FloodKind::kGarbage) {
    static constexpr std::string_view kGarbage = "<Rob><IPOC>12</Rob> not RSI\n";
    n = kGarbage.copy(buf.data(), buf.size());
  } else {
    // A well-formed <Rob> that repeats one old IPOC: it can open no session.
    RobValues v;
    v.ipoc = config_.first_ipoc;
    v.rist = cell.reported_pose();
    v.rsol = cell.plant().program_pose();
    n = writer_.format(v, buf.data(), buf.size());
  }
  if (send_beside(kind == FloodKind::kForeign ? foreign_socket_ : stray_socket_, buf.data(), n)) {
    ++counters_.flood;
  }
}

bool CellNetwork::send_beside(net::UdpSocket& from, const char* bytes, std::size_t n) {
  if (n > 0 && from.send_to(bytes, n, config_.mposd)) {
    return true;
  }
  ++counters_.send_errors;
  return false;
}

std::int64_t CellNetwork::next_due_ns() const {
  const std::int64_t flood = faults_.next_flood_ns();
  return held_back_.empty() ? flood : std::min(flood, held_back_.front().due_ns);
}

}  // namespace mpos::cellsim
