#pragma once
// The seam between the CAN signal source and the bus: a SocketCAN raw socket on the box
// (raw_can_port.hpp), a scripted fake in the unit tests. Opened off the RT thread; read and
// written from it without waiting or allocating.

#include <cstdint>
#include <string>

#include "mpos/socketcan/can_message.hpp"

namespace mpos::socketcan {

enum class CanRead : std::uint8_t {
  kMessage,    // `out` holds the next frame
  kNothing,    // nothing waiting
  kMalformed,  // a datagram of neither CAN nor CAN FD size (dropped)
  kFailed,     // the port is unusable until reopened (`error`: errno)
};

class CanPort {
 public:
  CanPort() = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;
  virtual ~CanPort() = default;

  virtual const std::string& interface() const noexcept = 0;

  // Non-RT: open (or reopen) the port. False with a static description of the failed step in
  // `what` and the errno in `error` (0 when none applies).
  virtual bool try_open(const char*& what, int& error) noexcept = 0;
  virtual void close() noexcept = 0;

  // RT: the next waiting frame, without waiting.
  virtual CanRead read(CanMessage& out, int& error) noexcept = 0;
  // RT: queue a frame without waiting; 0, or the errno (EAGAIN/ENOBUFS: the queue is full).
  virtual int write(const CanMessage& message) noexcept = 0;
  // RT: frames the kernel dropped for this port since it was opened (its receive queue was full).
  virtual std::uint32_t kernel_drops() const noexcept = 0;
};

}  // namespace mpos::socketcan
