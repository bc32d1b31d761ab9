#include "cellsim_types.hpp"

#include <array>
#include <cstdio>
#include <stdexcept>

namespace mpos::cellsim {

const CellSimConfig& checked(const CellSimConfig& c) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (c.cycle_ms != 4 && c.cycle_ms != 12) {
    bad("the cycle must be 4 or 12 ms");
  }
  if (c.late_limit < 0) {
    bad("the late limit must be >= 0 (0: never stop)");
  }
  if (c.pause_cycles < 1) {
    bad("the home pause must be at least 1 cycle");
  }
  const std::size_t n = c.cell.geometry.sensors.size();
  if (n == 0 || n > kMaxCellSensors) {
    bad("the cell needs 1.." + std::to_string(kMaxCellSensors) + " sensors");
  }
  if (c.sensors == SensorTransport::kRsi && c.sensor_tags.size() != n) {
    bad("--sensor-tags lists " + std::to_string(c.sensor_tags.size()) + " tags for " +
        std::to_string(n) + " sensors (one each, in order)");
  }
  if (!c.encoder_tag.empty() && c.sensors != SensorTransport::kRsi) {
    bad("--conveyor-encoder rides in <Rob>: it needs --sensors rsi");
  }
  if (c.sensors != SensorTransport::kRsi && !(c.sensor_hz > 0.0 && c.sensor_hz <= 10000.0)) {
    bad("--sensor-hz must be within (0, 10000]");
  }
  constexpr std::uint32_t kStandardIdMax = 0x7FF;
  if (c.sensors == SensorTransport::kCan && c.can_base_id + n - 1 > kStandardIdMax) {
    bad("--can-base-id " + std::to_string(c.can_base_id) + " + " + std::to_string(n - 1) +
        " sensors goes beyond the standard CAN ids (0x7FF)");
  }
  return c;
}

std::string_view to_string(SensorTransport transport) noexcept {
  switch (transport) {
    case SensorTransport::kRsi:
      return "rsi";
    case SensorTransport::kUdp:
      return "udp";
    case SensorTransport::kCan:
      return "can";
  }
  return "unknown";
}

std::string_view to_string(ProgramState state) noexcept {
  switch (state) {
    case ProgramState::kIdle:
      return "idle";
    case ProgramState::kHoming:
      return "homing";
    case ProgramState::kPositioning:
      return "positioning";
    case ProgramState::kDone:
      return "done";
    case ProgramState::kFault:
      return "fault";
    case ProgramState::kTimeout:
      return "timeout";
  }
  return "unknown";
}

std::string pose_text(const PoseVector& p) {
  std::array<char, 160> buf{};
  std::snprintf(buf.data(), buf.size(), "(%.4f, %.4f, %.4f, %.4f, %.4f, %.4f)", p[0], p[1], p[2],
                p[3], p[4], p[5]);
  return buf.data();
}

}  // namespace mpos::cellsim
