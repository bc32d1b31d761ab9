#include "stamped_receive.hpp"

#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>

namespace mpos::cellsim {

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void enable_receive_stamps(int fd) {
  const int on = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    throw std::runtime_error(std::string("cannot enable kernel receive stamps: ") +
                             std::strerror(errno));
  }
}

StampedStatus receive_stamped(int fd, char* buffer, std::size_t capacity, std::size_t& size,
                              std::int64_t& arrival_ns) noexcept {
  iovec iov{buffer, capacity};
  // Room for one struct timespec control message, aligned as cmsghdr wants.
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) {
    return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? StampedStatus::kNothing
                                                                       : StampedStatus::kError;
  }
  arrival_ns = realtime_ns();
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      arrival_ns = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
    }
  }
  size = static_cast<std::size_t>(n);
  return (msg.msg_flags & MSG_TRUNC) != 0 ? StampedStatus::kTruncated : StampedStatus::kData;
}

}  // namespace mpos::cellsim
