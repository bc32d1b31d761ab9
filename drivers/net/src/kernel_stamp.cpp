#include "mpos/net/kernel_stamp.hpp"

#include <cstring>
#include <ctime>

namespace mpos::net {

namespace {

std::int64_t clock_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::int64_t kernel_stamp_monotonic_ns(msghdr& msg) noexcept {
  const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      const std::int64_t age =
          clock_ns(CLOCK_REALTIME) -
          (static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec);
      return age >= 0 ? now - age : now;  // a clock step backwards: no better time than now
    }
  }
  return now;
}

}  // namespace mpos::net
