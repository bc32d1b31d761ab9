#include "cell_loop.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "mpos/hal/clock.hpp"
#include "mpos/rsi/sensor_reply_parser.hpp"
#include "mpos/udp/signal_datagram.hpp"
#include "stamped_receive.hpp"

namespace mpos::cellsim {

namespace {

// Packets remembered for matching answers: 8 s at 4 ms, more than the longest `net delay`.
constexpr std::size_t kRingSize = 2048;
// A cycle this far behind its schedule is given up, and the schedule restarts from now.
constexpr std::int64_t kResyncCycles = 50;
constexpr std::size_t kMaxRobBytes = 8192;
// Limit violations logged one by one; the rest are counted in the status.
constexpr std::uint64_t kLoggedViolations = 10;

void sleep_until(std::int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1'000'000'000),
                    static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::vector<std::string> output_tags(const CellSimConfig& c) {
  std::vector<std::string> tags;
  for (const std::string* t : {&c.status_tag, &c.done_tag, &c.fault_tag}) {
    if (!t->empty()) {
      tags.push_back(*t);
    }
  }
  return tags;
}

int index_of(const std::vector<std::string>& tags, const std::string& tag) {
  if (tag.empty()) {
    return -1;
  }
  const auto it = std::find(tags.begin(), tags.end(), tag);
  return it == tags.end() ? -1 : static_cast<int>(it - tags.begin());
}

const CellSimConfig& checked(const CellSimConfig& c) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (c.cycle_ms != 4 && c.cycle_ms != 12) {
    bad("the cycle must be 4 or 12 ms");
  }
  if (c.late_limit < 0) {
    bad("the late limit must be >= 0 (0: never stop)");
  }
  if (c.pause_cycles < 1) {
    bad("the home pause must be at least 1 cycle");
  }
  const std::size_t n = c.cell.geometry.sensors.size();
  if (n == 0 || n > kMaxCellSensors) {
    bad("the cell needs 1.." + std::to_string(kMaxCellSensors) + " sensors");
  }
  if (c.sensors == SensorTransport::kRsi && c.sensor_tags.size() != n) {
    bad("--sensor-tags lists " + std::to_string(c.sensor_tags.size()) + " tags for " +
        std::to_string(n) + " sensors (one each, in order)");
  }
  if (c.sensors == SensorTransport::kUdp && !(c.sensor_hz > 0.0 && c.sensor_hz <= 10000.0)) {
    bad("--sensor-hz must be within (0, 10000]");
  }
  return c;
}

std::string pose_text(const PoseVector& p) {
  std::array<char, 160> buf{};
  std::snprintf(buf.data(), buf.size(), "(%.4f, %.4f, %.4f, %.4f, %.4f, %.4f)", p[0], p[1], p[2],
                p[3], p[4], p[5]);
  return buf.data();
}

double max_translation(const PoseVector& p) { return p.head<3>().cwiseAbs().maxCoeff(); }

}  // namespace

std::string_view to_string(ProgramState state) noexcept {
  switch (state) {
    case ProgramState::kIdle:
      return "idle";
    case ProgramState::kHoming:
      return "homing";
    case ProgramState::kPositioning:
      return "positioning";
    case ProgramState::kDone:
      return "done";
    case ProgramState::kFault:
      return "fault";
    case ProgramState::kTimeout:
      return "timeout";
  }
  return "unknown";
}

struct CellLoop::Packet {
  PoseVector rkorr = PoseVector::Zero();                            // of the answer taken
  Flags flags;                                                      // of the answer taken
  std::uint64_t cycle = std::numeric_limits<std::uint64_t>::max();  // none
  std::uint64_t ipoc = 0;
  std::int64_t sent_rt_ns = 0;
  std::int64_t due_rt_ns = 0;  // the next packet's due time
  std::int64_t arrival_rt_ns = 0;
  std::int64_t latency_ns = -1;
  int request = 0;
  bool expected = false;   // RSI was on: the controller waits for its answer
  bool on_wire = false;    // it went out (a lost one never does, a delayed one later)
  bool abandoned = false;  // RSI went off before its deadline: never judged
  bool decided = false;    // its deadline has been judged
  bool answered = false;   // an answer with its IPOC came, taken or not
  bool taken = false;      // that answer was on time with the right Type
};

CellLoop::CellLoop(const CellSimConfig& config)
    : config_(checked(config)),
      cell_(config.cell),
      cycle_ns_(static_cast<std::int64_t>(config.cycle_ms) * 1'000'000),
      dt_(static_cast<double>(config.cycle_ms) / 1000.0),
      layout_(config.sensor_type, rsi::TagSet(std::span<const std::string>(output_tags(config)))),
      writer_(config.sensors == SensorTransport::kRsi
                  ? std::span<const std::string>(config.sensor_tags)
                  : std::span<const std::string>(),
              config.request_tag),
      stray_socket_(net::make_endpoint("0.0.0.0", 0)),
      foreign_socket_(net::make_endpoint("127.0.0.2", 0)),
      net_(config.net_seed, static_cast<std::int64_t>(config.cycle_ms) * 1'000'000),
      monitor_(config.limits, static_cast<double>(config.cycle_ms) / 1000.0),
      ring_(kRingSize),
      rx_(65536),
      readings_(config.cell.geometry.sensors.size(), std::numeric_limits<double>::quiet_NaN()),
      socket_(net::make_endpoint("0.0.0.0", config.local_port)),
      status_index_(index_of(output_tags(config), config.status_tag)),
      done_index_(index_of(output_tags(config), config.done_tag)),
      fault_index_(index_of(output_tags(config), config.fault_tag)) {
  for (const sim::DistanceSensor& s : config_.cell.geometry.sensors) {
    sensor_names_.push_back(s.name);
  }
  enable_receive_stamps(socket_.fd());
  if (config_.sensors == SensorTransport::kUdp) {
    sensor_socket_ = std::make_unique<net::UdpSocket>(net::make_endpoint("0.0.0.0", 0));
  }
  cell_.set_part_offset(config_.initial_part);
  pausing_ = true;  // the first cycle switches RSI on
  pause_left_ = 0;
  commands_in_.reserve(64);
  queued_.reserve(64);
  rows_out_.reserve(1024);
  program_.state = ProgramState::kIdle;
}

CellLoop::~CellLoop() { stop(); }

void CellLoop::start() {
  thread_ = std::thread([this] { run(); });
}

void CellLoop::stop() {
  stop_.store(true);
  if (thread_.joinable()) {
    thread_.join();
  }
}

std::uint64_t CellLoop::submit(Command command) {
  const std::lock_guard<std::mutex> lock(command_mutex_);
  command.seq = submitted_.load() + 1;
  queued_.push_back(command);
  submitted_.store(command.seq);
  return command.seq;
}

Snapshot CellLoop::snapshot() const {
  const std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return shared_snapshot_;
}

void CellLoop::take_output(std::vector<std::string>& events, std::vector<CsvRow>& rows) {
  const std::lock_guard<std::mutex> lock(output_mutex_);
  events.insert(events.end(), std::make_move_iterator(shared_events_.begin()),
                std::make_move_iterator(shared_events_.end()));
  shared_events_.clear();
  rows.insert(rows.end(), shared_rows_.begin(), shared_rows_.end());
  shared_rows_.clear();
}

void CellLoop::event(std::string line) { events_out_.push_back(std::move(line)); }

void CellLoop::run() {
  try {
    std::int64_t next_cycle = monotonic_ns() + cycle_ns_;
    start_ns_ = next_cycle;
    const bool udp = config_.sensors == SensorTransport::kUdp;
    if (config_.rt_priority > 0) {
      sched_param param{};
      param.sched_priority = config_.rt_priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      event(err == 0 ? "cycle thread: SCHED_FIFO priority " + std::to_string(config_.rt_priority)
                     : "cycle thread: cannot get SCHED_FIFO (" + std::string(std::strerror(err)) +
                           "); running with normal scheduling");
    }
    const auto sensor_period =
        static_cast<std::int64_t>(std::llround(1e9 / std::max(config_.sensor_hz, 1e-3)));
    std::int64_t next_sensor = udp ? next_cycle : std::numeric_limits<std::int64_t>::max();
    {
      std::array<char, 256> line{};
      std::snprintf(line.data(), line.size(),
                    "started: %d ms cycle, %s mode, HOLDON=%d, late limit %d, sensors via %s, "
                    "from %s to %s",
                    config_.cycle_ms, config_.relative ? "relative" : "absolute",
                    config_.holdon ? 1 : 0, config_.late_limit, udp ? "udp" : "rsi",
                    socket_.local().to_string().c_str(), config_.mposd.to_string().c_str());
      event(line.data());
    }
    while (!stop_.load(std::memory_order_relaxed)) {
      std::int64_t wake = std::min({next_cycle, next_sensor, net_.next_flood_ns()});
      if (!delayed_.empty()) {
        wake = std::min(wake, delayed_.front().due_ns);
      }
      sleep_until(wake);
      const std::int64_t now = monotonic_ns();
      send_delayed(now);
      FloodKind flood = FloodKind::kGarbage;
      while (net_.take_flood(now, flood)) {
        send_flood(flood);
      }
      if (now >= next_cycle) {
        if (now - next_cycle >= cycle_ns_) {
          ++counters_.overruns;
        }
        cycle(next_cycle);
        next_cycle += cycle_ns_;
        const std::int64_t behind = monotonic_ns() - next_cycle;
        if (behind > kResyncCycles * cycle_ns_) {
          event("overrun: the cycle thread fell " + std::to_string(behind / 1'000'000) +
                " ms behind; the schedule restarts from now");
          next_cycle = monotonic_ns() + cycle_ns_;
        }
      }
      if (udp && now >= next_sensor) {
        send_sensor_datagram();
        next_sensor += sensor_period;
        if (next_sensor <= now) {
          next_sensor = now + sensor_period;  // behind: skip rather than burst
        }
      }
    }
    if (has_pending_row_ && config_.csv) {
      rows_out_.push_back(pending_row_);
      has_pending_row_ = false;
    }
    publish(true);  // the last hand-over may wait: nothing is lost at exit
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpos-cellsim: cycle thread failed: %s\n", e.what());
    failed_.store(true);
  }
}

void CellLoop::cycle(std::int64_t scheduled) {
  ipoc_ = config_.first_ipoc + cycle_count_ * static_cast<std::uint64_t>(config_.cycle_ms);
  cycle_ns_now_ = scheduled;
  drain_answers();
  if (cycle_count_ > 0) {
    Packet& previous = ring_[(cycle_count_ - 1) % kRingSize];
    if (previous.cycle == cycle_count_ - 1) {
      if (previous.expected && !previous.decided && !previous.abandoned) {
        judge(previous);
      }
      if (has_pending_row_) {
        pending_row_.latency_ns = previous.latency_ns;
        pending_row_.late = previous.expected && !previous.taken;
        if (previous.taken) {
          pending_row_.flags = previous.flags;
        }
      }
    }
    if (has_pending_row_ && config_.csv) {
      rows_out_.push_back(pending_row_);
    }
    has_pending_row_ = false;
  }
  apply_commands();
  if (pausing_) {
    if (pause_left_ == 0) {
      start_session(scheduled);
    } else {
      --pause_left_;
    }
  }
  cell_.step(held_, dt_);
  if (config_.sensors == SensorTransport::kRsi) {
    const Eigen::VectorXd s = cell_.sensor_readings();
    for (std::size_t i = 0; i < readings_.size(); ++i) {
      readings_[i] = s[static_cast<Eigen::Index>(i)];
    }
  }
  if (program_.state == ProgramState::kPositioning &&
      static_cast<double>(scheduled - program_start_ns_) >= program_.timeout_s * 1e9) {
    finish_program(ProgramState::kTimeout, "timeout",
                   ipoc_ - static_cast<std::uint64_t>(config_.cycle_ms), cycle_count_ - 1,
                   static_cast<double>(scheduled - program_start_ns_) / 1e9);
  }
  send_packet(scheduled);
  ++cycle_count_;
  publish();
}

CellLoop::Packet* CellLoop::find_packet(std::uint64_t ipoc) {
  const auto step = static_cast<std::uint64_t>(config_.cycle_ms);
  if (ipoc < config_.first_ipoc || (ipoc - config_.first_ipoc) % step != 0) {
    return nullptr;
  }
  const std::uint64_t cycle = (ipoc - config_.first_ipoc) / step;
  Packet& p = ring_[cycle % kRingSize];
  return p.cycle == cycle ? &p : nullptr;
}

void CellLoop::drain_answers() {
  while (true) {
    std::size_t size = 0;
    std::int64_t arrival = 0;
    const StampedStatus st = receive_stamped(socket_.fd(), rx_.data(), rx_.size(), size, arrival);
    if (st == StampedStatus::kNothing || st == StampedStatus::kError) {
      return;
    }
    if (st == StampedStatus::kTruncated) {
      ++counters_.malformed;
      continue;
    }
    rsi::ParsedSensorReply reply;
    if (rsi::parse_sensor_reply(std::string_view(rx_.data(), size), layout_, reply) !=
        rsi::ParseResult::ok) {
      ++counters_.malformed;
      continue;
    }
    Packet* p = find_packet(reply.ipoc);
    if (p == nullptr || !p->expected || !p->on_wire) {
      ++counters_.wrong_ipoc;
      continue;
    }
    if (p->abandoned) {
      continue;  // RSI went off before its deadline: nobody is waiting for it any more
    }
    if (p->answered) {
      ++counters_.duplicate;
      continue;
    }
    p->answered = true;
    p->latency_ns = arrival - p->sent_rt_ns;
    if (reply.type.view() != config_.sensor_type) {
      ++counters_.wrong_type;  // a KRC drops it: the packet will count late
      continue;
    }
    if (p->decided || arrival > p->due_rt_ns) {
      ++counters_.late_arrived;
      if (p->decided && counters_.missing > 0) {
        --counters_.missing;  // counted missing at its deadline; it did come after all
      }
      continue;
    }
    p->taken = true;
    p->arrival_rt_ns = arrival;
    for (Eigen::Index d = 0; d < 6; ++d) {
      p->rkorr[d] = reply.has_correction ? reply.correction[static_cast<std::size_t>(d)] : 0.0;
    }
    Flags f = flags_;
    f.received = true;
    const auto read = [&reply](int index, double& into) {
      if (index >= 0 && reply.has_tag(static_cast<std::size_t>(index))) {
        into = reply.tag_values[static_cast<std::size_t>(index)];
      }
    };
    read(status_index_, f.status);
    read(done_index_, f.done);
    read(fault_index_, f.fault);
    p->flags = f;
  }
}

void CellLoop::judge(Packet& p) {
  p.decided = true;
  if (p.taken) {
    ++counters_.answers;
    counters_.consecutive_late = 0;
    const PoseVector next = config_.relative ? PoseVector(held_ + p.rkorr) : p.rkorr;
    max_step_ = max_step_.cwiseMax((next - held_).cwiseAbs());
    const std::uint64_t violations = monitor_.report().total();
    monitor_.taken(held_, next, p.ipoc, cycle_ns_now_);
    if (monitor_.report().total() > violations && violations < kLoggedViolations) {
      event("limit violated: the answer to IPOC " + std::to_string(p.ipoc) + " moved the " +
            "correction from " + pose_text(held_) + " to " + pose_text(next));
    }
    held_ = next;
    max_total_ = max_total_.cwiseMax(held_.cwiseAbs());
    last_rkorr_ = p.rkorr;
    flags_ = p.flags;
    last_latency_ns_ = p.latency_ns;
    max_latency_ns_ = std::max(max_latency_ns_, p.latency_ns);
    if (program_.state == ProgramState::kPositioning && p.request == 1) {
      const double seconds = static_cast<double>(p.arrival_rt_ns - program_start_rt_ns_) / 1e9;
      if (flags_.fault != 0.0) {
        finish_program(ProgramState::kFault, "fault flag", p.ipoc, p.cycle, seconds);
      } else if (flags_.done != 0.0) {
        finish_program(ProgramState::kDone, "done flag", p.ipoc, p.cycle, seconds);
      }
    }
    return;
  }
  ++counters_.late;
  ++counters_.consecutive_late;
  ++session_late_;
  if (!p.answered) {
    ++counters_.missing;
  }
  // What the RKorr channel holds without a fresh value (HOLDON, docs/rsi-protocol.md §4).
  if (config_.relative) {
    if (config_.holdon) {
      held_ += last_rkorr_;
      max_total_ = max_total_.cwiseMax(held_.cwiseAbs());
    }
  } else if (!config_.holdon) {
    held_.setZero();
  }
  if (config_.late_limit > 0 &&
      counters_.consecutive_late >= static_cast<std::uint64_t>(config_.late_limit)) {
    stop_rsi("too many late answers");
  }
}

void CellLoop::apply_commands() {
  {
    const std::unique_lock<std::mutex> lock(command_mutex_, std::try_to_lock);
    if (lock.owns_lock()) {
      commands_in_.swap(queued_);
    }
  }
  for (const Command& c : commands_in_) {
    apply(c);
    applied_seq_ = c.seq;
  }
  commands_in_.clear();
}

void CellLoop::apply(const Command& c) {
  switch (c.kind) {
    case CommandKind::kPart:
      cell_.set_part_offset(c.part);
      event("part: offset " + pose_text(c.part) + ", tool target " +
            pose_text(cell_.target_pose()) + " at IPOC " + std::to_string(ipoc_));
      break;
    case CommandKind::kFault:
      cell_.set_sensor_fault(c.sensor, c.fault);
      fault_since_[c.sensor] = ipoc_;
      event("fault: " + sensor_names_[c.sensor] + " " + std::string(sim::to_string(c.fault)) +
            " from IPOC " + std::to_string(ipoc_));
      break;
    case CommandKind::kNetLose:
    case CommandKind::kNetDelay:
    case CommandKind::kNetDuplicate:
    case CommandKind::kNetReorder:
    case CommandKind::kNetStray:
    case CommandKind::kNetFlood:
      event(net_.apply(c, monotonic_ns()) + " (IPOC " + std::to_string(ipoc_) + ")");
      break;
    case CommandKind::kHome:
      begin_home(false, 0.0);
      break;
    case CommandKind::kTeach:
      cell_.teach();
      event("teach: the tool's pose relative to the part is the reference now (target " +
            pose_text(cell_.target_pose()) + ")");
      break;
    case CommandKind::kProgramPosition:
      begin_home(true, c.timeout_s);
      break;
    case CommandKind::kStatus:
    case CommandKind::kWait:
    case CommandKind::kQuit:
      break;
  }
}

void CellLoop::abandon_pending() {
  for (Packet& p : ring_) {
    if (p.expected && !p.decided) {
      p.abandoned = true;
    }
  }
}

void CellLoop::begin_home(bool program, double timeout_s) {
  abandon_pending();  // RSI off: packets in flight are no longer waited for
  sending_ = false;
  pausing_ = true;
  pause_left_ = config_.pause_cycles;
  request_ = 0;
  if (!program &&
      (program_.state == ProgramState::kHoming || program_.state == ProgramState::kPositioning)) {
    program_.state = ProgramState::kIdle;
    program_.reason = "aborted by home";
    event("program: aborted by home");
  }
  if (program) {
    program_ = ProgramInfo{};
    program_.state = ProgramState::kHoming;
    program_.timeout_s = timeout_s;
  }
  cell_.home();
  held_.setZero();
  last_rkorr_.setZero();
  event(std::string(program ? "program position: " : "") + "home: RSI off at IPOC " +
        std::to_string(ipoc_) + " for " + std::to_string(config_.pause_cycles) +
        " cycles, robot program moves to the nominal pose");
}

void CellLoop::start_session(std::int64_t scheduled) {
  ++session_;
  session_late_ = 0;
  counters_.consecutive_late = 0;
  stopped_ = false;
  why_ = "";
  sending_ = true;
  pausing_ = false;
  std::string line =
      "session " + std::to_string(session_) + ": RSI on at IPOC " + std::to_string(ipoc_);
  if (program_.state == ProgramState::kHoming) {
    program_.state = ProgramState::kPositioning;
    program_.started_ipoc = ipoc_;
    program_start_cycle_ = cycle_count_;
    program_start_ns_ = scheduled;
    request_ = 1;
    std::array<char, 64> timeout{};
    std::snprintf(timeout.data(), timeout.size(), "%g", program_.timeout_s);
    line += ", request = 1 (positioning, timeout " + std::string(timeout.data()) + " s)";
  }
  event(std::move(line));
}

void CellLoop::stop_rsi(const char* why) {
  sending_ = false;
  stopped_ = true;
  why_ = why;
  abandon_pending();
  event("stopped: " + std::string(why) + " (" + std::to_string(counters_.consecutive_late) +
        " in a row at IPOC " + std::to_string(ipoc_) +
        "; a KRC4 reports KSS29002 RSITimeout); `home` starts a new session");
  if (program_.state == ProgramState::kPositioning) {
    finish_program(ProgramState::kFault, "rsi stopped: too many late answers", ipoc_, cycle_count_,
                   static_cast<double>(realtime_ns() - program_start_rt_ns_) / 1e9);
  }
  request_ = 0;
}

void CellLoop::finish_program(ProgramState state, const char* reason, std::uint64_t ipoc,
                              std::uint64_t cycle, double seconds) {
  program_.state = state;
  program_.reason = reason;
  program_.finished_ipoc = ipoc;
  program_.cycles = cycle >= program_start_cycle_ ? cycle - program_start_cycle_ + 1 : 0;
  program_.seconds = seconds;
  program_.true_error = cell_.true_error();
  program_.finished = true;
  request_ = 0;
  const PoseVector& e = program_.true_error;
  std::array<char, 320> line{};
  std::snprintf(line.data(), line.size(),
                "program finished: %s (%s) after %llu cycles, %.3f s (IPOC %llu..%llu); true "
                "error X %.4f Y %.4f Z %.4f mm, A %.4f B %.4f C %.4f deg, max |XYZ| %.4f mm",
                std::string(to_string(state)).c_str(), reason,
                static_cast<unsigned long long>(program_.cycles), seconds,
                static_cast<unsigned long long>(program_.started_ipoc),
                static_cast<unsigned long long>(ipoc), e[0], e[1], e[2], e[3], e[4], e[5],
                max_translation(e));
  event(line.data());
}

void CellLoop::send_packet(std::int64_t scheduled) {
  Packet& p = ring_[cycle_count_ % kRingSize];
  p = Packet{};
  p.cycle = cycle_count_;
  p.ipoc = ipoc_;

  CsvRow& row = pending_row_;
  row = CsvRow{};
  row.ipoc = ipoc_;
  row.t = static_cast<double>(scheduled - start_ns_) / 1e9;
  row.session = session_;
  row.reported = cell_.reported_pose();
  row.tool = cell_.tool_pose();
  row.true_error = cell_.true_error();
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    row.sensors[i] = readings_[i];
  }
  row.correction = held_;
  row.request = request_;
  has_pending_row_ = true;

