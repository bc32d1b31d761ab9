#pragma once
// Real-time preparation, done once at start-up (it allocates; never call it from a loop):
// - for the process: lock all memory, hold /dev/cpu_dma_latency at 0 for the process lifetime;
// - for each RT thread: name, CPU affinity, SCHED_FIFO priority, prefaulted stack.
//
// Every step reports what it did in an RtStep, so the daemon can log exactly which guarantees it
// runs with (a VM, a container or a missing capability refuses some). Whether a refusal is fatal
// is the configuration's choice:
// - require_rt = false: the functions return the report; failed steps are only reported.
// - require_rt = true: every step is still attempted, then a failure throws RtSetupError, which
//   names the failed steps and carries the whole report for the log. RtThread does not run the
//   body then, and its start() throws.

#include <pthread.h>

#include <cstddef>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpos::rt {

struct RtThreadSettings {
  std::string name;                      // at most 15 characters are kept (the kernel's limit)
  int priority = 0;                      // SCHED_FIFO 1..99; 0 leaves the thread SCHED_OTHER
  int cpu = -1;                          // the one CPU to run on; -1 leaves the affinity alone
  std::size_t stack_prefault_bytes = 0;  // stack to fault in now; 0 = none
  bool require_rt = false;               // a failed step throws RtSetupError
};

struct RtProcessSettings {
  bool lock_memory = false;           // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool hold_cpu_dma_latency = false;  // write 0 to /dev/cpu_dma_latency and keep it open
  bool require_rt = false;            // a failed step throws RtSetupError
  bool check_kernel = false;          // report whether the kernel is PREEMPT_RT (a step)
};

enum class RtStepKind {
  realtime_kernel,  // /sys/kernel/realtime reads 1 (PREEMPT_RT)
  lock_memory,
  cpu_dma_latency,
  thread_name,
  affinity,
  scheduling,
  stack_prefault,
};

// One step of the set-up. Steps that were not asked for are not listed.
struct RtStep {
  RtStepKind kind = RtStepKind::lock_memory;
  std::string what;  // what was attempted, e.g. "SCHED_FIFO priority 80"
  bool ok = false;
  std::string detail;  // why it failed (errno text and a hint), or a note on success
};

struct RtReport {
  std::vector<RtStep> steps;

  bool all_ok() const noexcept;
  // The step of this kind, or nullptr if it was not attempted.
  const RtStep* find(RtStepKind kind) const noexcept;
  // "what: detail" of every failed step, joined by "; " (empty when all succeeded).
  std::string failures() const;
  // One line per step ("ok   ..." / "FAIL ..."), for the start-up log.
  std::string to_string() const;
};

class RtSetupError : public std::runtime_error {
 public:
  explicit RtSetupError(RtReport report);
  const RtReport& report() const noexcept { return report_; }

 private:
  RtReport report_;
};

// Process-wide steps. The /dev/cpu_dma_latency descriptor is kept open until the process exits
// (closing it would drop the request); calling this again reports it as already held.
RtReport prepare_process(const RtProcessSettings& settings);

// Applies the thread steps to the calling thread, in the order name, affinity, scheduling (so a
// high priority never runs on the wrong CPU), stack prefault.
RtReport prepare_this_thread(const RtThreadSettings& settings);

// A thread that is prepared with RtThreadSettings before its body runs.
class RtThread {
 public:
  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  RtThread(RtThread&&) = delete;
  RtThread& operator=(RtThread&&) = delete;
  // Joins: the body must return by itself (have it watch a stop flag).
  ~RtThread();

  // Creates the thread (its stack sized to hold the prefault), waits until the thread has run its
  // set-up and returns with report() filled in; the body runs after that, on the new thread.
  // Throws std::logic_error if already started, std::system_error if the thread cannot be created,
  // and RtSetupError (after joining; the body never ran) if settings.require_rt and a step failed.
  void start(const RtThreadSettings& settings, std::function<void()> body);

  // Waits for the body to return; rethrows an exception that escaped the body.
  void join();
  bool joinable() const noexcept { return running_; }

  const RtReport& report() const noexcept { return report_; }

 private:
  struct Launch;
  static void* entry(void* launch) noexcept;

  pthread_t thread_{};
  bool running_ = false;
  RtReport report_;
  std::exception_ptr body_error_;
};

}  // namespace mpos::rt
