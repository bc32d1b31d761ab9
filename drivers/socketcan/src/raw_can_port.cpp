#include "mpos/socketcan/raw_can_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "mpos/net/kernel_stamp.hpp"

namespace mpos::socketcan {

namespace {

bool interface_flags(int fd, const std::string& name, ifreq& req) noexcept {
  std::memset(&req, 0, sizeof req);
  std::strncpy(req.ifr_name, name.c_str(), IFNAMSIZ - 1);
  return ::ioctl(fd, SIOCGIFFLAGS, &req) == 0;
}

}  // namespace

RawCanPort::RawCanPort(std::string interface, std::vector<CanId> ids, bool fd)
    : interface_(std::move(interface)), ids_(std::move(ids)), fd_frames_(fd) {}

bool RawCanPort::try_open(const char*& what, int& error) noexcept {
  close();
  error = 0;
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) {
    what = "interface name is empty or longer than 15 characters";
    return false;
  }
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) {
    what =
        "no such interface (ip link shows the CAN interfaces; a vcan: ip link add dev NAME "
        "type vcan)";
    error = errno;
    return false;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    what = "cannot open a CAN raw socket (is the can-raw module loaded?)";
    error = errno;
    return false;
  }
  auto fail = [&](const char* step) {
    what = step;
    error = errno;
    ::close(fd);
    return false;
  };
  ifreq req{};
  if (!interface_flags(fd, interface_, req)) {
    return fail("cannot read the interface's flags");
  }
  if ((req.ifr_flags & IFF_UP) == 0) {
    what = "the interface is down (ip link set NAME up, with its bitrate for a real bus)";
    ::close(fd);
    return false;
  }
  if (fd_frames_) {
    std::memset(&req, 0, sizeof req);
    std::strncpy(req.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd, SIOCGIFMTU, &req) != 0) {
      return fail("cannot read the interface's MTU");
    }
    if (req.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      what =
          "the interface is not in CAN FD mode (its MTU is not 72: ip link set NAME mtu 72, or "
          "fd on for a real controller)";
      ::close(fd);
      return false;
    }
    const int on = 1;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      return fail("the kernel refused CAN FD frames on the socket");
    }
  }
  // Only the configured ids reach us (exact matches, data frames only), and every error frame.
  std::vector<can_filter> filters;
  filters.reserve(ids_.size());
  for (const CanId& id : ids_) {
    can_filter f{};
    f.can_id = id.value | (id.extended ? CAN_EFF_FLAG : 0U);
    f.can_mask = (id.extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    filters.push_back(f);
  }
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
    return fail("cannot set the receive filters");
  }
  const can_err_mask_t errors = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
    return fail("cannot ask for error frames");
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) {
    return fail("cannot ask for receive stamps and drop counts");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return fail("cannot bind to the interface");
  }
  socket_ = fd;
  drops_ = 0;
  return true;
}

void RawCanPort::close() noexcept {
  if (socket_ >= 0) {
    ::close(socket_);
    socket_ = -1;
  }
}

CanRead RawCanPort::read(CanMessage& out, int& error) noexcept {
  if (socket_ < 0) {
    error = EBADF;
    return CanRead::kFailed;
  }
  canfd_frame frame{};
  iovec io{&frame, sizeof frame};
  alignas(cmsghdr)
      std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
          control{};
  msghdr msg{};
  msg.msg_iov = &io;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  const ssize_t n = ::recvmsg(socket_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      return CanRead::kNothing;
    }
    error = errno;
    return CanRead::kFailed;
  }
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&drops_, CMSG_DATA(c), sizeof drops_);
    }
  }
  out.received_ns = net::kernel_stamp_monotonic_ns(msg);
  out.fd = n == static_cast<ssize_t>(CANFD_MTU);
  if (!out.fd && n != static_cast<ssize_t>(CAN_MTU)) {
    return CanRead::kMalformed;
  }
  out.error = (frame.can_id & CAN_ERR_FLAG) != 0U;
  out.error_class = out.error ? (frame.can_id & CAN_ERR_MASK) : 0U;
  out.id.extended = (frame.can_id & CAN_EFF_FLAG) != 0U;
  out.id.value = frame.can_id & (out.id.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.length = frame.len > kMaxCanPayload ? static_cast<std::uint8_t>(kMaxCanPayload) : frame.len;
  std::memcpy(out.data.data(), frame.data, out.length);
  return CanRead::kMessage;
}

int RawCanPort::write(const CanMessage& m) noexcept {
  if (socket_ < 0) {
    return EBADF;
  }
  canfd_frame frame{};
  frame.can_id = m.id.value | (m.id.extended ? CAN_EFF_FLAG : 0U) | (m.error ? CAN_ERR_FLAG : 0U) |
                 (m.error ? m.error_class : 0U);
  const std::size_t max = m.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  frame.len = static_cast<std::uint8_t>(m.length > max ? max : m.length);
  std::memcpy(frame.data, m.data.data(), frame.len);
  const std::size_t size = m.fd ? CANFD_MTU : CAN_MTU;
  const ssize_t n = ::send(socket_, &frame, size, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(size)) {
    return 0;
  }
  return n < 0 ? errno : EIO;
}

}  // namespace mpos::socketcan
