#include "heap_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>

// glibc's own entry points, so the interposed versions below can pass every call on.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_calls{0};
std::atomic<int> g_threads{0};

// Set MPOS_ABORT_ON_RT_HEAP=1 to stop at the first counted call (then `bt` in gdb shows where).
void count() {
  if (t_counting) {
    g_calls.fetch_add(1, std::memory_order_relaxed);
    if (std::getenv("MPOS_ABORT_ON_RT_HEAP") != nullptr) {
      std::abort();
    }
  }
}
}  // namespace

namespace mpos::test {

void start_heap_counting(const char* /*thread*/) noexcept {
  t_counting = true;
  g_threads.fetch_add(1);
}
void stop_heap_counting(const char* /*thread*/) noexcept { t_counting = false; }
std::uint64_t heap_calls() noexcept { return g_calls.load(); }
int heap_counting_threads() noexcept { return g_threads.load(); }
void reset_heap_counter() noexcept {
  g_calls.store(0);
  g_threads.store(0);
}

HeapCountScope::HeapCountScope() noexcept : before_(g_calls.load()) { t_counting = true; }
HeapCountScope::~HeapCountScope() { t_counting = false; }
std::uint64_t HeapCountScope::calls() const noexcept { return g_calls.load() - before_; }

}  // namespace mpos::test

extern "C" {
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void free(void* p) {
  if (p != nullptr) {
    count();
  }
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}
}
