#pragma once
// A source of signal values (paper 4.1: a signal is a number, whatever produced it). The
// acquisition stage polls every source each cycle; a source writes the channels it owns.
// Drivers implement this: RSI tags, the UDP signal stream, trace replay, CAN, camera. The
// lifecycle (start, service, stop, health) is DeviceLifecycle's.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mpos/hal/device_lifecycle.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos {

// What one source has received, in the same five counts whatever the bus: `received` messages
// it took (datagrams, CAN frames, images, packets, trace rows), `malformed` ones it could not
// read, `lost` ones that never came (a gap in the sender's sequence), `stale` ones that came
// after a newer one and were dropped, `foreign` ones from a sender it does not read (dropped
// unread). A source reports the counts that apply to it; the others
// stay 0. Status and telemetry show one such record per source, so a new driver adds a source,
// not fields.
struct SourceCounters {
  std::uint64_t received = 0;
  std::uint64_t malformed = 0;
  std::uint64_t lost = 0;
  std::uint64_t stale = 0;
  std::uint64_t foreign = 0;

  bool operator==(const SourceCounters&) const = default;
};

// Where a source writes: its channels' slots in the frame (value, state, time of measurement).
struct SignalSlot {
  std::size_t frame_index;  // position in SignalFrame
};

class SignalSource : public DeviceLifecycle {
 public:
  // RT: bring each of this source's channels in `frame` up to date (value, sample time and
  // state: kValid, kNoData or kSourceError; the acquisition stage adds timeout, range and
  // plausibility checks). Must not allocate, lock or block. A source whose device is lost sets
  // its channels kSourceError and leaves the handle to service() (DeviceLink).
  virtual void poll(std::int64_t now_ns, SignalFrame& frame) noexcept = 0;

  // Any thread: the source's counts so far (written by poll, so a source keeps them atomic).
  virtual SourceCounters source_counters() const noexcept = 0;
};

}  // namespace mpos
