#include "mpos/telemetry/publisher.hpp"

#include <dds/dds.h>

#include <atomic>
#include <exception>
#include <string>

#include "convert.hpp"
#include "dds_common.hpp"

namespace mpos::telemetry {

namespace {

struct AtomicTopicCounters {
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> failed{0};
  std::atomic<std::uint64_t> invalid{0};

  TopicCounters load() const noexcept {
    return {written.load(std::memory_order_relaxed), failed.load(std::memory_order_relaxed),
            invalid.load(std::memory_order_relaxed)};
  }
};

void bump(std::atomic<std::uint64_t>& c) noexcept { c.fetch_add(1, std::memory_order_relaxed); }

std::size_t matched(dds_entity_t writer) noexcept {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

}  // namespace

struct Publisher::Impl {
  explicit Impl(const PublisherConfig& c) : config(c), participant(c) {
    const char* partition = config.partition.c_str();
    detail::QosPtr pub_qos(dds_create_qos());
    dds_qset_partition1(pub_qos.get(), partition);
    publisher = dds_create_publisher(participant.handle(), pub_qos.get(), nullptr);
    if (publisher < 0) {
      throw TelemetryError(detail::dds_failure("telemetry: dds_create_publisher", publisher));
    }
    cycle_writer = writer(detail::Topic::kCycle);
    status_writer = writer(detail::Topic::kStatus);
    training_writer = writer(detail::Topic::kTraining);
    latency_writer = writer(detail::Topic::kLatency);
    fault_writer = writer(detail::Topic::kFault);
  }

  dds_entity_t writer(detail::Topic topic) const {
    const dds_entity_t t = participant.topic(topic);
    const detail::QosPtr qos = detail::writer_qos(topic, config);
    const dds_entity_t w = dds_create_writer(publisher, t, qos.get(), nullptr);
    if (w < 0) {
      throw TelemetryError(detail::dds_failure(
          std::string("telemetry: creating the writer of ") + detail::topic_name(topic), w));
    }
    return w;
  }

  bool write(dds_entity_t w, const void* sample, AtomicTopicCounters& c) noexcept {
    const dds_return_t rc = dds_write(w, sample);
    if (rc == DDS_RETCODE_OK) {
      bump(c.written);
      return true;
    }
    bump(c.failed);
    last_error.store(rc, std::memory_order_relaxed);
    return false;
  }

  PublisherConfig config;
  detail::Participant participant;  // deleting it deletes every entity below
  dds_entity_t publisher = 0;
  dds_entity_t cycle_writer = 0;
  dds_entity_t status_writer = 0;
  dds_entity_t training_writer = 0;
  dds_entity_t latency_writer = 0;
  dds_entity_t fault_writer = 0;

  std::uint64_t cycle_calls = 0;
  detail::OutgoingCycle cycle_out;
  detail::OutgoingStatus status_out;
  detail::OutgoingTraining training_out;
  detail::OutgoingLatency latency_out;
  detail::OutgoingFault fault_out;

  AtomicTopicCounters cycle;
  AtomicTopicCounters status;
  AtomicTopicCounters training;
  AtomicTopicCounters latency;
  AtomicTopicCounters fault;
  std::atomic<std::uint64_t> cycles_decimated{0};
  std::atomic<std::int32_t> last_error{0};
};

Publisher::Publisher(const PublisherConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Publisher::Publisher(Publisher&&) noexcept = default;
Publisher& Publisher::operator=(Publisher&&) noexcept = default;
Publisher::~Publisher() = default;

bool Publisher::publish_cycle(const CycleRecord& record) noexcept {
  Impl& d = *impl_;
  const std::uint64_t call = d.cycle_calls++;
  const int decimation = d.config.cycle_decimation;
  if (decimation > 1 && call % static_cast<std::uint64_t>(decimation) != 0) {
    bump(d.cycles_decimated);
    return true;
  }
  if (!detail::to_dds(record, d.config.daemon_id, d.cycle_out)) {
    bump(d.cycle.invalid);
    return false;
  }
  return d.write(d.cycle_writer, &d.cycle_out.sample, d.cycle);
}

bool Publisher::publish_status(const StatusRecord& record) noexcept {
  Impl& d = *impl_;
  if (!detail::to_dds(record, d.config.daemon_id, d.status_out)) {
    bump(d.status.invalid);
    return false;
  }
  return d.write(d.status_writer, &d.status_out.sample, d.status);
}

bool Publisher::publish_training(const TrainingRecord& record) noexcept {
  Impl& d = *impl_;
  try {
    if (!detail::to_dds(record, d.config.daemon_id, d.training_out)) {
      bump(d.training.invalid);
      return false;
    }
  } catch (const std::exception&) {  // out of memory growing the buffers
    bump(d.training.failed);
    d.last_error.store(DDS_RETCODE_OUT_OF_RESOURCES, std::memory_order_relaxed);
    return false;
  }
  return d.write(d.training_writer, &d.training_out.sample, d.training);
}

bool Publisher::publish_latency(const LatencyRecord& record) noexcept {
  Impl& d = *impl_;
  if (!detail::to_dds(record, d.config.daemon_id, d.latency_out)) {
    bump(d.latency.invalid);
    return false;
  }
  return d.write(d.latency_writer, &d.latency_out.sample, d.latency);
}

bool Publisher::publish_fault(const FaultRecord& record) noexcept {
  Impl& d = *impl_;
  if (!detail::to_dds(record, d.config.daemon_id, d.fault_out)) {
    bump(d.fault.invalid);
    return false;
  }
  return d.write(d.fault_writer, &d.fault_out.sample, d.fault);
}

PublisherCounters Publisher::counters() const noexcept {
  const Impl& d = *impl_;
  PublisherCounters c;
  c.cycle = d.cycle.load();
  c.status = d.status.load();
  c.training = d.training.load();
  c.latency = d.latency.load();
  c.fault = d.fault.load();
  c.cycles_decimated = d.cycles_decimated.load(std::memory_order_relaxed);
  c.last_error = d.last_error.load(std::memory_order_relaxed);
  return c;
}

std::size_t Publisher::cycle_subscribers() const noexcept { return matched(impl_->cycle_writer); }

std::size_t Publisher::status_subscribers() const noexcept { return matched(impl_->status_writer); }

const PublisherConfig& Publisher::config() const noexcept { return impl_->config; }

}  // namespace mpos::telemetry
