#include "can_sensor_sender.hpp"

#include <linux/can/error.h>

#include <cmath>
#include <stdexcept>

#include "mpos/hal/device_link.hpp"

namespace mpos::cellsim {

namespace {

// The value survives the trip through the frame: finite, and not saturated at the field's range
// (encode() clamps; a clamped reading is a wrong reading, so it is not sent).
bool encodes_faithfully(const socketcan::CanSignalLayout& l, double value,
                        std::span<std::uint8_t> data) noexcept {
  if (!std::isfinite(value) || !socketcan::encode(l, value, data)) {
    return false;
  }
  double back = 0.0;
  return socketcan::decode(l, data, back) && std::abs(back - value) <= 0.5 * std::abs(l.scale);
}

}  // namespace

CanSensorSender::CanSensorSender(std::unique_ptr<socketcan::CanPort> port, std::uint32_t base_id,
                                 bool fd, Counters& counters)
    : port_(std::move(port)), base_id_(base_id), fd_(fd), counters_(counters) {
  const char* what = "";
  int error = 0;
  if (!port_->try_open(what, error)) {
    throw std::runtime_error("--can-interface " + port_->interface() + ": " +
                             describe({what, error}));
  }
}

socketcan::CanSignalLayout CanSensorSender::layout(std::uint32_t base_id, std::size_t index) {
  socketcan::CanSignalLayout l;
  l.id = {base_id + static_cast<std::uint32_t>(index), false};
  l.byte_offset = 0;
  l.length = 4;
  l.order = socketcan::ByteOrder::kLittle;
  l.is_signed = true;
  l.scale = 0.001;  // µm
  return l;
}

void CanSensorSender::send(std::span<const double> readings,
                           std::span<const sim::SensorFault> faults, std::int64_t now_ns) noexcept {
  if (bus_off_pending_) {
    bus_off_pending_ = false;
    bus_off_ = true;
    bus_off_until_ns_ = now_ns + bus_off_ns_;
    send_error_frame(CAN_ERR_BUSOFF);
    return;
  }
  if (bus_off_) {
    if (now_ns < bus_off_until_ns_) {
      return;  // off the bus: nothing goes out
    }
    bus_off_ = false;
    send_error_frame(CAN_ERR_RESTARTED);
  }
  if (errors_left_ > 0) {
    --errors_left_;
    send_error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR);
    return;
  }
  for (std::size_t i = 0; i < readings.size(); ++i) {
    if (i < faults.size() && faults[i] == sim::SensorFault::kDead) {
      continue;  // a dead sensor is silent
    }
    send_value(i, readings[i]);
  }
}

void CanSensorSender::send_value(std::size_t index, double value) noexcept {
  const socketcan::CanSignalLayout l = layout(base_id_, index);
  socketcan::CanMessage m;
  m.id = l.id;
  m.fd = fd_;
  m.length = 8;  // a full classic frame; the value in bytes 0..3, the rest zero
  if (!encodes_faithfully(l, value, std::span<std::uint8_t>(m.data.data(), m.length))) {
    ++counters_.can_unencodable;
    return;
  }
  if (port_->write(m) == 0) {
    ++counters_.can_frames;
  } else {
    ++counters_.send_errors;
  }
}

void CanSensorSender::send_error_frame(std::uint32_t error_class) noexcept {
  // Error frames are classic frames of 8 bytes with the class in the id (linux/can/error.h),
  // also on a CAN FD bus.
  socketcan::CanMessage m;
  m.error = true;
  m.error_class = error_class;
  m.length = CAN_ERR_DLC;
  if ((error_class & CAN_ERR_PROT) != 0U) {
    m.data[2] = CAN_ERR_PROT_FORM;
  }
  if (port_->write(m) == 0) {
    ++counters_.can_error_frames;
  } else {
    ++counters_.send_errors;
  }
}

std::string CanSensorSender::apply(const Command& c) {
  if (c.kind == CommandKind::kCanError) {
    errors_left_ = c.count;
    return "can: an error frame in place of the data in each of the next " +
           std::to_string(c.count) + " sensor periods";
  }
  if (c.kind == CommandKind::kCanBusOff) {
    bus_off_ns_ = static_cast<std::int64_t>(c.delay_ms) * 1'000'000;
    bus_off_pending_ = true;
    return "can: bus-off for " + std::to_string(c.delay_ms) + " ms from the next sensor period";
  }
  return "can: not a CAN request";
}

}  // namespace mpos::cellsim
