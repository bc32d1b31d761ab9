#include <fcntl.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <string>
#include <thread>

#include "mpos/rt/rt_setup.hpp"

// This machine may or may not grant real-time scheduling, memory locking or the DMA latency
// device. The tests therefore never require a step to succeed; they require the report to tell the
// truth, checked against what the kernel says afterwards from inside the thread (or process).

namespace mpos::rt {
namespace {

constexpr std::size_t kPrefault = 256 * 1024;
constexpr std::size_t kTouch = 128 * 1024;  // less than kPrefault: inside the prefaulted region

// What the kernel says about the calling thread.
struct ThreadFacts {
  int policy = -1;
  int priority = -1;
  cpu_set_t cpus{};
  std::string name;
  long stack_faults = -1;  // minor faults while touching kTouch bytes of stack
};

long minor_faults() {
  rusage usage{};
  ::getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

thread_local volatile unsigned char sink = 0;

[[gnu::noinline]] void touch(std::size_t remaining) {
  std::array<volatile unsigned char, 4096> chunk;
  for (std::size_t i = 0; i < chunk.size(); i += 256) {
    chunk[i] = 1;
  }
  if (remaining > chunk.size()) {
    touch(remaining - chunk.size());
  }
  sink = chunk[0];
}

ThreadFacts facts_of_this_thread() {
  ThreadFacts f;
  sched_param param{};
  ::pthread_getschedparam(::pthread_self(), &f.policy, &param);
  f.priority = param.sched_priority;
  CPU_ZERO(&f.cpus);
  ::sched_getaffinity(0, sizeof f.cpus, &f.cpus);
  std::array<char, 16> name{};
  ::pthread_getname_np(::pthread_self(), name.data(), name.size());
  f.name = name.data();
  const long before = minor_faults();
  touch(kTouch);
  f.stack_faults = minor_faults() - before;
  return f;
}

cpu_set_t process_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  ::sched_getaffinity(0, sizeof set, &set);
  return set;
}

int last_allowed_cpu() {
  const cpu_set_t set = process_cpus();
  int last = 0;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(static_cast<std::size_t>(cpu), &set)) {
      last = cpu;
    }
  }
  return last;
}

cpu_set_t only(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  return set;
}

// The facts the thread reported must match each step's claim.
void expect_truthful(const RtReport& report, const RtThreadSettings& settings,
                     const ThreadFacts& facts, const ThreadFacts& unprepared) {
  SCOPED_TRACE(report.to_string());
  if (const RtStep* s = report.find(RtStepKind::thread_name)) {
    EXPECT_EQ(s->ok, facts.name == settings.name.substr(0, 15)) << facts.name;
  }
  if (const RtStep* s = report.find(RtStepKind::affinity)) {
    const cpu_set_t wanted = only(settings.cpu);
    const cpu_set_t inherited = process_cpus();
    if (s->ok) {
      EXPECT_TRUE(CPU_EQUAL(&facts.cpus, &wanted));
    } else {
      EXPECT_TRUE(CPU_EQUAL(&facts.cpus, &inherited));
      EXPECT_FALSE(s->detail.empty());
    }
  }
  if (const RtStep* s = report.find(RtStepKind::scheduling)) {
    if (s->ok) {
      EXPECT_EQ(facts.policy, SCHED_FIFO);
      EXPECT_EQ(facts.priority, settings.priority);
    } else {
      EXPECT_EQ(facts.policy, SCHED_OTHER);
      EXPECT_FALSE(s->detail.empty());
    }
  }
  if (const RtStep* s = report.find(RtStepKind::stack_prefault); s != nullptr && s->ok) {
    // Touching prefaulted stack again must not fault (much); an unprepared thread's may.
    EXPECT_LE(facts.stack_faults, static_cast<long>(kTouch / 4096 / 4));
    EXPECT_LE(facts.stack_faults, unprepared.stack_faults + 1);
  }
}

ThreadFacts facts_of_a_plain_thread() {
  ThreadFacts f;
  std::thread t([&] { f = facts_of_this_thread(); });
  t.join();
  return f;
}

TEST(RtThread, ReportsEveryStepAsTheKernelSeesItAndRunsTheBodyAfterSetUp) {
  const RtThreadSettings settings{"mpos-rt-test", 10, last_allowed_cpu(), kPrefault, false};
  ThreadFacts facts;
  std::promise<void> go;
  std::shared_future<void> go_signal = go.get_future().share();
  RtThread thread;
  thread.start(settings, [&] {
    go_signal.wait();  // blocks, not spins: this thread may be SCHED_FIFO on a shared core
    facts = facts_of_this_thread();
  });
  // The report is complete as soon as start() returns, while the body waits.
  const RtReport& report = thread.report();
  ASSERT_EQ(report.steps.size(), 4U) << report.to_string();
  EXPECT_NE(report.find(RtStepKind::thread_name), nullptr);
  EXPECT_NE(report.find(RtStepKind::affinity), nullptr);
  EXPECT_NE(report.find(RtStepKind::scheduling), nullptr);
  EXPECT_NE(report.find(RtStepKind::stack_prefault), nullptr);
  go.set_value();
  thread.join();
  expect_truthful(report, settings, facts, facts_of_a_plain_thread());
  std::cout << "RT set-up on this machine:\n" << report.to_string();
}

