#pragma once
// A bounded wait on a 32-bit counter, for one RT thread waiting on another's result with a
// deadline (std::atomic::wait has no timeout). The waiter sleeps in the kernel, so a higher-
// priority waiter on the same CPU does not starve the thread it waits for, as a spin would.

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <ctime>

namespace mpos::rt {

// Sleeps while `word` still holds `seen`, at most `timeout_ns`; returns at once if it does not.
// Spurious returns are possible: the caller re-checks its condition and its deadline.
inline void futex_wait_for(std::atomic<std::uint32_t>& word, std::uint32_t seen,
                           std::int64_t timeout_ns) noexcept {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
              static_cast<long>(timeout_ns % 1'000'000'000)};
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the futex ABI takes the word's
  // address
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, seen, &ts,
          nullptr, 0);
}

inline void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept {
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): as above
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, 0x7fffffff,
          nullptr, nullptr, 0);
}

}  // namespace mpos::rt
