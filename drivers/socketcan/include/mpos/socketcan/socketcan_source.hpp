#pragma once
// Signals from CAN frames on one interface (can0, vcan0): each configured signal is a field of
// a frame with a given id (can_signal.hpp), stamped with the kernel's receive time. Polled by the
// acquisition stage: drains the socket without waiting and keeps each signal's newest value.
// An error frame makes every signal of the interface invalid (kSourceError) until its next
// frame; bus-off until the bus is back (a data frame, or the controller's restart). A port that
// fails is marked lost and reopened with back-off by service(), off the RT thread.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mpos/hal/signal_source.hpp"
#include "mpos/socketcan/can_port.hpp"
#include "mpos/socketcan/can_signal.hpp"

namespace mpos::socketcan {

struct CanChannel {
  CanSignalLayout layout;
  std::size_t frame_index;  // slot in the SignalFrame
};

// A frame sent every `period_ns` for sensors that answer only when asked.
struct CanRequest {
  CanMessage message;
  std::int64_t period_ns = 0;
};

struct SocketCanConfig {
  std::string where;  // the config entry, for errors: "signals[0] 'd1'"
  std::vector<CanChannel> channels;
  std::vector<CanRequest> requests;
};

class SocketCanSource final : public SignalSource {
 public:
  // Throws std::invalid_argument naming a bad layout, or no channels.
  SocketCanSource(SocketCanConfig config, std::unique_ptr<CanPort> port);

  std::string_view kind() const noexcept override { return "can"; }
  std::string_view device() const noexcept override { return port_->interface(); }

  // Throws DeviceError naming the interface, the config entry and what failed.
  void start() override;
  void stop() noexcept override;
  void service(std::int64_t now_ns) noexcept override;
  DeviceHealth health() const noexcept override { return DeviceHealth::of(link_); }

  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override;

  // received: data frames that carried a configured signal; malformed: too short for a signal
  // it should carry; lost: frames the kernel dropped (receive queue full); foreign: frames with
  // an id no signal reads (the kernel filter should leave none).
  SourceCounters source_counters() const noexcept override;

  bool bus_off() const noexcept { return bus_off_.load(std::memory_order_relaxed); }

 private:
  void mark_all(SignalFrame& frame, SignalState state) const noexcept;
  void take(const CanMessage& m, SignalFrame& frame) noexcept;
  void on_error_frame(const CanMessage& m, SignalFrame& frame) noexcept;
  void send_requests(std::int64_t now_ns) noexcept;

  SocketCanConfig config_;
  std::unique_ptr<CanPort> port_;
  DeviceLink link_;
  std::vector<std::int64_t> request_due_ns_;
  bool marked_invalid_ = false;
  std::uint32_t drops_seen_ = 0;
  std::atomic<bool> bus_off_{false};
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> malformed_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> foreign_{0};
};

// The kernel's error-frame class bits (linux/can/error.h) in words, the most serious first.
const char* describe_error_class(std::uint32_t error_class) noexcept;

}  // namespace mpos::socketcan
