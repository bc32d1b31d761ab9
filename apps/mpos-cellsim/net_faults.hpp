#pragma once
// What the network between the controller and mposd does, as the `net` requests set it: to the
// controller's own <Rob> packets (lost, late, twice, reordered), and beside them (a stray copy
// with another IPOC, floods of other datagrams). The cycle thread asks it about each packet it
// sends and when a flood datagram is due; it owns no socket and sends nothing itself.

#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "commands.hpp"

namespace mpos::cellsim {

// What happens to one <Rob> packet on its way.
struct PacketFate {
  bool lost = false;
  int copies = 1;             // 2: it arrives twice
  std::int64_t delay_ns = 0;  // it is held back this long
};

// A stray copy of the next packet with another IPOC.
struct Stray {
  std::int64_t ipoc_offset = 0;
  bool same_port = false;  // from the controller's own port (else from another one)
};

class NetFaults {
 public:
  NetFaults(std::uint64_t seed, std::int64_t cycle_ns) : rng_(seed), cycle_ns_(cycle_ns) {}

  // Takes a `net` request; returns the line for the log.
  std::string apply(const Command& c, std::int64_t now_ns);

  PacketFate next_packet();
  // The stray to send with the next packet, once.
  bool take_stray(Stray& stray);
  // The kind of the flood datagram due at `now_ns`, if one is.
  bool take_flood(std::int64_t now_ns, FloodKind& kind);
  std::int64_t next_flood_ns() const {
    return flood_left_ > 0 ? next_flood_ns_ : std::numeric_limits<std::int64_t>::max();
  }

  int lose_left() const { return lose_left_; }
  int delay_left() const { return delay_left_; }
  int delay_ms() const { return delay_ms_; }
  int duplicate_left() const { return duplicate_left_; }
  int reorder_left() const { return reorder_left_; }
  int flood_left() const { return flood_left_; }

 private:
  std::mt19937_64 rng_;
  std::int64_t cycle_ns_;
  int lose_left_ = 0;
  int delay_left_ = 0;
  int delay_ms_ = 0;
  int duplicate_left_ = 0;
  int reorder_left_ = 0;
  int reorder_depth_ = 0;
  bool stray_pending_ = false;
  Stray stray_;
  int flood_left_ = 0;
  FloodKind flood_kind_ = FloodKind::kGarbage;
  std::int64_t flood_every_ns_ = 0;
  std::int64_t next_flood_ns_ = 0;
};

}  // namespace mpos::cellsim
