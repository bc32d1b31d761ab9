#include "signal_sources.hpp"

#include <iostream>
#include <map>

#include "mpos/replay/trace_replay_source.hpp"
#include "mpos/socketcan/raw_can_port.hpp"
#include "mpos/socketcan/socketcan_source.hpp"
#include "mpos/v4l2/camera_signal_source.hpp"

namespace mpos::daemon {

namespace {

std::string label(const SignalSource& s) {
  std::string text(s.kind());
  if (!s.device().empty()) {
    text += " ";
    text += s.device();
  }
  return text;
}

// One CAN source per interface, with every signal on it.
void add_can_sources(const config::DaemonConfig& cfg,
                     std::vector<std::unique_ptr<SignalSource>>& out) {
  struct Bus {
    socketcan::SocketCanConfig config;
    std::vector<socketcan::CanId> ids;
    bool fd = false;
  };
  std::map<std::string, Bus> buses;
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    const config::SignalConfig& s = cfg.signals[i];
    if (s.source != config::SourceKind::kCan) {
      continue;
    }
    Bus& bus = buses[s.can.interface];
    if (bus.config.where.empty()) {
      bus.config.where = s.where;
    }
    bus.config.channels.push_back({s.can.layout, i});
    bus.ids.push_back(s.can.layout.id);
    bus.fd = bus.fd || s.can.fd;
    if (s.can.has_request) {
      socketcan::CanRequest r;
      r.message = s.can.request;
      r.period_ns = static_cast<std::int64_t>(s.can.request_period_ms * 1e6);
      // Two signals of one sensor name the same request: it goes out once.
      bool known = false;
      for (const socketcan::CanRequest& q : bus.config.requests) {
        known = known || (q.message.id == r.message.id && q.message.length == r.message.length &&
                          q.message.data == r.message.data && q.period_ns == r.period_ns);
      }
      if (!known) {
        bus.config.requests.push_back(r);
      }
    }
  }
  for (auto& [name, bus] : buses) {
    out.push_back(std::make_unique<socketcan::SocketCanSource>(
        std::move(bus.config), std::make_unique<socketcan::RawCanPort>(name, bus.ids, bus.fd)));
  }
}

}  // namespace

SignalSources::SignalSources(const config::DaemonConfig& cfg, rt::AcquisitionStage& acquisition) {
  std::vector<udp::ChannelMap> udp_channels;
  std::vector<replay::ReplayChannel> replay_channels;
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    const config::SignalConfig& s = cfg.signals[i];
    if (s.source == config::SourceKind::kUdpStream) {
      udp_channels.push_back({static_cast<std::size_t>(s.channel), i});
    } else if (s.source == config::SourceKind::kReplay) {
      replay_channels.push_back({s.column, i});
    }
  }
  if (!udp_channels.empty()) {
    std::vector<net::Endpoint> senders;
    for (const config::UdpSender& s : cfg.udp_stream.senders) {
      senders.push_back(net::make_endpoint(s.address, s.port));
    }
    auto udp = std::make_unique<udp::UdpSignalSource>(
        net::make_endpoint(cfg.udp_stream.listen_address, cfg.udp_stream.port), udp_channels,
        senders);
    udp_ = udp.get();
    owned_.push_back(std::move(udp));
  }
  if (!replay_channels.empty()) {
    Trace replayed = read_trace(cfg.replay.trace);
    for (const std::string& w : replayed.warnings) {
      std::cerr << "mposd: warning: replay trace: " << w << "\n";
    }
    owned_.push_back(std::make_unique<replay::TraceReplaySource>(std::move(replayed),
                                                                 replay_channels, cfg.replay.loop));
  }
  add_can_sources(cfg, owned_);
  where_.resize(owned_.size());
  for (const config::CameraSetup& camera : cfg.cameras) {
    owned_.push_back(std::make_unique<v4l2::CameraSignalSource>(camera.config));
    where_.push_back(camera.where);
  }
  for (const auto& s : owned_) {
    acquisition.add_source(s.get());
  }
}

void SignalSources::start() {
  for (std::size_t i = 0; i < owned_.size(); ++i) {
    try {
      owned_[i]->start();
    } catch (const DeviceError& e) {
      if (where_[i].empty()) {
        throw;
      }
      throw DeviceError(where_[i] + ": " + e.what());
    }
    last_state_.push_back(owned_[i]->health().state);
  }
}

void SignalSources::service(std::int64_t now_ns) {
  for (std::size_t i = 0; i < owned_.size() && i < last_state_.size(); ++i) {
    SignalSource& s = *owned_[i];
    s.service(now_ns);
    const DeviceHealth h = s.health();
    if (h.state == last_state_[i]) {
      continue;
    }
    if (h.state == DeviceState::kOpen) {
      std::cerr << "mposd: signal source " << label(s) << " is back (reopen " << h.reopens << ")\n";
    } else if (last_state_[i] == DeviceState::kOpen) {
      std::cerr << "mposd: signal source " << label(s) << " lost: " << describe(h.last_problem)
                << "; its signals are invalid, reopening with back-off\n";
    }
    last_state_[i] = h.state;
  }
}

void SignalSources::stop() noexcept {
  for (const auto& s : owned_) {
    s->stop();
  }
}

telemetry::SourceStatus source_status(const SignalSource& source) {
  return device_status(source, source.source_counters());
}

telemetry::SourceStatus device_status(const DeviceLifecycle& device, const SourceCounters& counts) {
  telemetry::SourceStatus s;
  s.kind = std::string(device.kind());
  s.counters = counts;
  s.device = std::string(device.device());
  const DeviceHealth h = device.health();
  s.state = to_string(h.state);
  s.errors = h.errors;
  s.reopens = h.reopens;
  s.last_error = h.errors > 0 || h.state != DeviceState::kOpen ? describe(h.last_problem) : "";
  return s;
}

}  // namespace mpos::daemon
