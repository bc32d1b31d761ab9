#include "robot_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace mpos::cellsim {

namespace {
// Values come from 4-decimal text: differences of them carry rounding of about 1e-16.
constexpr double kSlack = 1e-9;
}  // namespace

const char* to_string(Violation v) {
  switch (v) {
    case Violation::kStep:
      return "step";
    case Violation::kSpeed:
      return "speed";
    case Violation::kRate:
      return "rate";
    case Violation::kOffset:
      return "offset";
    case Violation::kKinds:
      break;
  }
  return "unknown";
}

std::uint64_t MonitorReport::total() const {
  std::uint64_t n = 0;
  for (const std::uint64_t c : count) {
    n += c;
  }
  return n;
}

void RobotMonitor::judge(Violation kind, bool rotation, double value, double limit,
                         std::uint64_t ipoc) {
  const auto k = static_cast<std::size_t>(kind);
  double& worst = rotation ? report_.worst_deg[k] : report_.worst_mm[k];
  worst = std::max(worst, value);
  if (limit <= 0.0 || value <= limit + kSlack) {
    return;
  }
  if (report_.total() == 0) {
    report_.first_ipoc = ipoc;
    report_.first = kind;
  }
  ++report_.count[k];
}

void RobotMonitor::taken(const PoseVector& before, const PoseVector& after, std::uint64_t ipoc,
                         std::int64_t now_ns) {
  const PoseVector step = (after - before).cwiseAbs();
  recent_.forget_before(now_ns);
  recent_.add(step, now_ns);
  const PoseVector& second = recent_.sum();
  const double trans_step = step.head<3>().maxCoeff();
  const double rot_step = step.tail<3>().maxCoeff();
  judge(Violation::kStep, false, trans_step, limits_.step_mm, ipoc);
  judge(Violation::kStep, true, rot_step, limits_.step_deg, ipoc);
  // Speed over the robot's own cycle: limit·cycle is what one answer may add.
  judge(Violation::kSpeed, false, trans_step / cycle_s_, limits_.speed_mm_s, ipoc);
  judge(Violation::kSpeed, true, rot_step / cycle_s_, limits_.speed_deg_s, ipoc);
  judge(Violation::kRate, false, second.head<3>().maxCoeff(), limits_.rate_mm_s, ipoc);
  judge(Violation::kRate, true, second.tail<3>().maxCoeff(), limits_.rate_deg_s, ipoc);
  judge(Violation::kOffset, false, after.head<3>().cwiseAbs().maxCoeff(), limits_.offset_mm, ipoc);
  judge(Violation::kOffset, true, after.tail<3>().cwiseAbs().maxCoeff(), limits_.offset_deg, ipoc);
}

}  // namespace mpos::cellsim
