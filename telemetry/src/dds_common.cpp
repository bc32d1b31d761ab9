#include "dds_common.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <sys/socket.h>

#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include "mpos/telemetry/records.hpp"
#include "mpos_telemetry.h"

namespace mpos::telemetry::detail {

const char* topic_name(Topic topic) {
  switch (topic) {
    case Topic::kCycle:
      return "mpos_cycle";
    case Topic::kStatus:
      return "mpos_status";
    case Topic::kTraining:
      return "mpos_training";
    case Topic::kLatency:
      return "mpos_latency";
    case Topic::kFault:
      return "mpos_fault";
  }
  return "mpos_unknown";
}

const dds_topic_descriptor_t* topic_descriptor(Topic topic) {
  switch (topic) {
    case Topic::kCycle:
      return &mpos_telemetry_Cycle_desc;
    case Topic::kStatus:
      return &mpos_telemetry_Status_desc;
    case Topic::kTraining:
      return &mpos_telemetry_TrainingResult_desc;
    case Topic::kLatency:
      return &mpos_telemetry_Latency_desc;
    case Topic::kFault:
      return &mpos_telemetry_FaultEvent_desc;
  }
  return nullptr;
}

namespace {

QosPtr new_qos() {
  QosPtr qos(dds_create_qos());
  if (!qos) {
    throw TelemetryError("telemetry: out of memory creating a DDS QoS");
  }
  return qos;
}

// Reliable writers never wait for a full history: a write that would block fails at once with
// DDS_RETCODE_TIMEOUT and is counted by the publisher.
void reliable(dds_qos_t* qos) { dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, 0); }

void best_effort(dds_qos_t* qos) { dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0); }

void keep_last(dds_qos_t* qos, std::int32_t depth) {
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth < 1 ? 1 : depth);
}

// Transient-local with the same depth served to late joiners: Cyclone sizes the part of a
// writer's history it keeps for them by the durability-service history, not by the history QoS.
void transient_local(dds_qos_t* qos, std::int32_t depth, bool writer) {
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  if (writer) {
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
}

void volatile_(dds_qos_t* qos) { dds_qset_durability(qos, DDS_DURABILITY_VOLATILE); }

QosPtr topic_qos(Topic topic, const TelemetryConfig& config, bool writer) {
  QosPtr qos = new_qos();
  dds_qos_t* q = qos.get();
  switch (topic) {
    case Topic::kCycle:
      volatile_(q);
      if (config.reliable_cycles) {
        reliable(q);
        keep_last(q, config.cycle_history);
      } else {
        best_effort(q);
        keep_last(q, writer ? 1 : config.cycle_history);
      }
      break;
    case Topic::kStatus:
    case Topic::kTraining:
      reliable(q);
      keep_last(q, 1);
      transient_local(q, 1, writer);
      break;
    case Topic::kLatency:
      reliable(q);
      volatile_(q);
      keep_last(q, writer ? 1 : kLatencyReaderHistory);
      break;
    case Topic::kFault:
      reliable(q);
      keep_last(q, kFaultHistory);
      transient_local(q, kFaultHistory, writer);
      break;
  }
  return qos;
}

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool is_ip_address(const std::string& s) {
  unsigned char buf[sizeof(in6_addr)];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

// Whether `interface` (a name or an address) is a loopback interface of this host.
bool is_loopback(const std::string& interface) {
  if (is_ip_address(interface)) {
    return interface.rfind("127.", 0) == 0 || interface == "::1";
  }
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) {
    return interface == "lo";
  }
  bool loopback = false;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_name != nullptr && interface == a->ifa_name) {
      loopback = (a->ifa_flags & IFF_LOOPBACK) != 0;
      break;
    }
  }
  freeifaddrs(list);
  return loopback;
}

// --- the process-wide table of domains -----------------------------------------------------

struct DomainEntry {
  dds_entity_t handle = 0;
  std::string config;
  int participants = 0;
};

struct DomainTable {
  std::mutex mutex;
  std::map<std::uint32_t, DomainEntry> domains;
};

DomainTable& domain_table() {
  // Never destroyed: a participant may outlive static destruction order.
  static auto* table = new DomainTable;
  return *table;
}

// Collects Cyclone's log messages (errors and warnings) while a domain or a participant is
// created, so that a failure can say what Cyclone complained about. Cyclone's log sink is
// process-wide: it is restored to Cyclone's default (stderr) afterwards. Messages are not told
// apart by domain (Cyclone 0.10 leaves dds_log_data_t::domid unset for configuration errors):
// whatever another domain of the process logs meanwhile is captured too.
class LogCapture {
 public:
  LogCapture() { dds_set_log_sink(&LogCapture::sink, this); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  LogCapture(LogCapture&&) = delete;
  LogCapture& operator=(LogCapture&&) = delete;
  ~LogCapture() { dds_set_log_sink(nullptr, nullptr); }

  std::string text() const {
    std::lock_guard lock(mutex_);
    std::string out;
    for (const std::string& m : messages_) {
      if (!out.empty()) {
        out += "; ";
      }
      out += m;
    }
    return out;
  }

 private:
  static void sink(void* self, const dds_log_data_t* data) {
    static_cast<LogCapture*>(self)->add(data);
  }
  void add(const dds_log_data_t* data) {
    if ((data->priority & (DDS_LC_FATAL | DDS_LC_ERROR | DDS_LC_WARNING)) == 0) {
      return;
    }
    std::string m(data->message, data->size);
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ' || m.back() == '.')) {
      m.pop_back();
    }
    std::lock_guard lock(mutex_);
    messages_.push_back(std::move(m));
  }

  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
};

