#include "mpos/socketcan/socketcan_source.hpp"

#include <linux/can/error.h>

#include <stdexcept>

namespace mpos::socketcan {

namespace {

// Frames read per poll at most: a babbling bus cannot hold the acquisition thread.
constexpr int kReadBudget = 256;

}  // namespace

const char* describe_error_class(std::uint32_t c) noexcept {
  if ((c & CAN_ERR_BUSOFF) != 0U) {
    return "CAN bus-off: the controller left the bus after too many errors";
  }
  if ((c & CAN_ERR_RESTARTED) != 0U) {
    return "CAN controller restarted after bus-off";
  }
  if ((c & CAN_ERR_BUSERROR) != 0U) {
    return "CAN bus error";
  }
  if ((c & CAN_ERR_PROT) != 0U) {
    return "CAN protocol violation (form, stuff or CRC error)";
  }
  if ((c & CAN_ERR_TRX) != 0U) {
    return "CAN transceiver fault (wiring: CAN_H/CAN_L short or open)";
  }
  if ((c & CAN_ERR_ACK) != 0U) {
    return "CAN frame not acknowledged (no other node on the bus, or wrong bitrate)";
  }
  if ((c & CAN_ERR_CRTL) != 0U) {
    return "CAN controller problem (error-warning/passive, or its receive buffer overflowed)";
  }
  if ((c & CAN_ERR_LOSTARB) != 0U) {
    return "CAN arbitration lost";
  }
  if ((c & CAN_ERR_TX_TIMEOUT) != 0U) {
    return "CAN transmit timeout";
  }
  return "CAN error frame";
}

SocketCanSource::SocketCanSource(SocketCanConfig config, std::unique_ptr<CanPort> port)
    : config_(std::move(config)), port_(std::move(port)) {
  if (port_ == nullptr) {
    throw std::invalid_argument(config_.where + ": a CAN source needs a port");
  }
  if (config_.channels.empty() || config_.channels.size() > kMaxSignals) {
    throw std::invalid_argument(config_.where + ": a CAN source needs 1..64 signals");
  }
  for (const CanChannel& c : config_.channels) {
    const std::string problem = check(c.layout);
    if (!problem.empty()) {
      throw std::invalid_argument(config_.where + ": " + problem);
    }
    if (c.frame_index >= kMaxSignals) {
      throw std::invalid_argument(config_.where + ": frame slot out of range");
    }
  }
  for (const CanRequest& r : config_.requests) {
    if (r.period_ns <= 0) {
      throw std::invalid_argument(config_.where + ": a request frame needs a period above 0");
    }
  }
  request_due_ns_.assign(config_.requests.size(), 0);
}

void SocketCanSource::start() {
  const char* what = "";
  int error = 0;
  if (!port_->try_open(what, error)) {
    link_.retry_failed(what, error, 0);
    throw DeviceError(config_.where + ": CAN interface " + port_->interface() + ": " +
                      describe({what, error}));
  }
  link_.opened();
}

void SocketCanSource::stop() noexcept {
  link_.closed();
  port_->close();
}

void SocketCanSource::service(std::int64_t now_ns) noexcept {
  if (!link_.retry_due(now_ns)) {
    return;
  }
  // The RT thread no longer touches the port (the link is not open): ours to reopen.
  const char* what = "";
  int error = 0;
  if (port_->try_open(what, error)) {
    drops_seen_ = 0;
    link_.opened();
  } else {
    link_.retry_failed(what, error, now_ns);
  }
}

SourceCounters SocketCanSource::source_counters() const noexcept {
  SourceCounters c;
  c.received = received_.load(std::memory_order_relaxed);
  c.malformed = malformed_.load(std::memory_order_relaxed);
  c.lost = lost_.load(std::memory_order_relaxed);
  c.foreign = foreign_.load(std::memory_order_relaxed);
  return c;
}

void SocketCanSource::mark_all(SignalFrame& frame, SignalState state) const noexcept {
  for (const CanChannel& c : config_.channels) {
    frame.state[c.frame_index] = state;
  }
}

void SocketCanSource::take(const CanMessage& m, SignalFrame& frame) noexcept {
  bool matched = false;
  bool short_frame = false;
  for (const CanChannel& c : config_.channels) {
    if (!(c.layout.id == m.id)) {
      continue;
    }
    matched = true;
    double value = 0.0;
    if (!decode(c.layout, std::span<const std::uint8_t>(m.data.data(), m.length), value)) {
      short_frame = true;
      frame.state[c.frame_index] = SignalState::kSourceError;
      continue;
    }
    frame.values[static_cast<Eigen::Index>(c.frame_index)] = value;
    frame.sample_ns[c.frame_index] = m.received_ns;
    frame.state[c.frame_index] = SignalState::kValid;
  }
  if (!matched) {
    foreign_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (short_frame) {
    malformed_.fetch_add(1, std::memory_order_relaxed);
    link_.note("CAN frame shorter than a configured signal needs", 0);
  }
  received_.fetch_add(1, std::memory_order_relaxed);
  bus_off_.store(false, std::memory_order_relaxed);  // a frame came in: the bus works again
}

void SocketCanSource::on_error_frame(const CanMessage& m, SignalFrame& frame) noexcept {
  link_.note(describe_error_class(m.error_class), 0);
  if ((m.error_class & CAN_ERR_RESTARTED) != 0U) {
    bus_off_.store(false, std::memory_order_relaxed);
    return;  // back on the bus: each signal is valid again with its next frame
  }
  if ((m.error_class & CAN_ERR_BUSOFF) != 0U) {
    bus_off_.store(true, std::memory_order_relaxed);
  }
  // What was in flight may be lost: every signal waits for its next frame.
  mark_all(frame, SignalState::kSourceError);
}

void SocketCanSource::send_requests(std::int64_t now_ns) noexcept {
  for (std::size_t i = 0; i < config_.requests.size(); ++i) {
    std::int64_t& due = request_due_ns_[i];
    if (now_ns < due) {
      continue;
    }
    const CanRequest& r = config_.requests[i];
    // Behind by more than a period (a stall): the next one a period from now, not a burst.
    due = now_ns - due > r.period_ns ? now_ns + r.period_ns : due + r.period_ns;
    const int error = port_->write(r.message);
    if (error != 0) {
      link_.note("CAN request frame not sent (transmit queue full or bus down)", error);
    }
  }
}

void SocketCanSource::poll(std::int64_t now_ns, SignalFrame& frame) noexcept {
  if (!link_.open()) {
    if (!marked_invalid_) {
      mark_all(frame, SignalState::kSourceError);
      marked_invalid_ = true;
    }
    return;
  }
  if (marked_invalid_) {
    marked_invalid_ = false;  // reopened: each signal is valid again with its next frame
  }
  send_requests(now_ns);
  CanMessage m;
  for (int budget = 0; budget < kReadBudget; ++budget) {
    int error = 0;
    const CanRead r = port_->read(m, error);
    if (r == CanRead::kNothing) {
      break;
    }
    if (r == CanRead::kFailed) {
      link_.lost("CAN read failed (interface down or removed)", error, now_ns);
      mark_all(frame, SignalState::kSourceError);
      marked_invalid_ = true;
      return;
    }
    if (r == CanRead::kMalformed) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
    } else if (m.error) {
      on_error_frame(m, frame);
    } else {
      take(m, frame);
    }
  }
  const std::uint32_t drops = port_->kernel_drops();
  if (drops > drops_seen_) {
    lost_.fetch_add(drops - drops_seen_, std::memory_order_relaxed);
    link_.note("CAN frames dropped by the kernel (the receive queue was full)", 0);
  }
  drops_seen_ = drops;
  if (bus_off_.load(std::memory_order_relaxed)) {
    mark_all(frame, SignalState::kSourceError);
  }
}

}  // namespace mpos::socketcan
