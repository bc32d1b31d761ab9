#pragma once
// How the publisher and the subscriber join DDS. Both sides take the same struct; see
// telemetry/README.md for the QoS each topic gets.

#include <cstdint>
#include <string>

namespace mpos::telemetry {

struct TelemetryConfig {
  // The DDS domain. One process can hold publishers and subscribers of several domains; those of
  // one domain share its configuration (a second one with a different configuration is refused).
  std::uint32_t domain_id = 0;
  // The network interface (name, or an IP address) DDS uses, and only that one. A loopback
  // interface gets unicast discovery to 127.0.0.1 (it has no multicast). Empty: Cyclone's choice.
  std::string interface = "lo";
  // Extra Cyclone DDS configuration (XML fragments and/or file URIs, as CYCLONEDDS_URI takes
  // them), applied after mpos's own settings, so it can override them.
  std::string dds_config_xml;
  // Publisher: publish every Nth Cycle (≤ 1: every cycle).
  int cycle_decimation = 1;
  // Publisher: the key of every sample it writes. Subscriber: take only this daemon's samples;
  // empty takes every daemon's.
  std::string daemon_id = "mposd";
  // The DDS partition both sides use; empty is the default partition. Lets tests (or two cells
  // on one network) keep apart within one domain.
  std::string partition;
  // Cycle over reliable QoS instead of best-effort (for lossless recording and tests). A
  // reliable publisher also serves best-effort subscribers; a reliable subscriber matches only
  // reliable publishers.
  bool reliable_cycles = false;
  // Cycle history depth: of each subscriber's reader, and of a reliable publisher's writer
  // (what it can still resend). A best-effort publisher keeps only the last cycle.
  int cycle_history = 256;
};

using PublisherConfig = TelemetryConfig;
using SubscriberConfig = TelemetryConfig;

}  // namespace mpos::telemetry