std::string start_failure(const TelemetryConfig& config, std::string_view what, dds_return_t rc,
                          const std::string& log) {
  std::string msg = "telemetry: DDS could not start in domain " + std::to_string(config.domain_id);
  if (!config.interface.empty()) {
    msg += " on interface \"" + config.interface + "\"";
  }
  msg += ": ";
  msg += log.empty() ? dds_failure(what, rc) : log + " (" + dds_failure(what, rc) + ")";
  return msg;
}

}  // namespace

QosPtr writer_qos(Topic topic, const TelemetryConfig& config) {
  return topic_qos(topic, config, true);
}

QosPtr reader_qos(Topic topic, const TelemetryConfig& config) {
  return topic_qos(topic, config, false);
}

std::string cyclone_config(const TelemetryConfig& config) {
  std::string xml = R"(<CycloneDDS><Domain id="any">)";
  if (!config.interface.empty()) {
    const bool address = is_ip_address(config.interface);
    xml += "<General><Interfaces><NetworkInterface ";
    xml += address ? "address=\"" : "name=\"";
    xml += xml_escape(config.interface) + "\"/></Interfaces>";
    const bool loopback = is_loopback(config.interface);
    if (loopback) {
      xml += "<AllowMulticast>false</AllowMulticast>";
    }
    xml += "</General>";
    if (loopback) {
      xml += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
             std::to_string(kMaxAutoParticipantIndex) +
             R"(</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery>)";
    }
  }
  xml += "</Domain></CycloneDDS>";
  if (!config.dds_config_xml.empty()) {
    xml += ",";
    xml += config.dds_config_xml;
  }
  return xml;
}

Participant::Participant(const TelemetryConfig& config) : domain_id_(config.domain_id) {
  const std::string xml = cyclone_config(config);
  DomainTable& table = domain_table();
  std::lock_guard lock(table.mutex);
  const LogCapture log;

  auto it = table.domains.find(config.domain_id);
  if (it == table.domains.end()) {
    const dds_entity_t domain = dds_create_domain(config.domain_id, xml.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      throw TelemetryError("telemetry: DDS domain " + std::to_string(config.domain_id) +
                           " already exists in this process, created outside the telemetry "
                           "library; its configuration cannot be applied");
    }
    if (domain < 0) {
      throw TelemetryError(start_failure(config, "dds_create_domain", domain, log.text()));
    }
    it = table.domains.emplace(config.domain_id, DomainEntry{domain, xml, 0}).first;
  } else if (it->second.config != xml) {
    throw TelemetryError("telemetry: DDS domain " + std::to_string(config.domain_id) +
                         " is already in use in this process with another configuration "
                         "(interface or dds_config_xml differ)");
  }

  participant_ = dds_create_participant(config.domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    if (it->second.participants == 0) {
      dds_delete(it->second.handle);
      table.domains.erase(it);
    }
    throw TelemetryError(start_failure(config, "dds_create_participant", rc, log.text()));
  }
  ++it->second.participants;
}

Participant::~Participant() {
  dds_delete(participant_);
  DomainTable& table = domain_table();
  std::lock_guard lock(table.mutex);
  const auto it = table.domains.find(domain_id_);
  if (it != table.domains.end() && --it->second.participants == 0) {
    dds_delete(it->second.handle);
    table.domains.erase(it);
  }
}

dds_entity_t Participant::topic(Topic topic) const {
  const dds_entity_t t =
      dds_create_topic(participant_, topic_descriptor(topic), topic_name(topic), nullptr, nullptr);
  if (t < 0) {
    throw TelemetryError(
        dds_failure(std::string("telemetry: creating topic ") + topic_name(topic), t));
  }
  return t;
}

std::string dds_failure(std::string_view what, dds_return_t rc) {
  std::string msg(what);
  msg += ": ";
  msg += dds_strretcode(rc);
  return msg;
}

void copy_bounded(char* dst, std::size_t size, std::string_view text) noexcept {
  if (size == 0) {
    return;
  }
  std::size_t n = text.size();
  if (n > size - 1) {
    n = size - 1;
    // Do not cut a multi-byte UTF-8 character: back up over continuation bytes.
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0U) == 0x80U) {
      --n;
    }
  }
  text.copy(dst, n);
  dst[n] = '\0';
}

}  // namespace mpos::telemetry::detail
