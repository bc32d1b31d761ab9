#pragma once
// Receiving with the kernel's arrival stamp (SO_TIMESTAMPNS), so an answer's latency is measured
// when it reached the host and not when the cycle thread got round to reading it: a hiccup of
// the simulator does not make mposd look late, and a late mposd shows however quickly we read.
// The stamps are CLOCK_REALTIME; compare them with realtime_ns().

#include <cstddef>
#include <cstdint>

namespace mpos::cellsim {

std::int64_t realtime_ns() noexcept;

// Throws std::runtime_error when the socket option cannot be set.
void enable_receive_stamps(int fd);

enum class StampedStatus { kData, kNothing, kTruncated, kError };

// Takes one waiting datagram without blocking. `arrival_ns` is the kernel's stamp, or the time
// of the read when the kernel gave none.
StampedStatus receive_stamped(int fd, char* buffer, std::size_t capacity, std::size_t& size,
                              std::int64_t& arrival_ns) noexcept;

}  // namespace mpos::cellsim