TEST(RtThread, AFailedStepIsOnlyReportedWhenRtIsNotRequired) {
  // 100 is outside SCHED_FIFO's 1..99 on every kernel: this step fails everywhere.
  const RtThreadSettings settings{"mpos-bad-prio", 100, -1, 0, false};
  ThreadFacts facts;
  bool ran = false;
  RtThread thread;
  thread.start(settings, [&] {
    ran = true;
    facts = facts_of_this_thread();
  });
  thread.join();
  EXPECT_TRUE(ran);
  const RtStep* s = thread.report().find(RtStepKind::scheduling);
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->ok);
  EXPECT_NE(s->detail.find("Invalid argument"), std::string::npos) << s->detail;
  EXPECT_FALSE(thread.report().all_ok());
  EXPECT_EQ(facts.policy, SCHED_OTHER);
  EXPECT_EQ(thread.report().find(RtStepKind::affinity), nullptr);  // not asked for, not listed
}

TEST(RtThread, AFailedStepIsFatalWhenRtIsRequiredAndTheBodyNeverRuns) {
  // No machine this runs on has CPU 1000 online.
  const RtThreadSettings settings{"mpos-bad-cpu", 0, 1000, 0, true};
  std::atomic<bool> ran{false};
  RtThread thread;
  try {
    thread.start(settings, [&] { ran = true; });
    FAIL() << "start() accepted a failed required step";
  } catch (const RtSetupError& e) {
    EXPECT_NE(std::string(e.what()).find("affinity to CPU 1000"), std::string::npos) << e.what();
    EXPECT_FALSE(e.report().all_ok());
  }
  EXPECT_FALSE(thread.joinable());
  EXPECT_FALSE(ran);
  const RtStep* s = thread.report().find(RtStepKind::affinity);
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->ok);
  const RtStep* name = thread.report().find(RtStepKind::thread_name);
  ASSERT_NE(name, nullptr);  // the other steps were still attempted and reported
}

TEST(RtThread, RethrowsAnExceptionFromTheBodyOnJoin) {
  RtThread thread;
  thread.start({}, [] { throw std::runtime_error("body failed"); });
  EXPECT_THROW(thread.join(), std::runtime_error);
  EXPECT_TRUE(thread.report().steps.empty());  // nothing asked, nothing done
}

TEST(PrepareThisThread, ThrowsNamingTheStepWhenRequired) {
  std::thread t([] {
    const RtThreadSettings settings{"", 100, -1, 0, true};
    try {
      prepare_this_thread(settings);
      ADD_FAILURE() << "accepted priority 100";
    } catch (const RtSetupError& e) {
      EXPECT_NE(std::string(e.what()).find("SCHED_FIFO priority 100"), std::string::npos);
    }
    int policy = -1;
    sched_param param{};
    ::pthread_getschedparam(::pthread_self(), &policy, &param);
    EXPECT_EQ(policy, SCHED_OTHER);
  });
  t.join();
}

TEST(PrepareThisThread, RefusesToPrefaultMoreStackThanTheThreadHas) {
  std::thread t([] {
    const RtReport report = prepare_this_thread({"", 0, -1, std::size_t{1} << 30, false});
    const RtStep* s = report.find(RtStepKind::stack_prefault);
    ASSERT_NE(s, nullptr);
    EXPECT_FALSE(s->ok);
    EXPECT_NE(s->detail.find("bytes of stack are left"), std::string::npos) << s->detail;
  });
  t.join();
}

TEST(PrepareThisThread, TruncatesALongNameToTheKernelLimitAndSaysSo) {
  std::thread t([] {
    const std::string name = "mpos-acquisition-stage";
    const RtReport report = prepare_this_thread({name, 0, -1, 0, false});
    const RtStep* s = report.find(RtStepKind::thread_name);
    ASSERT_NE(s, nullptr);
    const ThreadFacts facts = facts_of_this_thread();
    EXPECT_EQ(s->ok, facts.name == name.substr(0, 15));
    if (s->ok) {
      EXPECT_NE(s->detail.find("truncated"), std::string::npos);
    }
  });
  t.join();
}