  if (!sending_) {
    return;
  }
  p.expected = true;
  p.request = request_;
  RobValues v;
  v.ipoc = ipoc_;
  v.rist = cell_.reported_pose();
  v.rsol = cell_.plant().program_pose();
  v.delay = session_late_;
  if (config_.sensors == SensorTransport::kRsi) {
    v.sensors = std::span<const double>(readings_);
  }
  v.request = request_;
  v.nan_as_text = config_.nan_as_text;
  std::array<char, kMaxRobBytes> buf{};
  const std::size_t n = writer_.format(v, buf.data(), buf.size());
  const std::int64_t mono = monotonic_ns();
  const std::int64_t rt = realtime_ns();
  p.due_rt_ns = rt + (scheduled + cycle_ns_ - mono);
  row.sent = true;
  const PacketFate fate = net_.next_packet();
  if (n > 0 && fate.lost) {
    ++counters_.lost;
    row.sent = false;
  } else if (n > 0 && fate.delay_ns > 0) {
    ++counters_.delayed;
    for (int copy = 0; copy < fate.copies; ++copy) {
      Delayed d{scheduled + fate.delay_ns, cycle_count_, std::string(buf.data(), n)};
      const auto at = std::upper_bound(
          delayed_.begin(), delayed_.end(), d.due_ns,
          [](std::int64_t due, const Delayed& other) { return due < other.due_ns; });
      delayed_.insert(at, std::move(d));
    }
    counters_.duplicated += fate.copies > 1 ? 1 : 0;
  } else if (n > 0 && socket_.send_to(buf.data(), n, config_.mposd)) {
    // Stamped before the call: on loopback the answer can arrive before send_to returns.
    p.sent_rt_ns = rt;
    p.on_wire = true;
    ++counters_.packets;
    if (fate.copies > 1 && socket_.send_to(buf.data(), n, config_.mposd)) {
      ++counters_.duplicated;
    }
  } else {
    ++counters_.send_errors;
    row.sent = false;
  }
  Stray stray;
  if (n > 0 && net_.take_stray(stray)) {
    send_stray(v, stray);  // right behind the packet it copies
  }
  if (program_.state == ProgramState::kPositioning && cycle_count_ == program_start_cycle_) {
    program_start_rt_ns_ = p.on_wire ? p.sent_rt_ns : rt;
  }
}

