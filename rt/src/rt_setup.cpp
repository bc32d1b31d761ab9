#include "mpos/rt/rt_setup.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <fstream>
#include <future>
#include <memory>
#include <mutex>
#include <system_error>
#include <utility>

namespace mpos::rt {

namespace {

std::string errno_text(int err) { return std::generic_category().message(err); }

std::string limit_text(int resource) {
  rlimit limit{};
  if (::getrlimit(resource, &limit) != 0) {
    return "unknown";
  }
  return limit.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(limit.rlim_cur);
}

RtStep step(RtStepKind kind, std::string what, int err, const std::string& hint = {}) {
  RtStep s{kind, std::move(what), err == 0, {}};
  if (err != 0) {
    s.detail = errno_text(err);
    if (!hint.empty()) {
      s.detail += " (" + hint + ")";
    }
  }
  return s;
}

RtStep lock_memory() {
  const int err = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno;
  std::string hint;
  if (err == ENOMEM || err == EPERM) {
    hint = "RLIMIT_MEMLOCK is " + limit_text(RLIMIT_MEMLOCK) +
           " bytes; raise it (systemd: LimitMEMLOCK=infinity) or grant CAP_IPC_LOCK";
  }
  return step(RtStepKind::lock_memory, "mlockall(MCL_CURRENT|MCL_FUTURE)", err, hint);
}

// A PREEMPT_RT kernel says so in /sys/kernel/realtime; on any other, scheduling latency has
// no bound worth the name (milliseconds seen on a development VM), whatever the priorities.
RtStep check_realtime_kernel(const char* path) {
  const std::string what = std::string("PREEMPT_RT kernel (") + path + " = 1)";
  std::ifstream in(path);
  std::string value;
  if (in >> value && value == "1") {
    return step(RtStepKind::realtime_kernel, what, 0);
  }
  RtStep s{RtStepKind::realtime_kernel, what, false, {}};
  s.detail = (in ? "it reads " + value : std::string("it does not exist")) +
             ": not a real-time kernel, latency is not bounded (Debian: linux-image-rt-amd64)";
  return s;
}

// The request lasts as long as the descriptor is open, so it is never closed.
RtStep hold_cpu_dma_latency() {
  static std::mutex mutex;
  static int held_fd = -1;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string what = "/dev/cpu_dma_latency = 0 us, held open";
  if (held_fd >= 0) {
    RtStep s = step(RtStepKind::cpu_dma_latency, what, 0);
    s.detail = "already held";
    return s;
  }
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return step(RtStepKind::cpu_dma_latency, what, err,
                err == EACCES ? "needs root or write access to the device" : "");
  }
  const std::int32_t zero = 0;
  const ssize_t written = ::write(fd, &zero, sizeof zero);
  if (written != static_cast<ssize_t>(sizeof zero)) {
    const int err = written < 0 ? errno : EIO;
    ::close(fd);
    return step(RtStepKind::cpu_dma_latency, what, err);
  }
  held_fd = fd;
  return step(RtStepKind::cpu_dma_latency, what, 0);
}

RtStep set_name(const std::string& name) {
  constexpr std::size_t kMaxName = 15;  // TASK_COMM_LEN - 1
  const std::string kept = name.substr(0, kMaxName);
  RtStep s = step(RtStepKind::thread_name, "thread name \"" + kept + "\"",
                  ::pthread_setname_np(::pthread_self(), kept.c_str()));
  if (s.ok && kept.size() < name.size()) {
    s.detail = "truncated from \"" + name + "\" to the kernel's 15 characters";
  }
  return s;
}

RtStep set_affinity(int cpu) {
  const std::string what = "affinity to CPU " + std::to_string(cpu);
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    return step(RtStepKind::affinity, what, EINVAL, "no such CPU");
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  const int err = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  return step(RtStepKind::affinity, what, err,
              err == EINVAL ? "CPU not online or not allowed by this process's cpuset" : "");
}

RtStep set_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  std::string hint;
  if (err == EPERM) {
    hint = "needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " + std::to_string(priority) + ", it is " +
           limit_text(RLIMIT_RTPRIO) + "; in a cgroup also an RT runtime budget";
  } else if (err == EINVAL) {
    hint = "SCHED_FIFO priorities are " + std::to_string(::sched_get_priority_min(SCHED_FIFO)) +
           ".." + std::to_string(::sched_get_priority_max(SCHED_FIFO));
  }
  return step(RtStepKind::scheduling, "SCHED_FIFO priority " + std::to_string(priority), err, hint);
}

