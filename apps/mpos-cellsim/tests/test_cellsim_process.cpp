// The built mpos-cellsim against a fake mposd over loopback: the peer answers every <Rob> with
// <Sen Type="ImFree"> echoing the IPOC, a configurable RKorr X and the hand-over outputs
// (DiO, Out.o1 = done, Out.o2 = fault); the checks go through `mpos-cellsim ctl`.
// Each fake mposd binds a port the kernel picks (port 0), so runs never collide; control sockets
// in a fresh temporary directory per case.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mpos/net/udp_socket.hpp"
#include "mpos/rsi/robot_packet.hpp"
#include "mpos/rsi/sensor_reply.hpp"
#include "mpos/udp/signal_datagram.hpp"

namespace {

using nlohmann::json;
using std::chrono::milliseconds;

constexpr const char* kBin = MPOS_CELLSIM_BIN;

bool wait_until(const std::function<bool()>& ready, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) {
      return true;
    }
    std::this_thread::sleep_for(milliseconds(5));
  }
  return ready();
}

// One <Rob> packet as the fake mposd received it.
struct Seen {
  std::uint64_t ipoc = 0;
  std::int64_t delay = 0;
  std::array<bool, 4> has{};
  std::array<double, 4> value{};
  bool has_request = false;
  int request = 0;
  double rist_x = 0.0;
};

class FakeMposd {
 public:
  FakeMposd()
      : socket_(mpos::net::make_endpoint("127.0.0.1", 0)),
        layout_("ImFree", mpos::rsi::TagSet{"DiO", "Out.o1", "Out.o2"}),
        tags_{"AK.A1", "AK.A2", "AK.A3", "AK.A4", "In.i1"},
        thread_([this] { run(); }) {}
  FakeMposd(const FakeMposd&) = delete;
  FakeMposd& operator=(const FakeMposd&) = delete;
  int port() const { return ntohs(socket_.local().addr.sin_port); }
  ~FakeMposd() {
    stop_.store(true);
    thread_.join();
  }

  std::atomic<bool> answer{true};
  std::atomic<double> rkorr_x{0.0};
  std::atomic<int> done_after{-1};  // done = 1 from the N-th packet of a request = 1 run

  std::vector<Seen> seen() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }
  std::size_t count() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return seen_.size();
  }
  int unparsed() const { return unparsed_.load(); }

 private:
  void run() {
    std::array<char, 65536> rx{};
    std::array<char, 2048> tx{};
    int request_run = 0;
    while (!stop_.load()) {
      std::size_t n = 0;
      mpos::net::Endpoint from;
      if (socket_.receive(rx.data(), rx.size(), n, from, 20'000'000) !=
          mpos::net::RecvStatus::kData) {
        continue;
      }
      mpos::rsi::RobotPacket p;
      if (mpos::rsi::parse_robot_packet(std::string_view(rx.data(), n), tags_, p) !=
          mpos::rsi::ParseResult::ok) {
        ++unparsed_;
        continue;
      }
      Seen s;
      s.ipoc = p.ipoc;
      s.delay = p.delay;
      for (std::size_t i = 0; i < 4; ++i) {
        s.has[i] = p.has_tag(i);
        s.value[i] = p.tag_values[i];
      }
      s.has_request = p.has_tag(4);
      s.request = s.has_request ? static_cast<int>(p.tag_values[4]) : 0;
      s.rist_x = p.rist[0];
      request_run = s.request == 1 ? request_run + 1 : 0;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        seen_.push_back(s);
      }
      if (!answer.load()) {
        continue;
      }
      const int after = done_after.load();
      const bool done = after > 0 && request_run >= after;
      mpos::rsi::SensorReply r;
      r.ipoc = p.ipoc;
      r.correction[0] = rkorr_x.load();
      r.tag_values[0] = s.request == 1 ? (done ? 3.0 : 2.0) : 0.0;
      r.tag_values[1] = done ? 1.0 : 0.0;
      r.tag_values[2] = 0.0;
      const std::size_t len = mpos::rsi::format_sensor_reply(r, layout_, tx.data(), tx.size());
      socket_.send_to(tx.data(), len, from);
    }
  }

  mpos::net::UdpSocket socket_;
  mpos::rsi::ReplyLayout layout_;
  mpos::rsi::TagSet tags_;
  mutable std::mutex mutex_;
  std::vector<Seen> seen_;
  std::atomic<int> unparsed_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Shell {
  int code = -1;
  std::string output;  // stdout and stderr
};

