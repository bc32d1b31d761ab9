#include "rsi_judge.hpp"

#include <algorithm>

#include "mpos/rsi/sensor_reply_parser.hpp"
#include "stamped_receive.hpp"

namespace mpos::cellsim {

namespace {

// Limit violations logged one by one; the rest are counted in the status.
constexpr std::uint64_t kLoggedViolations = 10;

// The tags mposd writes in <Sen>: the program's status, done and fault flags, as configured.
std::vector<std::string> output_tags(const CellSimConfig& c) {
  std::vector<std::string> tags;
  for (const std::string* t : {&c.status_tag, &c.done_tag, &c.fault_tag}) {
    if (!t->empty()) {
      tags.push_back(*t);
    }
  }
  return tags;
}

int index_of(const std::vector<std::string>& tags, const std::string& tag) {
  if (tag.empty()) {
    return -1;
  }
  const auto it = std::find(tags.begin(), tags.end(), tag);
  return it == tags.end() ? -1 : static_cast<int>(it - tags.begin());
}

}  // namespace

RsiJudge::RsiJudge(const CellSimConfig& config, Counters& counters,
                   std::vector<std::string>& events)
    : config_(config),
      counters_(counters),
      events_(events),
      layout_(config.sensor_type, rsi::TagSet(std::span<const std::string>(output_tags(config)))),
      monitor_(config.limits, static_cast<double>(config.cycle_ms) / 1000.0),
      ring_(kRingSize),
      rx_(65536),
      status_index_(index_of(output_tags(config), config.status_tag)),
      done_index_(index_of(output_tags(config), config.done_tag)),
      fault_index_(index_of(output_tags(config), config.fault_tag)) {}

SentPacket& RsiJudge::open(std::uint64_t cycle, std::uint64_t ipoc) {
  SentPacket& p = ring_[cycle % kRingSize];
  p = SentPacket{};
  p.cycle = cycle;
  p.ipoc = ipoc;
  return p;
}

SentPacket* RsiJudge::packet_of_cycle(std::uint64_t cycle) {
  SentPacket& p = ring_[cycle % kRingSize];
  return p.cycle == cycle ? &p : nullptr;
}

SentPacket* RsiJudge::find_packet(std::uint64_t ipoc) {
  const auto step = static_cast<std::uint64_t>(config_.cycle_ms);
  if (ipoc < config_.first_ipoc || (ipoc - config_.first_ipoc) % step != 0) {
    return nullptr;
  }
  return packet_of_cycle((ipoc - config_.first_ipoc) / step);
}

void RsiJudge::drain(int fd) {
  while (true) {
    std::size_t size = 0;
    std::int64_t arrival = 0;
    const StampedStatus st = receive_stamped(fd, rx_.data(), rx_.size(), size, arrival);
    if (st == StampedStatus::kNothing || st == StampedStatus::kError) {
      return;
    }
    if (st == StampedStatus::kTruncated) {
      ++counters_.malformed;
      continue;
    }
    take(std::string_view(rx_.data(), size), arrival);
  }
}

void RsiJudge::take(std::string_view datagram, std::int64_t arrival_rt_ns) {
  rsi::ParsedSensorReply reply;
  if (rsi::parse_sensor_reply(datagram, layout_, reply) != rsi::ParseResult::ok) {
    ++counters_.malformed;
    return;
  }
  SentPacket* p = find_packet(reply.ipoc);
  if (p == nullptr || !p->expected || !p->on_wire) {
    ++counters_.wrong_ipoc;
    return;
  }
  if (p->abandoned) {
    return;  // RSI went off before its deadline: nobody is waiting for it any more
  }
  if (p->answered) {
    ++counters_.duplicate;
    return;
  }
  p->answered = true;
  p->latency_ns = arrival_rt_ns - p->sent_rt_ns;
  if (reply.type.view() != config_.sensor_type) {
    ++counters_.wrong_type;  // a KRC drops it: the packet will count late
    return;
  }
  if (p->decided || arrival_rt_ns > p->due_rt_ns) {
    ++counters_.late_arrived;
    if (p->decided && counters_.missing > 0) {
      --counters_.missing;  // counted missing at its deadline; it did come after all
    }
    return;
  }
  p->taken = true;
  p->arrival_rt_ns = arrival_rt_ns;
  for (Eigen::Index d = 0; d < 6; ++d) {
    p->rkorr[d] = reply.has_correction ? reply.correction[static_cast<std::size_t>(d)] : 0.0;
  }
  Flags f = flags_;
  f.received = true;
  const auto read = [&reply](int index, double& into) {
    if (index >= 0 && reply.has_tag(static_cast<std::size_t>(index))) {
      into = reply.tag_values[static_cast<std::size_t>(index)];
    }
  };
  read(status_index_, f.status);
  read(done_index_, f.done);
  read(fault_index_, f.fault);
  p->flags = f;
}

Verdict RsiJudge::judge(SentPacket& p, std::int64_t now_ns) {
  p.decided = true;
  if (p.taken) {
    ++counters_.answers;
    counters_.consecutive_late = 0;
    const PoseVector next = config_.relative ? PoseVector(held_ + p.rkorr) : p.rkorr;
    max_step_ = max_step_.cwiseMax((next - held_).cwiseAbs());
    const std::uint64_t violations = monitor_.report().total();
    monitor_.taken(held_, next, p.ipoc, now_ns);
    if (monitor_.report().total() > violations && violations < kLoggedViolations) {
      events_.push_back("limit violated: the answer to IPOC " + std::to_string(p.ipoc) +
                        " moved the correction from " + pose_text(held_) + " to " +
                        pose_text(next));
    }
    held_ = next;
    max_total_ = max_total_.cwiseMax(held_.cwiseAbs());
    last_rkorr_ = p.rkorr;
    flags_ = p.flags;
    last_latency_ns_ = p.latency_ns;
    max_latency_ns_ = std::max(max_latency_ns_, p.latency_ns);
    return Verdict::kTaken;
  }
  ++counters_.late;
  ++counters_.consecutive_late;
  ++session_late_;
  if (!p.answered) {
    ++counters_.missing;
  }
  // What the RKorr channel holds without a fresh value (HOLDON, docs/rsi-protocol.md §4).
  if (config_.relative) {
    if (config_.holdon) {
      held_ += last_rkorr_;
      max_total_ = max_total_.cwiseMax(held_.cwiseAbs());
    }
  } else if (!config_.holdon) {
    held_.setZero();
  }
  const bool limit = config_.late_limit > 0 &&
                     counters_.consecutive_late >= static_cast<std::uint64_t>(config_.late_limit);
  return limit ? Verdict::kLateLimit : Verdict::kLate;
}

void RsiJudge::abandon_pending() {
  for (SentPacket& p : ring_) {
    if (p.expected && !p.decided) {
      p.abandoned = true;
    }
  }
}

void RsiJudge::new_session() {
  session_late_ = 0;
  counters_.consecutive_late = 0;
}

void RsiJudge::reset_correction() {
  held_.setZero();
  last_rkorr_.setZero();
}

}  // namespace mpos::cellsim