// Writes one 4 KiB frame after another, recursively, so the stack below the caller is faulted in
// down to the requested depth. The read after the call keeps the compiler from turning the
// recursion into a loop that would reuse one frame.
constexpr std::size_t kPrefaultChunk = 4096;
thread_local volatile unsigned char prefault_sink = 0;

[[gnu::noinline]] void touch_stack(std::size_t remaining) {
  std::array<volatile unsigned char, kPrefaultChunk> chunk;
  for (std::size_t i = 0; i < chunk.size(); i += 256) {
    chunk[i] = 0;
  }
  chunk.back() = 0;
  if (remaining > chunk.size()) {
    touch_stack(remaining - chunk.size());
  }
  prefault_sink = chunk[0];
}

RtStep prefault_stack(std::size_t bytes) {
  const std::string what = "prefault " + std::to_string(bytes) + " bytes of stack";
  // Refuse rather than run off the end of the stack: compare with what is left below us.
  pthread_attr_t attr;
  int err = ::pthread_getattr_np(::pthread_self(), &attr);
  if (err != 0) {
    return step(RtStepKind::stack_prefault, what, err, "cannot read the stack bounds");
  }
  void* low = nullptr;
  std::size_t size = 0;
  err = ::pthread_attr_getstack(&attr, &low, &size);
  ::pthread_attr_destroy(&attr);
  if (err != 0) {
    return step(RtStepKind::stack_prefault, what, err, "cannot read the stack bounds");
  }
  // Kept free below the prefault for our own frames and a signal handler.
  constexpr std::size_t kHeadroom = std::size_t{32} * 1024;
  const unsigned char marker = 0;
  const auto here = reinterpret_cast<std::uintptr_t>(&marker);
  const auto bottom = reinterpret_cast<std::uintptr_t>(low);
  const std::size_t left = here > bottom ? here - bottom : 0;
  if (bytes > left || left - bytes < kHeadroom) {  // (no sum: it could wrap)
    return step(RtStepKind::stack_prefault, what, ENOMEM,
                "only " + std::to_string(left) + " bytes of stack are left below the caller, " +
                    std::to_string(kHeadroom) + " of them kept free");
  }
  touch_stack(bytes);
  return step(RtStepKind::stack_prefault, what, 0);
}

void throw_if_required(bool required, const RtReport& report) {
  if (required && !report.all_ok()) {
    throw RtSetupError(report);
  }
}

RtReport thread_steps(const RtThreadSettings& settings) {
  RtReport report;
  if (!settings.name.empty()) {
    report.steps.push_back(set_name(settings.name));
  }
  if (settings.cpu != -1) {
    report.steps.push_back(set_affinity(settings.cpu));
  }
  if (settings.priority != 0) {
    report.steps.push_back(set_fifo_priority(settings.priority));
  }
  if (settings.stack_prefault_bytes != 0) {
    report.steps.push_back(prefault_stack(settings.stack_prefault_bytes));
  }
  return report;
}

}  // namespace

bool RtReport::all_ok() const noexcept {
  for (const RtStep& s : steps) {
    if (!s.ok) {
      return false;
    }
  }
  return true;
}

const RtStep* RtReport::find(RtStepKind kind) const noexcept {
  for (const RtStep& s : steps) {
    if (s.kind == kind) {
      return &s;
    }
  }
  return nullptr;
}