Shell shell(const std::string& command) {
  Shell r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) {
    r.output.append(buf.data(), n);
  }
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The cell simulator as a child process, with its own temporary directory.
class CellSim {
 public:
  CellSim(int port, const std::vector<std::string>& extra) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "cellsim-test-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
    socket_ = dir_ + "/ctl.sock";
    log_ = dir_ + "/cellsim.log";
    csv_ = dir_ + "/cycles.csv";
    std::vector<std::string> args{kBin, "--port", std::to_string(port), "--control", socket_};
    for (const char* a : {"--cycle-ms", "4", "--seed", "3", "--csv"}) {
      args.emplace_back(a);
    }
    args.push_back(csv_);
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      argv.reserve(args.size() + 1);
      for (std::string& a : args) {
        argv.push_back(a.data());
      }
      argv.push_back(nullptr);
      execv(kBin, argv.data());
      _exit(127);
    }
    const bool up = wait_until([this] { return ctl("status").code == 0; }, 5000);
    EXPECT_TRUE(up) << "cellsim did not come up:\n" << log();
  }
  CellSim(const CellSim&) = delete;
  CellSim& operator=(const CellSim&) = delete;
  ~CellSim() {
    stop();
    std::filesystem::remove_all(dir_);
  }

  // SIGTERM and the exit code (−1 if it had to be killed).
  int stop() {
    if (pid_ <= 0) {
      return code_;
    }
    kill(pid_, SIGTERM);
    int status = 0;
    const bool exited = wait_until([&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, 5000);
    if (!exited) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    code_ = exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return code_;
  }

  Shell ctl(const std::string& words) const {
    return shell(std::string(kBin) + " ctl --control " + socket_ + " " + words);
  }

  json status() const {
    const Shell r = ctl("status");
    EXPECT_EQ(r.code, 0) << r.output;
    return json::parse(r.output, nullptr, false);
  }

  const std::string& csv_path() const { return csv_; }

  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::string dir_;
  std::string socket_;
  std::string log_;
  std::string csv_;
  pid_t pid_ = -1;
  int code_ = -1;
};

std::uint64_t counter(const json& j, const char* name) {
  return j["counters"][name].get<std::uint64_t>();
}

TEST(CellSimProcess, AppliesRelativeCorrectionsAndRecordsTheLargestStep) {
  FakeMposd peer;
  peer.rkorr_x = 0.01;
  CellSim sim(peer.port(), {});
  ASSERT_TRUE(wait_until([&] { return counter(sim.status(), "answers") >= 100; }, 5000))
      << sim.log();
  const json j = sim.status();
  const auto answers = static_cast<double>(counter(j, "answers"));
  EXPECT_NEAR(j["correction"]["X"].get<double>(), 0.01 * answers, 1e-9 * answers);
  EXPECT_EQ(j["correction"]["Y"].get<double>(), 0.0);
  EXPECT_EQ(j["correction"]["C"].get<double>(), 0.0);
  EXPECT_NEAR(j["max_step"]["X"].get<double>(), 0.01, 1e-12);
  EXPECT_EQ(j["max_step"]["Y"].get<double>(), 0.0);
  EXPECT_NEAR(j["max_total"]["X"].get<double>(), j["correction"]["X"].get<double>(), 1e-12);
  EXPECT_EQ(j["session"], 1);
  EXPECT_EQ(j["rsi"], "on");
  EXPECT_EQ(j["mode"], "relative");
  EXPECT_EQ(j["holdon"], false);
  EXPECT_EQ(j["program"]["state"], "idle");
  EXPECT_EQ(counter(j, "wrong_ipoc"), 0U);
  EXPECT_EQ(counter(j, "wrong_type"), 0U);
  EXPECT_EQ(counter(j, "malformed"), 0U);
  // The robot follows (after the dead time and lag), and the sensors are in every packet.
  const std::vector<Seen> seen = peer.seen();
  ASSERT_FALSE(seen.empty());
  EXPECT_GT(seen.back().rist_x, 1000.5);
  for (const Seen& s : seen) {
    for (std::size_t i = 0; i < 4; ++i) {
      ASSERT_TRUE(s.has[i]);
      EXPECT_GT(s.value[i], 20.0);
      EXPECT_LT(s.value[i], 150.0);
    }
    EXPECT_TRUE(s.has_request);
    EXPECT_EQ(s.request, 0);
  }
  EXPECT_EQ(peer.unparsed(), 0);
  EXPECT_GT(j["latency_us"]["max"].get<double>(), 0.0);
  EXPECT_GT(j["latency_us"]["last"].get<double>(), 0.0);
  EXPECT_EQ(sim.stop(), 0);
  EXPECT_NE(sim.log().find("exiting after"), std::string::npos) << sim.log();

  // The CSV is complete once the simulator has exited (its temporary file, `.cycles.csv.tmp.*`,
  // renamed): one row per cycle.
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(sim.csv_path()).parent_path())) {
    EXPECT_NE(entry.path().filename().string().rfind(".cycles.csv.tmp.", 0), 0U) << entry.path();
  }
  std::ifstream csv(sim.csv_path());
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("ipoc,t,session,sent,rist_X", 0), 0U) << line;
  EXPECT_NE(line.find(",s1,s2,s3,s4,corr_X"), std::string::npos) << line;
  std::size_t rows = 0;
  std::size_t answered = 0;
  std::uint64_t previous_ipoc = 0;
  while (std::getline(csv, line)) {
    const std::uint64_t ipoc = std::stoull(line.substr(0, line.find(',')));
    if (rows > 0) {
      EXPECT_EQ(ipoc, previous_ipoc + 4);
    }
    previous_ipoc = ipoc;
    ++rows;
    // latency_us is the 6th field from the end.
    std::size_t at = line.size();
    for (int k = 0; k < 6; ++k) {
      at = line.rfind(',', at - 1);
    }
    answered += std::stod(line.substr(at + 1)) > 0.0 ? 1U : 0U;
  }
  EXPECT_GE(rows, static_cast<std::size_t>(answers));
  EXPECT_GE(answered, static_cast<std::size_t>(answers));
}

