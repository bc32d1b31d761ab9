#pragma once
// Internal: what the publisher and the subscriber share about DDS — the Cyclone configuration
// mpos builds, the participant (and the process-wide table of domains behind it), topic names
// and the QoS of every topic. The QoS choices are explained in telemetry/README.md.

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "mpos/telemetry/config.hpp"

namespace mpos::telemetry::detail {

enum class Topic { kCycle, kStatus, kTraining, kLatency, kFault };
inline constexpr int kTopicCount = 5;

// Depths that are fixed (not configurable).
inline constexpr std::int32_t kFaultHistory = 64;
inline constexpr std::int32_t kLatencyReaderHistory = 16;
inline constexpr std::int32_t kMaxAutoParticipantIndex = 20;

const char* topic_name(Topic topic);
const dds_topic_descriptor_t* topic_descriptor(Topic topic);

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr writer_qos(Topic topic, const TelemetryConfig& config);
QosPtr reader_qos(Topic topic, const TelemetryConfig& config);

// The Cyclone configuration for `config`: mpos's own XML fragment, then the user's.
std::string cyclone_config(const TelemetryConfig& config);

// A DDS participant in config.domain_id with the partition's publisher or subscriber. The
// domain is created on first use in the process with cyclone_config(config) and deleted when
// its last participant goes. Throws TelemetryError, naming Cyclone's own complaint, when the
// domain or the participant cannot be created.
class Participant {
 public:
  explicit Participant(const TelemetryConfig& config);
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) = delete;
  Participant& operator=(Participant&&) = delete;
  ~Participant();

  dds_entity_t handle() const noexcept { return participant_; }
  // Creates the topic (throws TelemetryError on failure).
  dds_entity_t topic(Topic topic) const;

 private:
  std::uint32_t domain_id_;
  dds_entity_t participant_ = 0;
};

// "what: DDS_RETCODE_..." for exceptions.
std::string dds_failure(std::string_view what, dds_return_t rc);

// Copies `text` into a bounded DDS string of capacity `size` (including the terminator), cut at
// a UTF-8 character boundary when too long.
void copy_bounded(char* dst, std::size_t size, std::string_view text) noexcept;

// The text of a bounded DDS string.
inline std::string from_bounded(const char* src, std::size_t size) {
  std::size_t n = 0;
  while (n < size && src[n] != '\0') {
    ++n;
  }
  return {src, n};
}

}  // namespace mpos::telemetry::detail
