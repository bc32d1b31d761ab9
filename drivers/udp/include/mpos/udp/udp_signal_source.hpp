#pragma once
// Signals from the UDP signal stream (signal_datagram.hpp): each configured signal takes one
// channel (value index) of the datagrams arriving on one socket. Polled by the acquisition
// stage; drains the socket without waiting and keeps the newest datagram. Only datagrams from
// the configured senders count: a datagram from anyone else is dropped unread and counted.

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "mpos/hal/signal_source.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/udp/signal_datagram.hpp"

namespace mpos::udp {

struct ChannelMap {
  std::size_t channel;      // index in the datagram's values
  std::size_t frame_index;  // slot in the SignalFrame
};

// Senders a stream accepts at most.
inline constexpr std::size_t kMaxSenders = 16;

struct StreamCounters {
  std::atomic<std::uint64_t> datagrams{0};  // accepted
  std::atomic<std::uint64_t> malformed{0};  // rejected by decode, or too short for a channel
  std::atomic<std::uint64_t> lost{0};       // missing sequence numbers
  std::atomic<std::uint64_t> stale{0};      // arrived after a newer one: dropped
  std::atomic<std::uint64_t> foreign{0};    // from a sender not allowed: dropped unread
};

class UdpSignalSource final : public SignalSource {
 public:
  // Binds at construction (throws std::runtime_error on failure). `senders` are the only ones
  // whose datagrams are read, 1..kMaxSenders of them; a sender with port 0 stands for every
  // port of its address. Throws std::invalid_argument for bad channels or senders.
  UdpSignalSource(const net::Endpoint& listen, const std::vector<ChannelMap>& channels,
                  const std::vector<net::Endpoint>& senders);

  std::string_view kind() const noexcept override { return "udp"; }
  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override;

  const StreamCounters& counters() const noexcept { return counters_; }
  // received: datagrams accepted.
  SourceCounters source_counters() const noexcept override {
    return {counters_.datagrams.load(std::memory_order_relaxed),
            counters_.malformed.load(std::memory_order_relaxed),
            counters_.lost.load(std::memory_order_relaxed),
            counters_.stale.load(std::memory_order_relaxed),
            counters_.foreign.load(std::memory_order_relaxed)};
  }
  net::Endpoint local() const { return socket_.local(); }

 private:
  bool allowed(const net::Endpoint& from) const noexcept;

  net::UdpSocket socket_;
  std::array<net::Endpoint, kMaxSenders> senders_{};
  std::size_t sender_count_ = 0;
  std::array<ChannelMap, kMaxSignals> channels_{};
  std::size_t channel_count_ = 0;
  std::size_t highest_channel_ = 0;
  bool seen_any_ = false;
  std::uint64_t last_sequence_ = 0;
  StreamCounters counters_;
  std::array<char, kMaxDatagramBytes + 1> buffer_{};
};

}  // namespace mpos::udp
