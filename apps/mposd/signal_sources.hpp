#pragma once
// The signal sources mposd reads besides the robot's own RSI tags, built from the config's
// signals: the UDP stream, a replayed trace, one CAN source per interface, one source per
// camera. Owns them, starts them (a missing device stops start-up with its name and config
// line), services them from the
// main loop (a lost device is reopened with back-off and its loss and return are logged) and
// stops them.

#include <memory>
#include <string>
#include <vector>

#include "daemon_config.hpp"
#include "mpos/hal/signal_source.hpp"
#include "mpos/rt/acquisition_stage.hpp"
#include "mpos/telemetry/records.hpp"
#include "mpos/udp/udp_signal_source.hpp"

namespace mpos::daemon {

class SignalSources {
 public:
  // Builds the sources and adds them to `acquisition` (after whatever it already has). Throws
  // with what is wrong (a port in use, a trace that lacks a column).
  SignalSources(const config::DaemonConfig& cfg, rt::AcquisitionStage& acquisition);

  void start();  // throws DeviceError
  void service(std::int64_t now_ns);
  void stop() noexcept;

  const udp::UdpSignalSource* udp() const noexcept { return udp_; }

 private:
  std::vector<std::unique_ptr<SignalSource>> owned_;
  // Per source, where it was configured, for a start error that does not say it; empty for a
  // source that names its config entry itself.
  std::vector<std::string> where_;
  std::vector<DeviceState> last_state_;
  const udp::UdpSignalSource* udp_ = nullptr;
};

// A source's counts and device health as status and DDS show them.
telemetry::SourceStatus source_status(const SignalSource& source);
// Any device's (the handshake lines too), with the counts given.
telemetry::SourceStatus device_status(const DeviceLifecycle& device, const SourceCounters& counts);

}  // namespace mpos::daemon
