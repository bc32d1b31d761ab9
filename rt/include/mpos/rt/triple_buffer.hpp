#pragma once
// A latest-value hand-off between two threads: a triple buffer. It carries the active model
// (s0, J, gains, limits) from the non-RT side to the RT loop, and the newest frame and command
// between the RT threads and to the non-RT side. One writer publishes whole values; one reader
// takes the newest complete value at a cycle boundary. Neither side ever waits for the other, and
// the reader never sees a torn value, because the writer only ever writes a buffer the reader does
// not hold.
//
// Three buffers: the reader's, the writer's, and a spare ("middle") whose index is exchanged
// atomically together with a "fresh" bit. publish() fills the writer's buffer and swaps it with
// the middle one (fresh set); latest() swaps the reader's buffer with the middle one only when the
// fresh bit is set. Each is one atomic exchange: wait-free, a bounded number of steps.
//
// Why not a seqlock: a seqlock reader copies the value and retries if the writer was active
// meanwhile, so under a writer that publishes often the RT reader may retry without bound (and it
// copies the whole value every cycle: about 200 KB for the model). Here the reader never retries
// and, when nothing new arrived, copies nothing: latest() returns a reference into its own
// buffer. The price is 3 copies of T in memory.
//
// T need not be trivially copyable (see fixed_size_value.hpp): the buffers are never read and
// written at the same time, so any copy that does not allocate is safe; the model (about 200 KB)
// with its Eigen matrices qualifies.
//
// The writer's intermediate values are not all seen: if it publishes twice between two reads,
// the reader gets only the second; version() tells it which one it holds.

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "mpos/rt/cache_line.hpp"
#include "mpos/rt/fixed_size_value.hpp"

namespace mpos::rt {

template <typename T>
class TripleBuffer {
  static_assert(FixedSizeValue<T>, "TripleBuffer carries values that copy without the heap");

 public:
  // Every buffer starts as `initial`, version 0 (nothing published yet).
  explicit TripleBuffer(const T& initial) noexcept
      : slots_{Slot{initial, 0}, Slot{initial, 0}, Slot{initial, 0}} {}
  TripleBuffer() noexcept requires std::is_default_constructible_v<T> : TripleBuffer(T{}) {}

  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;
  TripleBuffer(TripleBuffer&&) = delete;
  TripleBuffer& operator=(TripleBuffer&&) = delete;
  ~TripleBuffer() = default;

  // Writer only (one thread, or calls serialized by the caller). Copies `value` in and makes it
  // the newest; returns its version (1 for the first publication, then 2, 3, ...).
  std::uint64_t publish(const T& value) noexcept {
    Slot& slot = slots_[writer_.index];
    slot.value = value;
    slot.version = ++writer_.published;
    // Release: the value is complete before the reader can take this buffer. Acquire: the reader
    // has finished with the buffer we get back (it released it with its own exchange).
    const unsigned previous = middle_.exchange(writer_.index | kFresh, std::memory_order_acq_rel);
    writer_.index = previous & kIndexMask;
    return writer_.published;
  }

  // Writer only: how many values it has published.
  std::uint64_t published() const noexcept { return writer_.published; }

  // Reader only. Returns the newest published value (or the initial one). The reference stays
  // valid and unchanged until the reader's next call to latest().
  const T& latest() noexcept {
    // A relaxed peek: missing a publication that is happening right now only defers it to the
    // next cycle, and the exchange below does the synchronization.
    reader_.updated = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (reader_.updated) {
      const unsigned previous = middle_.exchange(reader_.index, std::memory_order_acq_rel);
      reader_.index = previous & kIndexMask;
    }
    return slots_[reader_.index].value;
  }

  // Reader only: whether the last latest() picked up a value the reader had not held before.
  bool updated() const noexcept { return reader_.updated; }

  // Reader only: the version of the value the last latest() returned (0 = the initial value).
  std::uint64_t version() const noexcept { return slots_[reader_.index].version; }

 private:
  static constexpr unsigned kIndexMask = 0x3;
  static constexpr unsigned kFresh = 0x4;

  // One line at least per buffer, so the writer filling one never disturbs the reader's.
  struct alignas(kCacheLine) Slot {
    T value;
    std::uint64_t version;
  };

  struct alignas(kCacheLine) WriterSide {
    unsigned index = 1;
    std::uint64_t published = 0;
  };

  struct alignas(kCacheLine) ReaderSide {
    unsigned index = 0;
    bool updated = false;
  };

  std::array<Slot, 3> slots_;
  alignas(kCacheLine) std::atomic<unsigned> middle_{2};
  WriterSide writer_;
  ReaderSide reader_;

  static_assert(std::atomic<unsigned>::is_always_lock_free);
};

}  // namespace mpos::rt