std::string RtReport::failures() const {
  std::string text;
  for (const RtStep& s : steps) {
    if (!s.ok) {
      text += (text.empty() ? "" : "; ") + s.what + ": " + s.detail;
    }
  }
  return text;
}

std::string RtReport::to_string() const {
  std::string text;
  for (const RtStep& s : steps) {
    text += (s.ok ? "ok   " : "FAIL ") + s.what;
    if (!s.detail.empty()) {
      text += (s.ok ? " (" + s.detail + ")" : ": " + s.detail);
    }
    text += '\n';
  }
  return text;
}

RtSetupError::RtSetupError(RtReport report)
    : std::runtime_error("real-time set-up failed: " + report.failures()),
      report_(std::move(report)) {}

RtReport prepare_process(const RtProcessSettings& settings) {
  RtReport report;
  if (settings.check_kernel) {
    report.steps.push_back(check_realtime_kernel("/sys/kernel/realtime"));
  }
  if (settings.lock_memory) {
    report.steps.push_back(lock_memory());
  }
  if (settings.hold_cpu_dma_latency) {
    report.steps.push_back(hold_cpu_dma_latency());
  }
  throw_if_required(settings.require_rt, report);
  return report;
}

RtReport prepare_this_thread(const RtThreadSettings& settings) {
  RtReport report = thread_steps(settings);
  throw_if_required(settings.require_rt, report);
  return report;
}

// What the new thread needs; it owns this and deletes it when it ends.
struct RtThread::Launch {
  RtThreadSettings settings;
  std::function<void()> body;
  std::promise<RtReport> report;
  std::exception_ptr* body_error;
};

void* RtThread::entry(void* arg) noexcept {
  const std::unique_ptr<Launch> launch(static_cast<Launch*>(arg));
  bool run_body = false;
  try {
    RtReport report = thread_steps(launch->settings);
    run_body = !launch->settings.require_rt || report.all_ok();
    launch->report.set_value(std::move(report));
  } catch (...) {
    launch->report.set_exception(std::current_exception());
  }
  if (run_body) {
    try {
      launch->body();
    } catch (...) {
      *launch->body_error = std::current_exception();
    }
  }
  return nullptr;
}

RtThread::~RtThread() {
  if (running_) {
    ::pthread_join(thread_, nullptr);
  }
}

void RtThread::start(const RtThreadSettings& settings, std::function<void()> body) {
  if (running_) {
    throw std::logic_error("RtThread::start: already started");
  }
  report_ = {};
  body_error_ = nullptr;

  pthread_attr_t attr;
  ::pthread_attr_init(&attr);
  // Enough stack for the prefault plus the frames above it; never less than the default.
  std::size_t stack = 0;
  ::pthread_attr_getstacksize(&attr, &stack);
  constexpr std::size_t kAbovePrefault = std::size_t{256} * 1024;
  const std::size_t wanted = settings.stack_prefault_bytes + kAbovePrefault;
  if (wanted > stack) {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    ::pthread_attr_setstacksize(&attr, (wanted + page - 1) / page * page);
  }

  auto launch = std::make_unique<Launch>(Launch{settings, std::move(body), {}, &body_error_});
  std::future<RtReport> report = launch->report.get_future();
  const int err = ::pthread_create(&thread_, &attr, &RtThread::entry, launch.get());
  ::pthread_attr_destroy(&attr);
  if (err != 0) {
    throw std::system_error(err, std::generic_category(), "RtThread: pthread_create");
  }
  [[maybe_unused]] Launch* const owned_by_thread = launch.release();
  running_ = true;

  try {
    report_ = report.get();
  } catch (...) {
    join();
    throw;
  }
  if (settings.require_rt && !report_.all_ok()) {
    join();
    throw RtSetupError(report_);
  }
}

void RtThread::join() {
  if (!running_) {
    return;
  }
  ::pthread_join(thread_, nullptr);
  running_ = false;
  if (body_error_) {
    std::rethrow_exception(std::exchange(body_error_, nullptr));
  }
}

}  // namespace mpos::rt