void CellLoop::send_delayed(std::int64_t now) {
  while (!delayed_.empty() && delayed_.front().due_ns <= now) {
    const Delayed& d = delayed_.front();
    Packet& p = ring_[d.cycle % kRingSize];
    const std::int64_t sent = realtime_ns();  // before the call, as in send_packet
    if (socket_.send_to(d.bytes.data(), d.bytes.size(), config_.mposd)) {
      ++counters_.packets;
      if (p.cycle == d.cycle) {
        p.on_wire = true;
        p.sent_rt_ns = sent;
      }
    } else {
      ++counters_.send_errors;
    }
    delayed_.pop_front();
  }
}

void CellLoop::send_stray(const RobValues& v, const Stray& stray) {
  RobValues copy = v;
  const auto offset =
      static_cast<std::uint64_t>(stray.ipoc_offset < 0 ? -stray.ipoc_offset : stray.ipoc_offset);
  copy.ipoc = stray.ipoc_offset < 0 ? (v.ipoc > offset ? v.ipoc - offset : 1) : v.ipoc + offset;
  std::array<char, kMaxRobBytes> buf{};
  const std::size_t n = writer_.format(copy, buf.data(), buf.size());
  net::UdpSocket& from = stray.same_port ? socket_ : stray_socket_;
  if (n > 0 && from.send_to(buf.data(), n, config_.mposd)) {
    ++counters_.strays;
  } else {
    ++counters_.send_errors;
  }
}

