#pragma once
// Counts heap calls (malloc, calloc, realloc, free, the aligned forms — so operator new and
// everything in libstdc++, Eigen and OpenCV too) made on threads that asked to be counted. Link
// `mpos_test_heap_counter` into a test binary to interpose them there; not under sanitizers,
// which bring their own allocator.

#include <cstdint>

namespace mpos::test {

// Start / stop counting on the calling thread. Their signatures fit rt::set_loop_hooks, so an
// RT loop counts from the moment it enters.
void start_heap_counting(const char* thread = "") noexcept;
void stop_heap_counting(const char* thread = "") noexcept;

// Heap calls seen on counting threads so far, and how many threads started counting.
std::uint64_t heap_calls() noexcept;
int heap_counting_threads() noexcept;
void reset_heap_counter() noexcept;

// Counts on this thread for its lifetime: `HeapCountScope scope; …; EXPECT_EQ(scope.calls(), 0)`.
class HeapCountScope {
 public:
  HeapCountScope() noexcept;
  ~HeapCountScope();
  HeapCountScope(const HeapCountScope&) = delete;
  HeapCountScope& operator=(const HeapCountScope&) = delete;
  std::uint64_t calls() const noexcept;

 private:
  std::uint64_t before_;
};

}  // namespace mpos::test
