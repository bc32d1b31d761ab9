#pragma once
// mposd's `status` reply is made from the same StatusRecord as the DDS Status sample, so a
// counter or a source added to the record shows in both. The keys are what `mpos status`,
// scripts/cell_harness.py and the e2e tests read.

#include <nlohmann/json.hpp>

#include "mpos/telemetry/records.hpp"

namespace mpos::daemon {

// Everything the record holds; the daemon adds what is its own (controller, training, history,
// latency, which DDS carries on topics of their own).
nlohmann::json status_json(const telemetry::StatusRecord& status);

}  // namespace mpos::daemon