TEST(CellSimProcess, HoldonDecidesWhatALateAnswerLeaves) {
  {
    // Relative, HOLDON=1: every late packet repeats the last increment.
    FakeMposd peer;
    peer.rkorr_x = 0.01;
    CellSim sim(peer.port(), {"--holdon", "1", "--late-limit", "10"});
    ASSERT_TRUE(wait_until([&] { return counter(sim.status(), "answers") >= 30; }, 5000));
    // From here on the last RKorr taken is 0.01, so each taken answer and each late packet
    // adds exactly that (a late packet before the first answer would repeat 0).
    const json before = sim.status();
    peer.answer = false;
    ASSERT_TRUE(wait_until([&] { return sim.status()["stopped"].get<bool>(); }, 3000));
    const json j = sim.status();
    const auto added = static_cast<double>(counter(j, "answers") - counter(before, "answers") +
                                           counter(j, "late") - counter(before, "late"));
    EXPECT_GE(counter(j, "late") - counter(before, "late"), 10U);
    EXPECT_NEAR(j["correction"]["X"].get<double>() - before["correction"]["X"].get<double>(),
                0.01 * added, 1e-9 * (added + 1.0))
        << j["counters"].dump() << "\n"
        << sim.log();
    EXPECT_NEAR(j["max_step"]["X"].get<double>(), 0.01, 1e-12) << "repeats are not received";
  }
  {
    // Absolute, HOLDON=0: a late packet resets the correction.
    FakeMposd peer;
    peer.rkorr_x = 0.3;
    CellSim sim(peer.port(), {"--mode", "absolute", "--holdon", "0", "--late-limit", "10"});
    ASSERT_TRUE(wait_until([&] { return counter(sim.status(), "answers") >= 30; }, 5000));
    peer.answer = false;
    ASSERT_TRUE(wait_until([&] { return sim.status()["stopped"].get<bool>(); }, 3000));
    const json j = sim.status();
    EXPECT_EQ(j["correction"]["X"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(j["max_total"]["X"].get<double>(), 0.3);
  }
}

TEST(CellSimProcess, AbsoluteModeTakesRkorrAsTheCorrection) {
  FakeMposd peer;
  peer.rkorr_x = 0.25;
  CellSim sim(peer.port(), {"--mode", "absolute"});
  ASSERT_TRUE(wait_until([&] { return counter(sim.status(), "answers") >= 50; }, 5000));
  const json j = sim.status();
  EXPECT_DOUBLE_EQ(j["correction"]["X"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["max_step"]["X"].get<double>(), 0.25);
  EXPECT_EQ(j["holdon"], true);  // auto: HOLDON=1 in absolute mode
}

TEST(CellSimProcess, SensorFaultsChangeTheTagsFromTheirIpoc) {
  FakeMposd peer;
  CellSim sim(peer.port(), {});
  ASSERT_TRUE(wait_until([&] { return peer.count() >= 20; }, 5000));
  const auto fault = [&](const std::string& words, std::size_t sensor) {
    const Shell r = sim.ctl("fault " + words);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output, "ok\n");
    const json j = sim.status();
    const auto since = j["sensors"][sensor]["fault_since_ipoc"].get<std::uint64_t>();
    EXPECT_TRUE(wait_until([&] { return peer.seen().back().ipoc >= since + 100; }, 3000));
    return std::make_pair(since, j);
  };

  const auto [nan_since, j_nan] = fault("s2 nan", 1);
  EXPECT_EQ(j_nan["sensors"][1]["fault"], "nan");
  EXPECT_TRUE(j_nan["sensors"][1]["value"].is_null());
  for (const Seen& s : peer.seen()) {
    EXPECT_EQ(s.has[1], s.ipoc < nan_since) << s.ipoc << " vs " << nan_since;
    EXPECT_TRUE(s.has[0] && s.has[2] && s.has[3]);
  }

  const auto [dead_since, j_dead] = fault("s1 dead", 0);
  EXPECT_EQ(j_dead["sensors"][0]["value"].get<double>(), 0.0);
  const auto [frozen_since, j_frozen] = fault("s3 freeze", 2);
  double frozen_value = NAN;
  for (const Seen& s : peer.seen()) {
    if (s.ipoc >= dead_since) {
      EXPECT_EQ(s.value[0], 0.0);
    }
    if (s.ipoc >= frozen_since) {
      if (std::isnan(frozen_value)) {
        frozen_value = s.value[2];
      }
      EXPECT_EQ(s.value[2], frozen_value);
    }
  }
  const auto [ok_since, j_ok] = fault("s2 ok", 1);
  EXPECT_EQ(j_ok["sensors"][1]["fault"], "ok");
  for (const Seen& s : peer.seen()) {
    if (s.ipoc >= ok_since) {
      EXPECT_TRUE(s.has[1]);
    }
  }
  const Shell bad = sim.ctl("fault s9 nan");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.output.find("unknown sensor 's9'"), std::string::npos) << bad.output;
  EXPECT_NE(sim.log().find("fault: s2 nan from IPOC " + std::to_string(nan_since)),
            std::string::npos)
      << sim.log();
}

TEST(CellSimProcess, LostPacketsLeaveAnIpocGapAndDelayedOnesArriveLate) {
  FakeMposd peer;
  CellSim sim(peer.port(), {});
  ASSERT_TRUE(wait_until([&] { return peer.count() >= 50; }, 5000));
  ASSERT_EQ(sim.ctl("net lose 3").code, 0);
  const std::size_t after_lose = peer.count();
  ASSERT_TRUE(wait_until([&] { return peer.count() >= after_lose + 50; }, 5000));
  std::vector<Seen> seen = peer.seen();
  int gaps = 0;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    const std::uint64_t step = seen[i].ipoc - seen[i - 1].ipoc;
    if (step != 4) {
      EXPECT_EQ(step, 16U) << "at " << seen[i].ipoc;
      ++gaps;
    }
  }
  EXPECT_EQ(gaps, 1);
  json j = sim.status();
  EXPECT_EQ(counter(j, "lost"), 3U);
  EXPECT_GE(counter(j, "late"), 3U);
  EXPECT_GE(counter(j, "missing"), 3U);
  EXPECT_GE(j["delay"].get<int>(), 3);
  EXPECT_GE(peer.seen().back().delay, 3);  // <Delay D> counts them for mposd to see

  const std::uint64_t late_before = counter(j, "late");
  // Counted before the request: on a slow machine (a sanitizer build) the delayed packets may
  // already have come by the time the reply does.
  const std::size_t after_delay = peer.count();
  ASSERT_EQ(sim.ctl("net delay 30 2").code, 0);
  ASSERT_TRUE(wait_until([&] { return peer.count() >= after_delay + 30; }, 5000));
  seen = peer.seen();
  int out_of_order = 0;
  for (std::size_t i = after_delay; i < seen.size(); ++i) {
    out_of_order += seen[i].ipoc < seen[i - 1].ipoc ? 1 : 0;
  }
  EXPECT_GE(out_of_order, 1);
  j = sim.status();
  EXPECT_EQ(counter(j, "delayed"), 2U);
  EXPECT_GE(counter(j, "late"), late_before + 2);
  EXPECT_GE(counter(j, "late_arrived"), 2U);
}

