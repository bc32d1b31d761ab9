#pragma once
// A conveyor encoder as the source of a tracked part's velocity (issue 14, part 6): one signal
// that reads the conveyor's travel, and the direction (mm of the part's X, Y, Z per unit of
// that signal) the integrator configured. The velocity is the slope of a straight line fitted
// to the last kWindow readings against the times they were measured (SignalFrame::sample_ns):
// an encoder is precise, so a short window suffices, and the part's velocity no longer has to
// be told from the loop's own measurements, which need four times as long and see the robot's
// play and lag in them. Fixed size, no heap: it runs on the compute thread.

#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/hal/signal_frame.hpp"
#include "mpos/rt/line_fit_window.hpp"

namespace mpos::rt {

class ConveyorEncoder {
 public:
  static constexpr std::size_t kWindow = 8;

  void reset() noexcept { window_.reset(); }

  // This cycle's frame: a new reading of the signal in `slot` (one measured later than the
  // last) joins the window; an invalid one empties it, so that a velocity never spans a gap.
  // Cheap, so it runs every cycle: the window is full when tracking starts.
  void observe(const SignalFrame& frame, std::uint32_t slot, const PoseVector& direction) noexcept;

  // The part's velocity (per second) fitted to the window, or nullptr while it is not full.
  // Only tracking asks for it.
  const PoseVector* velocity() noexcept;

 private:
  LineFitWindow<kWindow> window_;
  std::int64_t first_ns_ = 0;  // the window's times count from here (doubles keep ns exact)
  PoseVector velocity_ = PoseVector::Zero();
};

}  // namespace mpos::rt