void CellLoop::send_flood(FloodKind kind) {
  std::array<char, kMaxRobBytes> buf{};
  std::size_t n = 0;
  if (kind == FloodKind::kGarbage) {
    static constexpr std::string_view kGarbage = "<Rob><IPOC>12</Rob> not RSI\n";
    n = kGarbage.copy(buf.data(), buf.size());
  } else {
    // A well-formed <Rob> that repeats one old IPOC: it can open no session.
    RobValues v;
    v.ipoc = config_.first_ipoc;
    v.rist = cell_.reported_pose();
    v.rsol = cell_.plant().program_pose();
    n = writer_.format(v, buf.data(), buf.size());
  }
  net::UdpSocket& from = kind == FloodKind::kForeign ? foreign_socket_ : stray_socket_;
  if (n > 0 && from.send_to(buf.data(), n, config_.mposd)) {
    ++counters_.flood;
  } else {
    ++counters_.send_errors;
  }
}

void CellLoop::send_sensor_datagram() {
  const Eigen::VectorXd s = cell_.sensor_readings();
  udp::SignalDatagram d;
  d.sequence = udp_sequence_++;
  d.timestamp_ns = monotonic_ns();
  d.count = static_cast<std::uint16_t>(readings_.size());
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    readings_[i] = s[static_cast<Eigen::Index>(i)];
    d.values[i] = readings_[i];
  }
  std::array<char, udp::kMaxDatagramBytes> buf{};
  const std::size_t n = udp::encode(d, buf.data(), buf.size());
  if (n > 0 && sensor_socket_->send_to(buf.data(), n, config_.udp_target)) {
    ++counters_.udp_datagrams;
  } else {
    ++counters_.send_errors;
  }
}

