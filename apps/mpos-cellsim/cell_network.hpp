#pragma once
// The controller's side of the network to mposd, with the faults the `net` requests set
// (net_faults.hpp decides them): the controller's socket, each <Rob> packet sent as its fate has
// it (lost, held back for `net delay`/`net reorder`, twice for `net dup`), the stray copy of
// `net stray` right behind its packet, and the datagrams of `net flood` from other ports or
// another address. It counts what went out and what the sockets refused.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

#include "cellsim_types.hpp"
#include "commands.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/sim/simulated_cell.hpp"
#include "net_faults.hpp"
#include "rob_packet.hpp"
#include "rsi_judge.hpp"
#include "stamped_receive.hpp"

namespace mpos::cellsim {

class CellNetwork {
 public:
  // Binds the controller's socket (--local-port) and two for strays and floods; throws
  // std::runtime_error naming the address. `writer` formats strays and floods; it and
  // `counters` must outlive the network.
  CellNetwork(const CellSimConfig& config, const RobPacketWriter& writer, Counters& counters);

  // Takes a `net` request at `now_ns`; returns the line for the log.
  std::string apply(const Command& c, std::int64_t now_ns) { return faults_.apply(c, now_ns); }

  // Sends the `n` bytes of packet `p` (values `v`, scheduled at `scheduled`, stamped `rt_ns`
  // on CLOCK_REALTIME just before) as its fate has it; `n` 0: it did not fit (a send error).
  // A packet that goes out now is marked on the wire in `p`. Returns whether it went out or
  // is held back (lost and refused ones did not).
  bool send(const RobValues& v, const char* bytes, std::size_t n, SentPacket& p,
            std::int64_t scheduled, std::int64_t rt_ns);
  // Sends the held-back packets due by `now_ns`; `on_wire(cycle, sent_rt_ns)` is called for
  // each that went out.
  template <typename OnWire>
  void send_held_back(std::int64_t now_ns, OnWire&& on_wire);
  // Sends the flood datagrams due by `now_ns`; a <Rob> one carries the arm's pose of `cell`.
  void send_floods(std::int64_t now_ns, const sim::SimulatedCell& cell);
  // When something of the above falls due next (CLOCK_MONOTONIC).
  std::int64_t next_due_ns() const;

  const NetFaults& faults() const { return faults_; }
  int fd() const { return socket_.fd(); }  // where mposd's answers arrive
  net::Endpoint local() const { return socket_.local(); }

 private:
  struct HeldBack {
    std::int64_t due_ns;  // CLOCK_MONOTONIC
    std::uint64_t cycle;
    std::string bytes;
  };

  void send_stray(const RobValues& v, const Stray& stray);
  void send_flood(FloodKind kind, const sim::SimulatedCell& cell);
  // Sends a datagram beside the packets: true when it went out, else it counts a send error.
  bool send_beside(net::UdpSocket& from, const char* bytes, std::size_t n);

  const CellSimConfig& config_;
  const RobPacketWriter& writer_;
  Counters& counters_;
  net::UdpSocket stray_socket_;    // another port of the controller's address
  net::UdpSocket foreign_socket_;  // another address (127.0.0.2)
  net::UdpSocket socket_;          // the controller's own
  NetFaults faults_;
  std::deque<HeldBack> held_back_;  // by due time
};

template <typename OnWire>
void CellNetwork::send_held_back(std::int64_t now_ns, OnWire&& on_wire) {
  while (!held_back_.empty() && held_back_.front().due_ns <= now_ns) {
    const HeldBack& d = held_back_.front();
    const std::int64_t sent = realtime_ns();  // before the call, as in send()
    if (socket_.send_to(d.bytes.data(), d.bytes.size(), config_.mposd)) {
      ++counters_.packets;
      on_wire(d.cycle, sent);
    } else {
      ++counters_.send_errors;
    }
    held_back_.pop_front();
  }
}

}  // namespace mpos::cellsim
