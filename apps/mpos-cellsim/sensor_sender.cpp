#include "sensor_sender.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mpos/hal/clock.hpp"
#include "mpos/socketcan/raw_can_port.hpp"
#include "mpos/udp/signal_datagram.hpp"

namespace mpos::cellsim {

SensorSender::SensorSender(const CellSimConfig& config, sim::SimulatedCell& cell,
                           Counters& counters)
    : config_(config),
      cell_(cell),
      counters_(counters),
      readings_(config.cell.geometry.sensors.size(), std::numeric_limits<double>::quiet_NaN()),
      faults_(readings_.size(), sim::SensorFault::kNone),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / std::max(config.sensor_hz, 1e-3)))) {
  if (config_.sensors == SensorTransport::kUdp) {
    socket_ = std::make_unique<net::UdpSocket>(net::make_endpoint("0.0.0.0", 0));
  } else if (config_.sensors == SensorTransport::kCan) {
    // A sender only: no ids to receive.
    can_ = std::make_unique<CanSensorSender>(
        std::make_unique<socketcan::RawCanPort>(config_.can_interface,
                                                std::vector<socketcan::CanId>{}, config_.can_fd),
        config_.can_base_id, config_.can_fd, counters_);
  }
}

void SensorSender::sample_for_rsi() {
  if (config_.sensors == SensorTransport::kRsi) {
    read_sensors();
  }
}

void SensorSender::read_sensors() {
  const Eigen::VectorXd s = cell_.sensor_readings();
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    readings_[i] = s[static_cast<Eigen::Index>(i)];
  }
}

std::span<const double> SensorSender::rsi_values() const {
  return config_.sensors == SensorTransport::kRsi ? std::span<const double>(readings_)
                                                  : std::span<const double>();
}

void SensorSender::start(std::int64_t first_ns) {
  if (config_.sensors != SensorTransport::kRsi) {
    next_ns_ = first_ns;
  }
}

void SensorSender::send_due(std::int64_t now_ns) {
  if ((socket_ == nullptr && can_ == nullptr) || now_ns < next_ns_) {
    return;
  }
  if (socket_ != nullptr) {
    send_datagram();
  } else {
    send_can_frames(now_ns);
  }
  next_ns_ += period_ns_;
  if (next_ns_ <= now_ns) {
    next_ns_ = now_ns + period_ns_;  // behind: skip rather than burst
  }
}

std::string SensorSender::apply_can(const Command& c) {
  if (can_ == nullptr) {
    return "can: ignored, the sensors are not on CAN (--sensors can)";
  }
  return can_->apply(c);
}

void SensorSender::send_datagram() {
  read_sensors();
  udp::SignalDatagram d;
  d.sequence = sequence_++;
  d.timestamp_ns = monotonic_ns();
  d.count = static_cast<std::uint16_t>(readings_.size());
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    d.values[i] = readings_[i];
  }
  std::array<char, udp::kMaxDatagramBytes> buf{};
  const std::size_t n = udp::encode(d, buf.data(), buf.size());
  if (n > 0 && socket_->send_to(buf.data(), n, config_.udp_target)) {
    ++counters_.udp_datagrams;
  } else {
    ++counters_.send_errors;
  }
}

void SensorSender::send_can_frames(std::int64_t now_ns) {
  read_sensors();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    faults_[i] = cell_.sensor_fault(i);
  }
  can_->send(readings_, faults_, now_ns);
}

}  // namespace mpos::cellsim
