// GpioBackend on libgpiod 1.x (gpiod.h v1 API over the kernel's GPIO uAPI v1). See
// libgpiod_backend.hpp for what 2.x changes.
//
// Kernel notes that shape this file:
// - uAPI v1 edge timestamps are CLOCK_MONOTONIC since Linux 5.7 (before: CLOCK_REALTIME), with
//   no way to choose; the handshake guards against a kernel that still stamps REALTIME.
// - With both edges requested, v1 sets an event's rising/falling id by reading the line level
//   in the interrupt thread, so two quick edges can both read as the same level; the handshake
//   treats an event as "the level is now X", not as a toggle.
// - The event FIFO holds 16 events and drops newer ones silently when full.
// - v1 has no debounce: the handshake debounces in software.
// RT calls: libgpiod 1.6 reads events into a stack buffer and gets/sets values through a
// stack-held handle request (core.c), one read() or ioctl() each, no heap.

#include <fcntl.h>
#include <gpiod.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <string>

#include "mpos/gpiod/libgpiod_backend.hpp"
#include "mpos/hal/clock.hpp"

namespace mpos::gpiod {
namespace {

int minus_errno() noexcept { return errno != 0 ? -errno : -EIO; }

// Put the event fd in non-blocking mode, so reading it with nothing pending returns EAGAIN.
int make_non_blocking(int fd) noexcept {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    return minus_errno();
  }
  return 0;
}

class LibgpiodV1Backend final : public GpioBackend {
 public:
  ~LibgpiodV1Backend() override {
    for (std::size_t slot = 0; slot < kMaxBackendSlots; ++slot) {
      release(slot);
    }
  }

  LineSearch find_line(const std::string& name) override {
    LineSearch search;
    errno = 0;
    gpiod_chip_iter* iter = gpiod_chip_iter_new();
    if (iter == nullptr) {
      search.error = errno != 0 ? errno : EIO;
      return search;
    }
    gpiod_chip* chip = nullptr;
    gpiod_foreach_chip(iter, chip) {
      search.chips_searched.push_back(std::string(gpiod_chip_name(chip)) + " [" +
                                      gpiod_chip_label(chip) + "] " +
                                      std::to_string(gpiod_chip_num_lines(chip)) + " lines");
      gpiod_line* line = gpiod_chip_find_line(chip, name.c_str());
      if (line != nullptr) {
        const char* consumer = gpiod_line_consumer(line);
        search.found = LineLocation{std::string("/dev/") + gpiod_chip_name(chip),
                                    gpiod_line_offset(line), consumer != nullptr ? consumer : ""};
        break;
      }
    }
    gpiod_chip_iter_free(iter);  // closes the chip the loop stopped on, if any
    return search;
  }

  int request_input(std::size_t slot, const LineLocation& where,
                    const std::string& consumer) override {
    return request(slot, where, consumer, GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES, false);
  }

  int request_output(std::size_t slot, const LineLocation& where, const std::string& consumer,
                     bool high) override {
    return request(slot, where, consumer, GPIOD_LINE_REQUEST_DIRECTION_OUTPUT, high);
  }

  void release(std::size_t slot) noexcept override {
    Slot& s = slots_[slot];
    if (s.line != nullptr) {
      gpiod_line_release(s.line);
    }
    if (s.chip != nullptr) {
      gpiod_chip_close(s.chip);
    }
    s = Slot{};
  }

  int read_edges(std::size_t slot, std::span<LineEdge> out) noexcept override {
    const Slot& s = slots_[slot];
    if (s.event_fd < 0) {
      return -EBADF;
    }
    std::array<gpiod_line_event, kEdgeBatch> events{};
    const auto wanted = static_cast<unsigned>(std::min(out.size(), events.size()));
    const int n = gpiod_line_event_read_fd_multiple(s.event_fd, events.data(), wanted);
    if (n < 0) {
      return errno == EAGAIN ? 0 : minus_errno();
    }
    for (int i = 0; i < n; ++i) {
      const gpiod_line_event& e = events[static_cast<std::size_t>(i)];
      out[static_cast<std::size_t>(i)] = {
          e.event_type == GPIOD_LINE_EVENT_RISING_EDGE,
          static_cast<std::int64_t>(e.ts.tv_sec) * 1'000'000'000 + e.ts.tv_nsec};
    }
    return n;
  }

  int get_value(std::size_t slot) noexcept override {
    gpiod_line* line = slots_[slot].line;
    if (line == nullptr) {
      return -EBADF;
    }
    const int v = gpiod_line_get_value(line);
    return v < 0 ? minus_errno() : v;
  }

  int set_value(std::size_t slot, bool high) noexcept override {
    gpiod_line* line = slots_[slot].line;
    if (line == nullptr) {
      return -EBADF;
    }
    return gpiod_line_set_value(line, high ? 1 : 0) < 0 ? minus_errno() : 0;
  }

  int event_fd(std::size_t slot) const noexcept override { return slots_[slot].event_fd; }

  std::int64_t now_ns() const noexcept override { return monotonic_ns(); }

 private:
  struct Slot {
    gpiod_chip* chip = nullptr;
    gpiod_line* line = nullptr;  // owned by `chip`
    int event_fd = -1;           // owned by `line`
  };

  int request(std::size_t slot, const LineLocation& where, const std::string& consumer,
              int request_type, bool high) {
    release(slot);
    Slot& s = slots_[slot];
    errno = 0;
    s.chip = gpiod_chip_open(where.chip.c_str());
    if (s.chip == nullptr) {
      return minus_errno();
    }
    s.line = gpiod_chip_get_line(s.chip, where.offset);
    const gpiod_line_request_config config{consumer.c_str(), request_type, 0};
    if (s.line == nullptr || gpiod_line_request(s.line, &config, high ? 1 : 0) < 0) {
      const int error = minus_errno();
      s.line = nullptr;  // not requested: nothing to release but the chip
      release(slot);
      return error;
    }
    if (request_type == GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES) {
      s.event_fd = gpiod_line_event_get_fd(s.line);
      const int error = s.event_fd < 0 ? minus_errno() : make_non_blocking(s.event_fd);
      if (error != 0) {
        release(slot);
        return error;
      }
    }
    return 0;
  }

  std::array<Slot, kMaxBackendSlots> slots_{};
};

}  // namespace

std::unique_ptr<GpioBackend> make_libgpiod_backend() {
  return std::make_unique<LibgpiodV1Backend>();
}

}  // namespace mpos::gpiod