TEST(CellSimProcess, UnansweredPacketsCountLateAndStopRsiAtTheLimit) {
  FakeMposd peer;
  CellSim sim(peer.port(), {"--late-limit", "25"});
  ASSERT_TRUE(wait_until([&] { return counter(sim.status(), "answers") >= 20; }, 5000));
  peer.answer = false;
  ASSERT_TRUE(wait_until([&] { return sim.status()["stopped"].get<bool>(); }, 3000)) << sim.log();
  json j = sim.status();
  EXPECT_EQ(j["why"], "too many late answers");
  EXPECT_EQ(j["rsi"], "stopped");
  EXPECT_EQ(counter(j, "consecutive_late"), 25U);
  EXPECT_GE(counter(j, "late"), 25U);
  EXPECT_GE(j["delay"].get<int>(), 25);  // Delay.D: all late packets of the session
  std::this_thread::sleep_for(milliseconds(50));
  const std::size_t n = peer.count();
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(peer.count(), n) << "no packets after the stop";
  EXPECT_NE(sim.log().find("stopped: too many late answers"), std::string::npos) << sim.log();

  // `home` switches RSI on again: a new session.
  peer.answer = true;
  ASSERT_EQ(sim.ctl("home").code, 0);
  ASSERT_TRUE(wait_until([&] { return peer.count() > n + 20; }, 3000));
  j = sim.status();
  EXPECT_EQ(j["session"], 2);
  EXPECT_FALSE(j["stopped"].get<bool>());
  EXPECT_EQ(j["rsi"], "on");
  EXPECT_LT(j["delay"].get<int>(), 5);
}

