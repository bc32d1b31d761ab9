#pragma once
// The seam between the GPIO handshake and the GPIO library, so that the handshake does not care
// which major version of libgpiod (or a fake, in tests) is behind it. A backend holds up to
// kMaxBackendSlots requested lines in numbered slots the caller chooses; it speaks physical
// levels only (active-low is the caller's business, so every backend inverts the same way).
//
// Non-RT: find_line, request_input, request_output, release (may allocate, may block).
// RT:     read_edges, get_value, set_value, event_fd, now_ns (no heap, no blocking).
// Errors come back as -errno, never as exceptions.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mpos::gpiod {

inline constexpr std::size_t kMaxBackendSlots = 8;

// Edges one read_edges call can return: the uAPI v1 kernel FIFO holds 16 events per line, so a
// full batch means the FIFO may have overflowed and dropped edges (v1 does not say).
inline constexpr std::size_t kEdgeBatch = 16;

// Where a named line is, and who holds it now.
struct LineLocation {
  std::string chip;      // device path, e.g. /dev/gpiochip0
  unsigned offset = 0;   // line offset on that chip
  std::string consumer;  // who has it requested now ("" when free), for the "busy" message
};

// What a search across all chips found.
struct LineSearch {
  std::optional<LineLocation> found;
  std::vector<std::string> chips_searched;  // "gpiochip0 [pinctrl-bcm2711] 58 lines" each
  int error = 0;  // errno when the chips could not even be listed (EACCES on /dev/gpiochip*)
};

// One edge on an input: the physical level after it and the kernel's timestamp.
struct LineEdge {
  bool high = false;
  std::int64_t timestamp_ns = 0;
};

class GpioBackend {
 public:
  GpioBackend() = default;
  GpioBackend(const GpioBackend&) = delete;
  GpioBackend& operator=(const GpioBackend&) = delete;
  virtual ~GpioBackend() = default;

  // Non-RT: the first line called `name` on any chip (line names are not unique; first wins).
  virtual LineSearch find_line(const std::string& name) = 0;
  // Non-RT: request a line as an input with both-edge events, its event fd non-blocking.
  // 0, or -errno (-EBUSY: someone else holds it).
  virtual int request_input(std::size_t slot, const LineLocation& where,
                            const std::string& consumer) = 0;
  // Non-RT: request a line as an output driven to `high` from the first instant.
  virtual int request_output(std::size_t slot, const LineLocation& where,
                             const std::string& consumer, bool high) = 0;
  // Non-RT: give the slot's line back (a no-op on an empty slot).
  virtual void release(std::size_t slot) noexcept = 0;

  // RT: edges pending on an input slot, oldest first, without waiting: how many were written to
  // `out` (0 when none are pending), or -errno.
  virtual int read_edges(std::size_t slot, std::span<LineEdge> out) noexcept = 0;
  // RT: the slot's physical level now: 0 or 1, or -errno.
  virtual int get_value(std::size_t slot) noexcept = 0;
  // RT: drive an output slot. 0, or -errno.
  virtual int set_value(std::size_t slot, bool high) noexcept = 0;
  // Any thread: the fd that polls readable when an input slot has edges (-1: none).
  virtual int event_fd(std::size_t slot) const noexcept = 0;
  // RT: now on the clock edge timestamps are on (the kernel's: CLOCK_MONOTONIC), ns.
  virtual std::int64_t now_ns() const noexcept = 0;
};

}  // namespace mpos::gpiod
