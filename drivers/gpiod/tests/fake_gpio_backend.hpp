#pragma once
// A GpioBackend without a kernel, for the handshake's tests: chips with named lines, wires the
// test drives and reads, other processes holding lines, a chip that is unplugged and comes
// back, and a FIFO of 16 edges per input that drops newer edges when full, as uAPI v1 does.
// Its RT calls allocate nothing, so the no-heap test can run through it.

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpos/gpiod/gpio_backend.hpp"

namespace mpos::gpiod::test {

class FakeGpioBackend final : public GpioBackend {
 public:
  struct Line {
    std::string name;
    bool wire = false;     // physical level
    std::string consumer;  // who has it requested ("" when free)
  };
  struct Chip {
    std::string name;
    std::vector<Line> lines;
    bool plugged = true;
  };

  // ---- set-up and inspection by the test (non-RT) ----
  void add_chip(const std::string& name, const std::vector<std::string>& line_names) {
    Chip chip{name, {}, true};
    for (const std::string& n : line_names) {
      chip.lines.push_back({n, false, ""});
    }
    chips_.push_back(chip);
  }
  Line& line(const std::string& name) {
    for (Chip& chip : chips_) {
      for (Line& l : chip.lines) {
        if (l.name == name) {
          return l;
        }
      }
    }
    throw std::logic_error("fake: no line " + name);
  }
  // Another process requests the line.
  void hold(const std::string& name, const std::string& consumer) {
    line(name).consumer = consumer;
  }
  // The wire of an input changes at `at_ns`; an edge is queued when the line is requested.
  void drive(const std::string& name, bool high, std::int64_t at_ns) {
    Line& l = line(name);
    l.wire = high;
    for (Slot& s : slots_) {
      if (s.line == &l && s.input && s.fifo_count < kEdgeBatch) {
        s.fifo[(s.fifo_head + s.fifo_count++) % kEdgeBatch] = {high, at_ns};
      }
    }
  }
  bool wire(const std::string& name) { return line(name).wire; }
  // The chip goes away (a USB GPIO adapter unplugged, a driver unbound): every RT call on its
  // lines fails with ENODEV and searches miss it until replug().
  void unplug(const std::string& chip) { find_chip(chip).plugged = false; }
  void replug(const std::string& chip) { find_chip(chip).plugged = true; }
  // RT calls fail with this errno from now on (0: they work again).
  void fail_rt_calls(int error) { rt_error_ = error; }
  // Requests fail with this errno from now on (0: they work again).
  void fail_requests(int error) { request_error_ = error; }
  void set_now(std::int64_t now_ns) { now_ = now_ns; }

  std::size_t searches = 0;   // find_line calls
  std::size_t set_calls = 0;  // set_value calls

  // ---- GpioBackend ----
  LineSearch find_line(const std::string& name) override {
    ++searches;
    LineSearch search;
    for (std::size_t c = 0; c < chips_.size(); ++c) {
      Chip& chip = chips_[c];
      if (!chip.plugged) {
        continue;
      }
      search.chips_searched.push_back(chip.name + " [fake] " + std::to_string(chip.lines.size()) +
                                      " lines");
      for (std::size_t o = 0; o < chip.lines.size(); ++o) {
        if (chip.lines[o].name == name) {
          search.found =
              LineLocation{"/dev/" + chip.name, static_cast<unsigned>(o), chip.lines[o].consumer};
          return search;
        }
      }
    }
    return search;
  }
  int request_input(std::size_t slot, const LineLocation& where,
                    const std::string& consumer) override {
    return request(slot, where, consumer, true, false);
  }
  int request_output(std::size_t slot, const LineLocation& where, const std::string& consumer,
                     bool high) override {
    return request(slot, where, consumer, false, high);
  }
  void release(std::size_t slot) noexcept override {
    Slot& s = slots_[slot];
    if (s.line != nullptr && s.line->consumer == s.consumer) {
      s.line->consumer.clear();
    }
    s = Slot{};
  }
  int read_edges(std::size_t slot, std::span<LineEdge> out) noexcept override {
    Slot& s = slots_[slot];
    if (const int e = rt_failure(s); e != 0) {
      return e;
    }
    std::size_t n = 0;
    while (n < out.size() && s.fifo_count > 0) {
      out[n++] = s.fifo[s.fifo_head];
      s.fifo_head = (s.fifo_head + 1) % kEdgeBatch;
      --s.fifo_count;
    }
    return static_cast<int>(n);
  }
  int get_value(std::size_t slot) noexcept override {
    Slot& s = slots_[slot];
    if (const int e = rt_failure(s); e != 0) {
      return e;
    }
    return s.line->wire ? 1 : 0;
  }
  int set_value(std::size_t slot, bool high) noexcept override {
    ++set_calls;
    Slot& s = slots_[slot];
    if (const int e = rt_failure(s); e != 0) {
      return e;
    }
    s.line->wire = high;
    return 0;
  }
  int event_fd(std::size_t slot) const noexcept override {
    return slots_[slot].input ? 100 + static_cast<int>(slot) : -1;
  }
  std::int64_t now_ns() const noexcept override { return now_; }

 private:
  struct Slot {
    Line* line = nullptr;
    Chip* chip = nullptr;
    bool input = false;
    std::string consumer;  // ours, as requested
    std::array<LineEdge, kEdgeBatch> fifo{};
    std::size_t fifo_head = 0;
    std::size_t fifo_count = 0;
  };

  Chip& find_chip(const std::string& name) {
    auto it =
        std::find_if(chips_.begin(), chips_.end(), [&](const Chip& c) { return c.name == name; });
    if (it == chips_.end()) {
      throw std::logic_error("fake: no chip " + name);
    }
    return *it;
  }

  int request(std::size_t slot, const LineLocation& where, const std::string& consumer, bool input,
              bool high) {
    release(slot);
    if (request_error_ != 0) {
      return -request_error_;
    }
    Chip& chip = find_chip(where.chip.substr(std::string("/dev/").size()));
    if (!chip.plugged) {
      return -ENODEV;
    }
    Line& l = chip.lines.at(where.offset);
    if (!l.consumer.empty()) {
      return -EBUSY;
    }
    l.consumer = consumer;
    if (!input) {
      l.wire = high;
    }
    slots_[slot] = Slot{&l, &chip, input, consumer, {}, 0, 0};
    return 0;
  }

  int rt_failure(const Slot& s) const noexcept {
    if (s.line == nullptr) {
      return -EBADF;
    }
    if (!s.chip->plugged) {
      return -ENODEV;
    }
    return rt_error_ != 0 ? -rt_error_ : 0;
  }

  std::vector<Chip> chips_;  // add every chip before the first request: slots point into it
  std::array<Slot, kMaxBackendSlots> slots_{};
  int rt_error_ = 0;
  int request_error_ = 0;
  std::int64_t now_ = 1'000'000'000;
};

}  // namespace mpos::gpiod::test