TEST(CellSimProcess, ProgramPositionFinishesWhenMposdSetsDone) {
  FakeMposd peer;
  peer.done_after = 50;
  CellSim sim(peer.port(), {"--part", "0.5,-0.3,0.2,0,0,0"});
  ASSERT_TRUE(wait_until([&] { return peer.count() >= 20; }, 5000));
  const Shell started = sim.ctl("program position 10");
  ASSERT_EQ(started.code, 0) << started.output;
  EXPECT_EQ(started.output, "ok\n");
  const Shell waited = sim.ctl("wait 20");
  ASSERT_EQ(waited.code, 0) << waited.output;
  const json j = json::parse(waited.output);
  const json& p = j["program"];
  EXPECT_EQ(p["state"], "done");
  EXPECT_EQ(p["reason"], "done flag");
  const auto cycles = p["cycles"].get<std::uint64_t>();
  EXPECT_GE(cycles, 50U);
  EXPECT_LE(cycles, 60U);  // a late answer under load postpones it a little
  const auto first = p["started_ipoc"].get<std::uint64_t>();
  const auto last = p["finished_ipoc"].get<std::uint64_t>();
  EXPECT_EQ(last - first, (cycles - 1) * 4);
  EXPECT_GT(p["seconds"].get<double>(), 0.15);
  EXPECT_LT(p["seconds"].get<double>(), 2.0);
  // The fake mposd never corrects, so the error is the part offset, within the repeatability.
  EXPECT_NEAR(p["true_error"]["X"].get<double>(), -0.5, 0.16);
  EXPECT_EQ(j["session"], 2);

  ASSERT_TRUE(wait_until([&] { return peer.seen().back().ipoc > last + 100; }, 3000));
  const std::vector<Seen> seen = peer.seen();
  std::size_t first_request = 0;
  std::size_t requests = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i].request == 1) {
      if (requests++ == 0) {
        first_request = i;
      }
    }
  }
  ASSERT_GT(first_request, 0U);
  EXPECT_EQ(seen[first_request].ipoc, first);
  EXPECT_EQ(seen[first_request].ipoc - seen[first_request - 1].ipoc, 16U * 4U)
      << "RSI off for the 15 pause cycles";
  EXPECT_EQ(requests, cycles);
  EXPECT_EQ(seen.back().request, 0) << "handed back";
  EXPECT_NE(sim.log().find("program finished: done"), std::string::npos) << sim.log();

  // Without done the program times out.
  peer.done_after = -1;
  ASSERT_EQ(sim.ctl("program position 0.3").code, 0);
  const Shell timed_out = sim.ctl("wait 5");
  ASSERT_EQ(timed_out.code, 0) << timed_out.output;
  const json t = json::parse(timed_out.output);
  EXPECT_EQ(t["program"]["state"], "timeout");
  EXPECT_NEAR(t["program"]["seconds"].get<double>(), 0.3, 0.01);
  EXPECT_EQ(t["session"], 3);
}

