#pragma once
// The controller's own correction limits, as a KRC's POSCORR/LIMIT objects would hold them:
// every answer the robot takes is judged by the change it makes to the correction the robot
// holds — per cycle (step), over the robot's own cycle (speed), within any one second (rate)
// and in total (offset) — and every violation is counted, with the worst and the first. A
// hostile-network test passes only with none. A limit of 0 is not checked.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/window_sum.hpp"

namespace mpos::cellsim {

struct MonitorLimits {
  double step_mm = 0.0;  // per taken answer
  double step_deg = 0.0;
  double speed_mm_s = 0.0;  // per taken answer over the robot's cycle
  double speed_deg_s = 0.0;
  double rate_mm_s = 0.0;  // summed over any one second
  double rate_deg_s = 0.0;
  double offset_mm = 0.0;  // the whole correction held
  double offset_deg = 0.0;
};

enum class Violation : std::size_t { kStep, kSpeed, kRate, kOffset, kKinds };

const char* to_string(Violation v);

struct MonitorReport {
  std::array<std::uint64_t, static_cast<std::size_t>(Violation::kKinds)> count{};
  // The largest value seen of each, in mm or deg (mm/s, deg/s for speed and rate), whether or
  // not it broke its limit.
  std::array<double, static_cast<std::size_t>(Violation::kKinds)> worst_mm{};
  std::array<double, static_cast<std::size_t>(Violation::kKinds)> worst_deg{};
  std::uint64_t first_ipoc = 0;  // of the first violation; 0: none
  Violation first = Violation::kStep;

  std::uint64_t total() const;
};

class RobotMonitor {
 public:
  static constexpr std::size_t kWindow = 1024;  // taken answers remembered for the rate

  RobotMonitor(const MonitorLimits& limits, double cycle_s) : limits_(limits), cycle_s_(cycle_s) {}

  // The robot took the answer to packet `ipoc` at `now_ns`: its correction went from `before`
  // to `after`.
  void taken(const PoseVector& before, const PoseVector& after, std::uint64_t ipoc,
             std::int64_t now_ns);
  const MonitorReport& report() const { return report_; }
  const MonitorLimits& limits() const { return limits_; }

 private:
  void judge(Violation kind, bool rotation, double value, double limit, std::uint64_t ipoc);

  MonitorLimits limits_;
  double cycle_s_;
  MonitorReport report_;
  rt::WindowSum<PoseVector, kWindow> recent_{1'000'000'000};  // |change| of each answer taken
};

}  // namespace mpos::cellsim
