#pragma once
// --sensors can: each simulated sensor as a CAN distance sensor on its own frame. Sensor i sends
// id base + i (standard 11-bit id), its reading in bytes 0..3 as a little-endian signed int32 in
// µm, written with the driver's own codec (mpos/socketcan/can_signal.hpp), so mposd reads it
// with {id: base+i, bytes: 4, signed: true, scale: 0.001}.
//
// What a real sensor on a real bus would show for the simulator's faults:
//   - a dead sensor sends nothing (mposd sees its frames stop);
//   - a reading that cannot be encoded (NaN: no target; or beyond the int32 field) is not sent
//     either, rather than a made-up or saturated number; it is counted (can_unencodable);
//   - `can error N`: each of the next N sensor periods puts one error frame (a bus error that
//     destroyed the period's frames) on the bus in place of its data frames;
//   - `can busoff MS`: a bus-off error frame, MS ms of silence, then the controller's
//     "restarted" error frame and data again.
// Called from the cycle thread only; sending never waits or allocates.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "cellsim_types.hpp"
#include "commands.hpp"
#include "mpos/sim/simulated_cell.hpp"
#include "mpos/socketcan/can_port.hpp"
#include "mpos/socketcan/can_signal.hpp"

namespace mpos::cellsim {

class CanSensorSender {
 public:
  // Opens `port`; throws std::runtime_error naming the interface and what failed (missing,
  // down, not CAN FD when `fd`). `counters` must outlive the sender.
  CanSensorSender(std::unique_ptr<socketcan::CanPort> port, std::uint32_t base_id, bool fd,
                  Counters& counters);

  // Where sensor `index`'s value sits: what mposd's signal config must say.
  static socketcan::CanSignalLayout layout(std::uint32_t base_id, std::size_t index);

  // One sensor period: a frame per sensor that has a value to send (see above).
  void send(std::span<const double> readings, std::span<const sim::SensorFault> faults,
            std::int64_t now_ns) noexcept;

  // Takes a `can error` or `can busoff` request; returns the line for the log.
  std::string apply(const Command& c);

  int error_periods_left() const noexcept { return errors_left_; }
  bool bus_off() const noexcept { return bus_off_ || bus_off_pending_; }

 private:
  void send_error_frame(std::uint32_t error_class) noexcept;
  void send_value(std::size_t index, double value) noexcept;

  std::unique_ptr<socketcan::CanPort> port_;
  std::uint32_t base_id_;
  bool fd_;
  Counters& counters_;
  int errors_left_ = 0;
  std::int64_t bus_off_ns_ = 0;  // the length of the pending or current bus-off
  std::int64_t bus_off_until_ns_ = 0;
  bool bus_off_pending_ = false;  // starts with the next period
  bool bus_off_ = false;
};

}  // namespace mpos::cellsim