TEST(CellSimProcess, UdpSensorsStreamMpsgDatagrams) {
  FakeMposd peer;
  mpos::net::UdpSocket sensors(mpos::net::make_endpoint("127.0.0.1", 0));
  const std::string sensors_at =
      "127.0.0.1:" + std::to_string(ntohs(sensors.local().addr.sin_port));
  CellSim sim(peer.port(), {"--sensors", "udp", "--udp-target", sensors_at, "--sensor-hz", "250"});
  std::array<char, 1024> buf{};
  std::uint64_t previous = 0;
  for (int i = 0; i < 50; ++i) {
    std::size_t n = 0;
    mpos::net::Endpoint from;
    ASSERT_EQ(sensors.receive(buf.data(), buf.size(), n, from, 1'000'000'000),
              mpos::net::RecvStatus::kData);
    mpos::udp::SignalDatagram d;
    ASSERT_EQ(mpos::udp::decode(buf.data(), n, d), mpos::udp::DecodeResult::kOk);
    ASSERT_EQ(d.count, 4);
    if (i > 0) {
      EXPECT_EQ(d.sequence, previous + 1);
    }
    previous = d.sequence;
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_GT(d.values[k], 20.0);
      EXPECT_LT(d.values[k], 150.0);
    }
  }
  ASSERT_EQ(sim.ctl("fault s3 nan").code, 0);
  // Datagrams queued while the request was on its way are still healthy; from the first NaN on,
  // every one has it.
  const auto next = [&](mpos::udp::SignalDatagram& d) {
    std::size_t n = 0;
    mpos::net::Endpoint from;
    return sensors.receive(buf.data(), buf.size(), n, from, 1'000'000'000) ==
               mpos::net::RecvStatus::kData &&
           mpos::udp::decode(buf.data(), n, d) == mpos::udp::DecodeResult::kOk;
  };
  mpos::udp::SignalDatagram d;
  int before_nan = 0;
  while (next(d) && !std::isnan(d.values[2]) && before_nan < 500) {
    ++before_nan;
  }
  ASSERT_TRUE(std::isnan(d.values[2])) << "no NaN after " << before_nan << " datagrams";
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(next(d));
    EXPECT_TRUE(std::isnan(d.values[2]));
    EXPECT_FALSE(std::isnan(d.values[1]));
  }
  const Seen last = peer.seen().back();
  EXPECT_FALSE(last.has[0] || last.has[1] || last.has[2] || last.has[3]) << "no sensor tags";
  EXPECT_TRUE(last.has_request);
  EXPECT_GT(counter(sim.status(), "udp_datagrams"), 60U);
}

TEST(CellSimProcess, RefusesBadOptionsAndUnreachableSockets) {
  const std::string bin = kBin;
  Shell r = shell(bin + " --cycle-ms 5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--cycle-ms"), std::string::npos) << r.output;
  r = shell(bin + " --sensor-tags AK.A1,AK.A2");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("--sensor-tags lists 2 tags for 4 sensors"), std::string::npos)
      << r.output;
  r = shell(bin + " --sensor-tags AK.A1,AK.A2,AK.A3,9x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("9x"), std::string::npos) << r.output;
  r = shell(bin + " --sensors udp --udp-target localhost");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("ADDRESS:PORT"), std::string::npos) << r.output;
  r = shell(bin + " --part 1,2,3");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("6 comma-separated numbers"), std::string::npos) << r.output;
  r = shell(bin + " ctl --control /nonexistent/cellsim.sock status");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("cannot reach"), std::string::npos) << r.output;
}

// No CAN on this machine: what can be checked is that a missing interface or a bad id stops the
// start with a message naming the option, and that `can` requests need --sensors can.
TEST(CellSimProcess, CanSensorsRefuseAMissingInterfaceAndBadIds) {
  const std::string bin = kBin;
  Shell r = shell(bin + " --sensors can --can-interface nosuch0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("--can-interface nosuch0: no such interface"), std::string::npos)
      << r.output;
  r = shell(bin + " --sensors can --can-base-id 0x800");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("'0x800' is not a standard CAN id"), std::string::npos) << r.output;
  r = shell(bin + " --sensors can --can-base-id 0x7FE");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("beyond the standard CAN ids"), std::string::npos) << r.output;

  FakeMposd peer;
  CellSim sim(peer.port(), {});
  r = sim.ctl("can error 3");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("the sensors go via rsi, not CAN"), std::string::npos) << r.output;
}

}  // namespace
