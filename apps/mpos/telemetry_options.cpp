#include "telemetry_options.hpp"

#include <atomic>

namespace mpos::cli {

namespace {

// Lock-free, so the handler may store to it.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int /*signal*/) { g_stop.store(true, std::memory_order_relaxed); }

}  // namespace

void add_telemetry_options(CLI::App* cmd, telemetry::TelemetryConfig& config) {
  cmd->add_option("--domain", config.domain_id, "DDS domain id mposd publishes in")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  cmd->add_option("--interface", config.interface,
                  "Network interface (name or address) DDS uses; empty: Cyclone's choice")
      ->capture_default_str();
  cmd->add_option("--partition", config.partition, "DDS partition (default: the default one)");
  cmd->add_option("--daemon", config.daemon_id,
                  "Take only this daemon's samples (mposd's daemon_id); empty: every daemon's")
      ->capture_default_str();
  cmd->add_option("--dds-config", config.dds_config_xml,
                  "Extra Cyclone DDS configuration (XML or file URIs, as CYCLONEDDS_URI)");
}

std::string describe_telemetry(const telemetry::TelemetryConfig& config) {
  std::string text =
      "DDS domain " + std::to_string(config.domain_id) + ", interface " +
      (config.interface.empty() ? std::string("(Cyclone's choice)") : config.interface) + ", " +
      (config.partition.empty() ? std::string("default partition")
                                : "partition '" + config.partition + "'") +
      ", " +
      (config.daemon_id.empty() ? std::string("any daemon") : "daemon '" + config.daemon_id + "'");
  return text;
}

StopOnSignal::StopOnSignal() {
  g_stop.store(false);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking call returns early with EINTR
  ::sigaction(SIGINT, &action, &old_int_);
  ::sigaction(SIGTERM, &action, &old_term_);
}

StopOnSignal::~StopOnSignal() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

bool StopOnSignal::requested() noexcept { return g_stop.load(std::memory_order_relaxed); }

}  // namespace mpos::cli
