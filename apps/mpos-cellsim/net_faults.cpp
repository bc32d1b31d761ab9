#include "net_faults.hpp"

namespace mpos::cellsim {

namespace {

const char* flood_name(FloodKind k) {
  switch (k) {
    case FloodKind::kGarbage:
      return "datagrams that are not RSI, from another port of the controller's address";
    case FloodKind::kRob:
      return "<Rob> packets with one old IPOC, from another port of the controller's address";
    case FloodKind::kForeign:
      return "<Rob> packets from another address (127.0.0.2)";
  }
  return "datagrams";
}

}  // namespace

std::string NetFaults::apply(const Command& c, std::int64_t now_ns) {
  const std::string n = std::to_string(c.count);
  switch (c.kind) {
    case CommandKind::kNetLose:
      lose_left_ = c.count;
      return "net: the next " + n + " <Rob> packets are lost";
    case CommandKind::kNetDelay:
      delay_left_ = c.count;
      delay_ms_ = c.delay_ms;
      return "net: the next " + n + " <Rob> packets go out " + std::to_string(c.delay_ms) +
             " ms late";
    case CommandKind::kNetDuplicate:
      duplicate_left_ = c.count;
      return "net: the next " + n + " <Rob> packets arrive twice";
    case CommandKind::kNetReorder:
      reorder_left_ = c.count;
      reorder_depth_ = c.depth;
      return "net: the next " + n + " <Rob> packets are each held back 0.." +
             std::to_string(c.depth) + " cycles, at random";
    case CommandKind::kNetStray:
      stray_pending_ = true;
      stray_ = Stray{c.ipoc_offset, c.same_port};
      return std::string("net: a stray copy of the next <Rob> packet with IPOC ") +
             (c.ipoc_offset >= 0 ? "+" : "") + std::to_string(c.ipoc_offset) + " from " +
             (c.same_port ? "the controller's own port" : "another port");
    case CommandKind::kNetFlood:
      flood_left_ = c.count;
      flood_kind_ = c.flood;
      flood_every_ns_ = static_cast<std::int64_t>(c.delay_ms) * 1'000'000;
      next_flood_ns_ = now_ns;
      return "net: " + n + " " + flood_name(c.flood) + ", one every " + std::to_string(c.delay_ms) +
             " ms";
    default:
      return "";
  }
}

PacketFate NetFaults::next_packet() {
  PacketFate f;
  if (lose_left_ > 0) {
    --lose_left_;
    f.lost = true;
    return f;
  }
  if (duplicate_left_ > 0) {
    --duplicate_left_;
    f.copies = 2;
  }
  if (delay_left_ > 0) {
    --delay_left_;
    f.delay_ns = static_cast<std::int64_t>(delay_ms_) * 1'000'000;
  } else if (reorder_left_ > 0) {
    --reorder_left_;
    // Held k cycles and a half: it arrives between the k-th and the (k+1)-th packet after it.
    const int k = std::uniform_int_distribution<int>(0, reorder_depth_)(rng_);
    f.delay_ns = k == 0 ? 0 : k * cycle_ns_ + cycle_ns_ / 2;
  }
  return f;
}

bool NetFaults::take_stray(Stray& stray) {
  if (!stray_pending_) {
    return false;
  }
  stray_pending_ = false;
  stray = stray_;
  return true;
}

bool NetFaults::take_flood(std::int64_t now_ns, FloodKind& kind) {
  if (flood_left_ <= 0 || now_ns < next_flood_ns_) {
    return false;
  }
  --flood_left_;
  next_flood_ns_ += flood_every_ns_;
  if (next_flood_ns_ <= now_ns) {
    next_flood_ns_ = now_ns + flood_every_ns_;  // behind: skip rather than burst
  }
  kind = flood_kind_;
  return true;
}

}  // namespace mpos::cellsim
