#pragma once
// The simulated sensors' way to mposd: with --sensors rsi their readings, sampled once a cycle,
// ride in the <Rob> packet's sensor tags; with --sensors udp they go out as MPSG datagrams
// (udp/signal_datagram.hpp), with --sensors can as CAN frames (can_sensor_sender.hpp), at
// --sensor-hz on a schedule of their own. Either way the latest readings are what the status
// and the CSV show.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "can_sensor_sender.hpp"
#include "cellsim_types.hpp"
#include "commands.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/sim/simulated_cell.hpp"

namespace mpos::cellsim {

class SensorSender {
 public:
  // With --sensors udp, binds the socket the datagrams go out from; with --sensors can, opens
  // the CAN interface (throws std::runtime_error when it is missing or down). `cell` and
  // `counters` must outlive the sender.
  SensorSender(const CellSimConfig& config, sim::SimulatedCell& cell, Counters& counters);

  // --sensors rsi: samples the sensors for this cycle's <Rob>.
  void sample_for_rsi();
  // The values for the <Rob> sensor tags: empty with --sensors udp.
  std::span<const double> rsi_values() const;
  // The latest readings, one per sensor (NaN before the first).
  const std::vector<double>& readings() const { return readings_; }

  // --sensors udp or can: the first datagram (frames) due at `first_ns` (CLOCK_MONOTONIC).
  void start(std::int64_t first_ns);
  std::int64_t next_due_ns() const { return next_ns_; }
  // Sends the datagram due by `now_ns`, if one is; a sender that has fallen behind skips
  // rather than bursts.
  void send_due(std::int64_t now_ns);

  // A `can error` or `can busoff` request; returns the line for the log.
  std::string apply_can(const Command& c);
  // --sensors can: null otherwise.
  const CanSensorSender* can() const { return can_.get(); }

 private:
  void read_sensors();
  void send_datagram();
  void send_can_frames(std::int64_t now_ns);

  const CellSimConfig& config_;
  sim::SimulatedCell& cell_;
  Counters& counters_;
  std::unique_ptr<net::UdpSocket> socket_;  // --sensors udp only
  std::unique_ptr<CanSensorSender> can_;    // --sensors can only
  std::vector<double> readings_;
  std::vector<sim::SensorFault> faults_;  // --sensors can: as of the latest frames
  std::int64_t period_ns_;
  std::int64_t next_ns_ = std::numeric_limits<std::int64_t>::max();  // never, until start()
  std::uint64_t sequence_ = 0;
};

}  // namespace mpos::cellsim
