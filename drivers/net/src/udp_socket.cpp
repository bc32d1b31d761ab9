#include "mpos/net/udp_socket.hpp"

#include "mpos/net/kernel_stamp.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace mpos::net {

std::string Endpoint::to_string() const {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(addr.sin_port));
}

Endpoint make_endpoint(const std::string& address, int port) {
  if (port < 0 || port > 65535) {
    throw std::invalid_argument("port " + std::to_string(port) + " is outside 0..65535");
  }
  Endpoint e;
  e.addr.sin_family = AF_INET;
  e.addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &e.addr.sin_addr) != 1) {
    throw std::invalid_argument("'" + address + "' is not an IPv4 address such as 127.0.0.1");
  }
  return e;
}

UdpSocket::UdpSocket(const Endpoint& local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  }
  // Room for bursts while a thread is briefly preempted.
  const int buffer = 1 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  // The kernel stamps each datagram's arrival: how long the robot was silent is then known
  // however late this process got round to reading.
  const int on = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.addr), sizeof local.addr) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot bind " + local.to_string() + ": " + std::strerror(err));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

RecvStatus UdpSocket::receive(char* buffer, std::size_t capacity, std::size_t& size, Endpoint& from,
                              std::int64_t timeout_ns, std::int64_t* arrival_ns) noexcept {
  if (timeout_ns > 0) {
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
                      static_cast<long>(timeout_ns % 1'000'000'000)};
    const int ready = ::ppoll(&p, 1, &ts, nullptr);
    if (ready == 0 || (ready < 0 && errno == EINTR)) {
      return RecvStatus::kNothing;
    }
    if (ready < 0) {
      return RecvStatus::kError;
    }
  }
  iovec iov{buffer, capacity};
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
  msghdr msg{};
  msg.msg_name = &from.addr;
  msg.msg_namelen = sizeof from.addr;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) {
    return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? RecvStatus::kNothing
                                                                       : RecvStatus::kError;
  }
  if (arrival_ns != nullptr) {
    *arrival_ns = kernel_stamp_monotonic_ns(msg);
  }
  size = std::min(static_cast<std::size_t>(n), capacity);
  return static_cast<std::size_t>(n) > capacity ? RecvStatus::kTruncated : RecvStatus::kData;
}

bool UdpSocket::send_to(const char* data, std::size_t size, const Endpoint& to) noexcept {
  const ssize_t n = ::sendto(fd_, data, size, MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&to.addr), sizeof to.addr);
  return n == static_cast<ssize_t>(size);
}

Endpoint UdpSocket::local() const {
  Endpoint e;
  socklen_t len = sizeof e.addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&e.addr), &len);
  return e;
}

}  // namespace mpos::net
