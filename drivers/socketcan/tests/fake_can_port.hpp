#pragma once
// A CAN port the test scripts: frames to hand out, a failure to report, an open that fails.
// Kept beside the driver so the source's logic is tested without a kernel.

#include <string>
#include <vector>

#include "mpos/socketcan/can_port.hpp"

namespace mpos::socketcan::test {

class FakeCanPort final : public CanPort {
 public:
  explicit FakeCanPort(std::string name = "vcan9") : name_(std::move(name)) { sent.reserve(1024); }

  const std::string& interface() const noexcept override { return name_; }
  bool try_open(const char*& what, int& error) noexcept override {
    ++opens;
    if (fail_open) {
      what = "the interface is down";
      error = 0;
      return false;
    }
    is_open = true;
    fail_read = 0;
    return true;
  }
  void close() noexcept override { is_open = false; }
  CanRead read(CanMessage& out, int& error) noexcept override {
    if (fail_read != 0) {
      error = fail_read;
      return CanRead::kFailed;
    }
    if (next_ >= inbox.size()) {
      return CanRead::kNothing;
    }
    out = inbox[next_++];
    return out.length == 0xFF ? CanRead::kMalformed : CanRead::kMessage;
  }
  int write(const CanMessage& m) noexcept override {
    if (sent.size() < sent.capacity()) {
      sent.push_back(m);
    }
    return write_error;
  }
  std::uint32_t kernel_drops() const noexcept override { return drops; }

  std::vector<CanMessage> inbox;  // handed out in order; never shrinks, so reads do not free
  std::vector<CanMessage> sent;
  bool fail_open = false;
  bool is_open = false;
  int fail_read = 0;  // errno the next read fails with
  int write_error = 0;
  int opens = 0;
  std::uint32_t drops = 0;

 private:
  std::string name_;
  std::size_t next_ = 0;
};

}  // namespace mpos::socketcan::test
