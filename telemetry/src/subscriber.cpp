#include "mpos/telemetry/subscriber.hpp"

#include <dds/dds.h>

#include <array>
#include <cstring>
#include <optional>
#include <string>

#include "convert.hpp"
#include "dds_common.hpp"

namespace mpos::telemetry {

namespace {

std::size_t matched(dds_entity_t reader) noexcept {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

// The daemon id as it travels (cut to the IDL's bound), for comparing with received samples.
std::string wire_daemon_id(const std::string& id) {
  std::array<char, kMaxNameLength + 1> buf{};
  detail::copy_bounded(buf.data(), buf.size(), id);
  return buf.data();
}

}  // namespace

struct Subscriber::Impl {
  explicit Impl(const SubscriberConfig& c)
      : config(c), daemon_filter(wire_daemon_id(c.daemon_id)), participant(c) {
    detail::QosPtr sub_qos(dds_create_qos());
    dds_qset_partition1(sub_qos.get(), config.partition.c_str());
    subscriber = dds_create_subscriber(participant.handle(), sub_qos.get(), nullptr);
    if (subscriber < 0) {
      throw TelemetryError(detail::dds_failure("telemetry: dds_create_subscriber", subscriber));
    }
    waitset = dds_create_waitset(participant.handle());
    if (waitset < 0) {
      throw TelemetryError(detail::dds_failure("telemetry: dds_create_waitset", waitset));
    }
    cycle_reader = reader(detail::Topic::kCycle);
    status_reader = reader(detail::Topic::kStatus);
    training_reader = reader(detail::Topic::kTraining);
    latency_reader = reader(detail::Topic::kLatency);
    fault_reader = reader(detail::Topic::kFault);
  }

  dds_entity_t reader(detail::Topic topic) const {
    const dds_entity_t t = participant.topic(topic);
    const detail::QosPtr qos = detail::reader_qos(topic, config);
    const dds_entity_t r = dds_create_reader(subscriber, t, qos.get(), nullptr);
    if (r < 0) {
      throw TelemetryError(detail::dds_failure(
          std::string("telemetry: creating the reader of ") + detail::topic_name(topic), r));
    }
    const dds_entity_t cond = dds_create_readcondition(
        r, DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE);
    if (cond < 0) {
      throw TelemetryError(detail::dds_failure("telemetry: dds_create_readcondition", cond));
    }
    const dds_return_t rc = dds_waitset_attach(waitset, cond, r);
    if (rc != DDS_RETCODE_OK) {
      throw TelemetryError(detail::dds_failure("telemetry: dds_waitset_attach", rc));
    }
    return r;
  }

  bool wanted(const char* daemon, std::size_t size) const {
    return daemon_filter.empty() || detail::from_bounded(daemon, size) == daemon_filter;
  }

  // Takes everything the reader has (loaned from DDS) and hands each valid sample of a wanted
  // daemon to `fn`; returns how many it handed.
  template <typename Sample, typename Fn>
  std::size_t take_all(dds_entity_t r, Fn&& fn) const {
    constexpr std::size_t kBatch = 64;
    std::array<void*, kBatch> samples{};
    std::array<dds_sample_info_t, kBatch> infos{};
    std::size_t handed = 0;
    for (;;) {
      samples[0] = nullptr;  // loan
      const dds_return_t n = dds_take(r, samples.data(), infos.data(), kBatch, kBatch);
      if (n <= 0) {
        break;
      }
      const auto count = static_cast<std::size_t>(n);
      for (std::size_t i = 0; i < count; ++i) {
        if (!infos[i].valid_data) {
          continue;
        }
        const auto& s = *static_cast<const Sample*>(samples[i]);
        if (wanted(s.daemon, sizeof s.daemon)) {
          fn(s);
          ++handed;
        }
      }
      dds_return_loan(r, samples.data(), n);
      if (count < kBatch) {
        break;
      }
    }
    return handed;
  }

  template <typename Sample, typename Record>
  bool latest(dds_entity_t r, std::optional<Record>& cache, Record& out) const {
    take_all<Sample>(r, [&](const Sample& s) {
      Record rec;
      detail::from_dds(s, rec);
      cache = std::move(rec);
    });
    if (!cache) {
      return false;
    }
    out = *cache;
    return true;
  }

  SubscriberConfig config;
  std::string daemon_filter;
  detail::Participant participant;  // deleting it deletes every entity below
  dds_entity_t subscriber = 0;
  dds_entity_t waitset = 0;
  dds_entity_t cycle_reader = 0;
  dds_entity_t status_reader = 0;
  dds_entity_t training_reader = 0;
  dds_entity_t latency_reader = 0;
  dds_entity_t fault_reader = 0;

  std::optional<StatusRecord> status;
  std::optional<TrainingRecord> training;
  std::optional<LatencyRecord> latency;
};

Subscriber::Subscriber(const SubscriberConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Subscriber::Subscriber(Subscriber&&) noexcept = default;
Subscriber& Subscriber::operator=(Subscriber&&) noexcept = default;
Subscriber::~Subscriber() = default;

std::size_t Subscriber::take_cycles(std::vector<CycleRecord>& out) {
  return impl_->take_all<mpos_telemetry_Cycle>(
      impl_->cycle_reader,
      [&](const mpos_telemetry_Cycle& s) { detail::from_dds(s, out.emplace_back()); });
}

std::size_t Subscriber::take_faults(std::vector<FaultRecord>& out) {
  return impl_->take_all<mpos_telemetry_FaultEvent>(
      impl_->fault_reader,
      [&](const mpos_telemetry_FaultEvent& s) { detail::from_dds(s, out.emplace_back()); });
}

bool Subscriber::latest_status(StatusRecord& out) {
  return impl_->latest<mpos_telemetry_Status>(impl_->status_reader, impl_->status, out);
}

bool Subscriber::latest_training(TrainingRecord& out) {
  return impl_->latest<mpos_telemetry_TrainingResult>(impl_->training_reader, impl_->training, out);
}

bool Subscriber::latest_latency(LatencyRecord& out) {
  return impl_->latest<mpos_telemetry_Latency>(impl_->latency_reader, impl_->latency, out);
}

bool Subscriber::wait(std::chrono::milliseconds timeout) {
  const dds_duration_t ns =
      timeout.count() <= 0 ? 0 : static_cast<dds_duration_t>(DDS_MSECS(timeout.count()));
  return dds_waitset_wait(impl_->waitset, nullptr, 0, ns) > 0;
}

std::size_t Subscriber::cycle_publishers() const noexcept { return matched(impl_->cycle_reader); }

std::size_t Subscriber::status_publishers() const noexcept { return matched(impl_->status_reader); }

const SubscriberConfig& Subscriber::config() const noexcept { return impl_->config; }

}  // namespace mpos::telemetry
