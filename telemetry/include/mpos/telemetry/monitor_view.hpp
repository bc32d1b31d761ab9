#pragma once
// One frame of `mpos monitor`: a terminal screen made from the newest Status, Latency and the
// recent cycles. Plain ASCII (signal names as received), each line at most `width` columns.
//
// The frame starts with ESC[H (cursor home), ends every line with ESC[K (clear to end of line)
// and the frame with ESC[J (clear the rest of the screen): printed in place of the previous
// frame it replaces it without the flicker of clearing first.
//
// Sections: the daemon (state, fault, robot link, model and variant); one bar per DOF of the
// newest cycle's Δr against its tolerance (mm for X Y Z, deg for A B C) with the largest |Δr| of
// the recent cycles; each signal's value and health; the latency series; the counters.
//
// A DOF bar spans ±2 × tolerance with ':' at ±tolerance and '|' at 0; it fills with '=' while
// |Δr| is within tolerance and '#' beyond, ending in '<' or '>' past the scale.

#include <string>
#include <vector>

#include "mpos/telemetry/records.hpp"

namespace mpos::telemetry {

// `latency` may be null (none received yet); `recent` is oldest first and may be empty.
// `width` below 50 is taken as 50.
std::string render_monitor(const StatusRecord& status, const LatencyRecord* latency,
                           const std::vector<CycleRecord>& recent, double tolerance_mm,
                           double tolerance_deg, int width);

}  // namespace mpos::telemetry