void CellLoop::publish(bool wait) {
  Snapshot s;
  s.applied_seq = applied_seq_;
  s.ipoc = ipoc_;
  s.cycles = cycle_count_;
  s.t = static_cast<double>(monotonic_ns() - start_ns_) / 1e9;
  s.session = session_;
  s.sending = sending_;
  s.pause_left = pausing_ ? pause_left_ : 0;
  s.stopped = stopped_;
  s.why = why_;
  s.delay = session_late_;
  s.reported = cell_.reported_pose();
  s.program = cell_.plant().program_pose();
  s.tool = cell_.tool_pose();
  s.target = cell_.target_pose();
  s.part_offset = cell_.part_offset();
  s.true_error = cell_.true_error();
  s.correction = held_;
  s.max_step = max_step_;
  s.max_total = max_total_;
  s.sensor_count = readings_.size();
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    s.sensor_values[i] = readings_[i];
    s.faults[i] = cell_.sensor_fault(i);
    s.fault_since_ipoc[i] = fault_since_[i];
  }
  s.request = request_;
  s.flags = flags_;
  s.counters = counters_;
  s.last_latency_ns = last_latency_ns_;
  s.max_latency_ns = max_latency_ns_;
  s.lose_left = net_.lose_left();
  s.delay_left = net_.delay_left();
  s.delay_ms = net_.delay_ms();
  s.duplicate_left = net_.duplicate_left();
  s.reorder_left = net_.reorder_left();
  s.flood_left = net_.flood_left();
  s.monitor = monitor_.report();
  s.program_info = program_;
  {
    const std::unique_lock<std::mutex> lock =
        wait ? std::unique_lock<std::mutex>(snapshot_mutex_)
             : std::unique_lock<std::mutex>(snapshot_mutex_, std::try_to_lock);
    if (lock.owns_lock()) {
      shared_snapshot_ = s;
    }
  }
  if (events_out_.empty() && rows_out_.empty()) {
    return;
  }
  const std::unique_lock<std::mutex> lock =
      wait ? std::unique_lock<std::mutex>(output_mutex_)
           : std::unique_lock<std::mutex>(output_mutex_, std::try_to_lock);
  if (lock.owns_lock()) {
    shared_events_.insert(shared_events_.end(), std::make_move_iterator(events_out_.begin()),
                          std::make_move_iterator(events_out_.end()));
    events_out_.clear();
    shared_rows_.insert(shared_rows_.end(), rows_out_.begin(), rows_out_.end());
    rows_out_.clear();
  }
}

}  // namespace mpos::cellsim
