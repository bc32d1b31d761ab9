#include "mpos/udp/udp_signal_source.hpp"

#include <algorithm>
#include <stdexcept>

namespace mpos::udp {

namespace {
constexpr std::uint64_t kRestartGap = 1000;
}  // namespace

UdpSignalSource::UdpSignalSource(const net::Endpoint& listen,
                                 const std::vector<ChannelMap>& channels,
                                 const std::vector<net::Endpoint>& senders)
    : socket_(listen) {
  if (senders.empty() || senders.size() > kMaxSenders) {
    throw std::invalid_argument("a UDP signal source needs 1.." + std::to_string(kMaxSenders) +
                                " allowed senders");
  }
  for (const net::Endpoint& e : senders) {
    senders_[sender_count_++] = e;
  }
  if (channels.empty() || channels.size() > kMaxSignals) {
    throw std::invalid_argument("a UDP signal source needs 1..64 channels");
  }
  for (const ChannelMap& c : channels) {
    if (c.channel >= kMaxValues || c.frame_index >= kMaxSignals) {
      throw std::invalid_argument("UDP channel " + std::to_string(c.channel) + " is out of range");
    }
    channels_[channel_count_++] = c;
    highest_channel_ = std::max(highest_channel_, c.channel);
  }
}

bool UdpSignalSource::allowed(const net::Endpoint& from) const noexcept {
  for (std::size_t i = 0; i < sender_count_; ++i) {
    const net::Endpoint& s = senders_[i];
    if (s.same_host(from) && (s.addr.sin_port == 0 || s.addr.sin_port == from.addr.sin_port)) {
      return true;
    }
  }
  return false;
}

void UdpSignalSource::poll(std::int64_t now_ns, SignalFrame& frame) noexcept {
  SignalDatagram latest;
  bool have = false;
  // Drain everything that arrived since the last cycle; the newest valid datagram wins.
  for (int budget = 0; budget < 64; ++budget) {
    std::size_t size = 0;
    net::Endpoint from;
    const net::RecvStatus st = socket_.receive(buffer_.data(), buffer_.size(), size, from, 0);
    if (st == net::RecvStatus::kNothing || st == net::RecvStatus::kError) {
      break;
    }
    if (!allowed(from)) {
      counters_.foreign.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    SignalDatagram d;
    if (st == net::RecvStatus::kTruncated || decode(buffer_.data(), size, d) != DecodeResult::kOk ||
        d.count <= highest_channel_) {
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    // A sequence far behind is a sender that restarted, not a late datagram.
    const bool restarted = seen_any_ && d.sequence + kRestartGap < last_sequence_;
    if (seen_any_ && d.sequence <= last_sequence_ && !restarted) {
      counters_.stale.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (seen_any_ && !restarted && d.sequence > last_sequence_ + 1) {
      counters_.lost.fetch_add(d.sequence - last_sequence_ - 1, std::memory_order_relaxed);
    }
    seen_any_ = true;
    last_sequence_ = d.sequence;
    counters_.datagrams.fetch_add(1, std::memory_order_relaxed);
    latest = d;
    have = true;
  }
  if (!have) {
    return;  // the acquisition stage notices the age of the last values
  }
  for (std::size_t i = 0; i < channel_count_; ++i) {
    const ChannelMap& c = channels_[i];
    frame.values[static_cast<Eigen::Index>(c.frame_index)] = latest.values[c.channel];
    frame.sample_ns[c.frame_index] = now_ns;
    frame.state[c.frame_index] = SignalState::kValid;
  }
}

}  // namespace mpos::udp
