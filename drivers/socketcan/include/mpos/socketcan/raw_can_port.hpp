#pragma once
// A SocketCAN raw socket on one interface (can0, vcan0): the kernel filters for the configured
// ids only (plus error frames), stamps each frame on receipt (SO_TIMESTAMPNS) and counts what
// it dropped (SO_RXQ_OVFL). Non-blocking throughout.

#include <string>
#include <vector>

#include "mpos/socketcan/can_port.hpp"

namespace mpos::socketcan {

class RawCanPort final : public CanPort {
 public:
  // `fd`: also take CAN FD frames (the interface must have the CAN FD MTU).
  RawCanPort(std::string interface, std::vector<CanId> ids, bool fd);
  ~RawCanPort() override { close(); }

  const std::string& interface() const noexcept override { return interface_; }
  bool try_open(const char*& what, int& error) noexcept override;
  void close() noexcept override;
  CanRead read(CanMessage& out, int& error) noexcept override;
  int write(const CanMessage& message) noexcept override;
  std::uint32_t kernel_drops() const noexcept override { return drops_; }

 private:
  std::string interface_;
  std::vector<CanId> ids_;
  bool fd_frames_;
  int socket_ = -1;
  std::uint32_t drops_ = 0;
};

}  // namespace mpos::socketcan