TEST(RtReport, NamesEveryFailedStepWithItsReason) {
  RtReport report;
  report.steps.push_back({RtStepKind::lock_memory, "mlockall", true, {}});
  report.steps.push_back({RtStepKind::scheduling, "SCHED_FIFO priority 80", false, "nope"});
  report.steps.push_back({RtStepKind::affinity, "affinity to CPU 3", false, "gone"});
  EXPECT_FALSE(report.all_ok());
  EXPECT_EQ(report.failures(), "SCHED_FIFO priority 80: nope; affinity to CPU 3: gone");
  EXPECT_EQ(report.to_string(),
            "ok   mlockall\nFAIL SCHED_FIFO priority 80: nope\nFAIL affinity to CPU 3: gone\n");
  const RtSetupError error(report);
  EXPECT_EQ(std::string(error.what()),
            "real-time set-up failed: SCHED_FIFO priority 80: nope; affinity to CPU 3: gone");
  EXPECT_TRUE(RtReport{}.all_ok());
}

// Process-wide steps change the whole process (locked memory, a held device), so they run in a
// forked child, which prints what disagrees with the report; empty output means truthful.
std::string in_child(const std::function<std::string()>& check) {
  std::array<int, 2> pipe_fds{};
  if (::pipe(pipe_fds.data()) != 0) {
    return "pipe failed";
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    const std::string message = check();
    const ssize_t written = ::write(pipe_fds[1], message.data(), message.size());
    ::_exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
  }
  ::close(pipe_fds[1]);
  std::string message;
  std::array<char, 512> buffer{};
  ssize_t n = 0;
  while ((n = ::read(pipe_fds[0], buffer.data(), buffer.size())) > 0) {
    message.append(buffer.data(), static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    message += " (child did not exit cleanly)";
  }
  return message;
}

bool holds_dma_latency_fd() {
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    if (std::filesystem::read_symlink(entry.path(), ec) == "/dev/cpu_dma_latency") {
      return true;
    }
  }
  return false;
}

long locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) {
      return std::stol(line.substr(6));
    }
  }
  return -1;
}

TEST(PrepareProcess, HoldsTheDmaLatencyDeviceExactlyWhenItSaysSo) {
  const std::string mismatch = in_child([] {
    const RtReport report = prepare_process({false, true, false});
    const RtStep* s = report.find(RtStepKind::cpu_dma_latency);
    std::string out = "report:\n" + report.to_string();
    bool truthful = s != nullptr && s->ok == holds_dma_latency_fd();
    if (truthful && s->ok) {
      // The device reads back the effective request: ours, 0 us.
      std::int32_t value = -1;
      const int fd = ::open("/dev/cpu_dma_latency", O_RDONLY | O_CLOEXEC);
      truthful = fd >= 0 && ::read(fd, &value, sizeof value) == sizeof value && value == 0;
      out += "read back " + std::to_string(value) + "\n";
      // Asking again keeps the one held descriptor.
      const RtReport again = prepare_process({false, true, false});
      truthful = truthful && again.all_ok() && again.steps[0].detail == "already held";
    }
    return truthful ? std::string() : out;
  });
  EXPECT_EQ(mismatch, "");
}

TEST(PrepareProcess, LocksMemoryExactlyWhenItSaysSo) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "mlockall would try to lock the sanitizer's terabytes of shadow memory";
#endif
  const std::string mismatch = in_child([] {
    const long before = locked_kib();
    const RtReport report = prepare_process({true, false, false});
    const RtStep* s = report.find(RtStepKind::lock_memory);
    const long after = locked_kib();
    const bool truthful = s != nullptr && before == 0 && s->ok == (after > 0);
    return truthful ? std::string()
                    : "VmLck " + std::to_string(before) + " -> " + std::to_string(after) +
                          " kB, report:\n" + report.to_string();
  });
  EXPECT_EQ(mismatch, "");
}

TEST(PrepareProcess, ReportsWhetherTheKernelIsPreemptRt) {
  const RtReport report = prepare_process({false, false, false, true});
  const RtStep* s = report.find(RtStepKind::realtime_kernel);
  ASSERT_NE(s, nullptr);
  std::ifstream in("/sys/kernel/realtime");
  std::string value;
  const bool rt = static_cast<bool>(in >> value) && value == "1";
  EXPECT_EQ(s->ok, rt) << report.to_string();
  if (!rt) {
    EXPECT_NE(s->detail.find("not a real-time kernel"), std::string::npos) << s->detail;
    EXPECT_THROW(prepare_process({false, false, true, true}), RtSetupError);
  }
}

TEST(PrepareProcess, DoesNothingWhenNothingIsAsked) {
  const RtReport report = prepare_process({});
  EXPECT_TRUE(report.steps.empty());
  EXPECT_TRUE(report.all_ok());
}

}  // namespace
}  // namespace mpos::rt
