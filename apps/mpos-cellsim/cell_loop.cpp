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

#include "mpos/hal/clock.hpp"
#include "stamped_receive.hpp"

namespace mpos::cellsim {

namespace {

// A cycle this far behind its schedule is given up, and the schedule restarts from now.
constexpr std::int64_t kResyncCycles = 50;
constexpr std::size_t kMaxRobBytes = 8192;

void sleep_until(std::int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1'000'000'000),
                    static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// The tags of <Rob> besides the request tag: the sensors', then a conveyor encoder's.
std::vector<std::string> rsi_tags(const CellSimConfig& c) {
  if (c.sensors != SensorTransport::kRsi) {
    return {};
  }
  std::vector<std::string> tags = c.sensor_tags;
  if (!c.encoder_tag.empty()) {
    tags.push_back(c.encoder_tag);
  }
  return tags;
}

}  // namespace

CellLoop::CellLoop(const CellSimConfig& config)
    : config_(checked(config)),
      cell_(config.cell),
      cycle_ns_(static_cast<std::int64_t>(config.cycle_ms) * 1'000'000),
      dt_(static_cast<double>(config.cycle_ms) / 1000.0),
      rsi_tags_(rsi_tags(config_)),
      writer_(rsi_tags_, config.request_tag),
      judge_(config_, counters_, events_out_),
      program_(config_, events_out_),
      network_(config_, writer_, counters_),
      sensors_(config_, cell_, counters_),
      rsi_values_(rsi_tags_.size(), 0.0) {
  for (const sim::DistanceSensor& s : config_.cell.geometry.sensors) {
    sensor_names_.push_back(s.name);
  }
  cell_.set_part_offset(config_.initial_part);
  commands_in_.reserve(64);
  queued_.reserve(64);
  rows_out_.reserve(1024);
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
    if (config_.rt_priority > 0) {
      sched_param param{};
      param.sched_priority = config_.rt_priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      event(err == 0 ? "cycle thread: SCHED_FIFO priority " + std::to_string(config_.rt_priority)
                     : "cycle thread: cannot get SCHED_FIFO (" + std::string(std::strerror(err)) +
                           "); running with normal scheduling");
    }
    sensors_.start(next_cycle);
    {
      std::array<char, 256> line{};
      std::snprintf(line.data(), line.size(),
                    "started: %d ms cycle, %s mode, HOLDON=%d, late limit %d, sensors via %s, "
                    "from %s to %s",
                    config_.cycle_ms, config_.relative ? "relative" : "absolute",
                    config_.holdon ? 1 : 0, config_.late_limit,
                    std::string(to_string(config_.sensors)).c_str(),
                    network_.local().to_string().c_str(), config_.mposd.to_string().c_str());
      event(line.data());
    }
    const auto on_wire = [this](std::uint64_t cycle, std::int64_t sent_rt_ns) {
      if (SentPacket* p = judge_.packet_of_cycle(cycle)) {
        p->on_wire = true;
        p->sent_rt_ns = sent_rt_ns;
      }
    };
    while (!stop_.load(std::memory_order_relaxed)) {
      sleep_until(std::min({next_cycle, sensors_.next_due_ns(), network_.next_due_ns()}));
      const std::int64_t now = monotonic_ns();
      network_.send_held_back(now, on_wire);
      network_.send_floods(now, cell_);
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
      sensors_.send_due(now);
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
  judge_.drain(network_.fd());
  if (cycle_count_ > 0) {
    close_previous(scheduled);
  }
  apply_commands();
  if (program_.advance(cycle_count_, ipoc_, scheduled)) {
    judge_.new_session();
  }
  if (!conveyor_.isZero()) {
    cell_.set_part_offset(cell_.part_offset() + conveyor_ * dt_);
    encoder_mm_ += conveyor_[0] * dt_;
  }
  cell_.step(judge_.held(), dt_);
  sensors_.sample_for_rsi();
  if (program_.positioning()) {
    program_.check_timeout(cycle_count_, ipoc_, scheduled, cell_.true_error());
  }
  send_packet(scheduled);
  ++cycle_count_;
  publish();
}

void CellLoop::close_previous(std::int64_t scheduled) {
  if (SentPacket* previous = judge_.packet_of_cycle(cycle_count_ - 1)) {
    if (previous->expected && !previous->decided && !previous->abandoned) {
      const Verdict verdict = judge_.judge(*previous, scheduled);
      if (verdict == Verdict::kTaken && previous->request == 1) {
        program_.answered(judge_.flags(), previous->ipoc, previous->cycle, previous->arrival_rt_ns,
                          cell_.true_error());
        if (program_.info().state == ProgramState::kDone && !program_.info().loaded &&
            !config_.process_force.isZero()) {
          cell_.press(config_.process_force);
          program_.loaded(cell_.true_error());
        }
      } else if (verdict == Verdict::kLateLimit) {
        stop_rsi("too many late answers");
      }
    }
    if (has_pending_row_) {
      pending_row_.latency_ns = previous->latency_ns;
      pending_row_.late = previous->expected && !previous->taken;
      if (previous->taken) {
        pending_row_.flags = previous->flags;
      }
    }
  }
  if (has_pending_row_ && config_.csv) {
    rows_out_.push_back(pending_row_);
  }
  has_pending_row_ = false;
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
    case CommandKind::kConveyor:
      conveyor_ = c.part;
      event("conveyor: the part moves at " + pose_text(conveyor_) + " mm/s from IPOC " +
            std::to_string(ipoc_));
      break;
    case CommandKind::kZero:
      cell_.set_sensor_zero(c.sensor, c.value);
      event("zero: " + sensor_names_[c.sensor] + " reads " + std::to_string(c.value) +
            " mm more (a replaced sensor)");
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
      event(network_.apply(c, monotonic_ns()) + " (IPOC " + std::to_string(ipoc_) + ")");
      break;
    case CommandKind::kCanError:
    case CommandKind::kCanBusOff:
      event(sensors_.apply_can(c) + " (IPOC " + std::to_string(ipoc_) + ")");
      break;
    case CommandKind::kHome:
      home(false, 0.0);
      break;
    case CommandKind::kTeach:
      cell_.teach();
      event("teach: the tool's pose relative to the part is the reference now (target " +
            pose_text(cell_.target_pose()) + ")");
      break;
    case CommandKind::kProgramPosition:
      home(true, c.timeout_s);
      break;
    case CommandKind::kStatus:
    case CommandKind::kWait:
    case CommandKind::kQuit:
      break;
  }
}

void CellLoop::home(bool program, double timeout_s) {
  judge_.abandon_pending();  // RSI off: packets in flight are no longer waited for
  program_.home(program, timeout_s, ipoc_);
  cell_.home();
  judge_.reset_correction();
}

void CellLoop::stop_rsi(const char* why) {
  judge_.abandon_pending();
  program_.stop_rsi(why, counters_.consecutive_late, ipoc_, cycle_count_, cell_.true_error());
}

void CellLoop::send_packet(std::int64_t scheduled) {
  SentPacket& p = judge_.open(cycle_count_, ipoc_);

  CsvRow& row = pending_row_;
  row = CsvRow{};
  row.ipoc = ipoc_;
  row.t = static_cast<double>(scheduled - start_ns_) / 1e9;
  row.session = program_.session();
  row.reported = cell_.reported_pose();
  row.tool = cell_.tool_pose();
  row.true_error = cell_.true_error();
  const std::vector<double>& readings = sensors_.readings();
  for (std::size_t i = 0; i < readings.size(); ++i) {
    row.sensors[i] = readings[i];
  }
  row.correction = judge_.held();
  row.request = program_.request();
  has_pending_row_ = true;

  if (!program_.sending()) {
    return;
  }
  p.expected = true;
  p.request = program_.request();
  RobValues v;
  v.ipoc = ipoc_;
  v.rist = cell_.reported_pose();
  v.rsol = cell_.plant().program_pose();
  v.delay = judge_.delay();
  v.sensors = sensors_.rsi_values();
  if (!config_.encoder_tag.empty()) {
    std::copy(v.sensors.begin(), v.sensors.end(), rsi_values_.begin());
    rsi_values_.back() = std::round(encoder_mm_ * 100.0) / 100.0;  // 0.01 mm steps
    v.sensors = rsi_values_;
  }
  v.request = program_.request();
  v.nan_as_text = config_.nan_as_text;
  std::array<char, kMaxRobBytes> buf{};
  const std::size_t n = writer_.format(v, buf.data(), buf.size());
  const std::int64_t mono = monotonic_ns();
  const std::int64_t rt = realtime_ns();
  p.due_rt_ns = rt + (scheduled + cycle_ns_ - mono);
  row.sent = network_.send(v, buf.data(), n, p, scheduled, rt);
  program_.packet_sent(cycle_count_, p.on_wire ? p.sent_rt_ns : rt);
}

void CellLoop::publish(bool wait) {
  Snapshot s;
  s.applied_seq = applied_seq_;
  s.ipoc = ipoc_;
  s.cycles = cycle_count_;
  s.t = static_cast<double>(monotonic_ns() - start_ns_) / 1e9;
  s.session = program_.session();
  s.sending = program_.sending();
  s.pause_left = program_.pause_left();
  s.stopped = program_.stopped();
  s.why = program_.why();
  s.delay = judge_.delay();
  s.reported = cell_.reported_pose();
  s.program = cell_.plant().program_pose();
  s.tool = cell_.tool_pose();
  s.target = cell_.target_pose();
  s.part_offset = cell_.part_offset();
  s.conveyor = conveyor_;
  s.true_error = cell_.true_error();
  s.correction = judge_.held();
  s.max_step = judge_.max_step();
  s.max_total = judge_.max_total();
  const std::vector<double>& readings = sensors_.readings();
  s.sensor_count = readings.size();
  for (std::size_t i = 0; i < readings.size(); ++i) {
    s.sensor_values[i] = readings[i];
    s.faults[i] = cell_.sensor_fault(i);
    s.fault_since_ipoc[i] = fault_since_[i];
  }
  s.request = program_.request();
  s.flags = judge_.flags();
  s.counters = counters_;
  s.last_latency_ns = judge_.last_latency_ns();
  s.max_latency_ns = judge_.max_latency_ns();
  const NetFaults& net = network_.faults();
  s.lose_left = net.lose_left();
  s.delay_left = net.delay_left();
  s.delay_ms = net.delay_ms();
  s.duplicate_left = net.duplicate_left();
  s.reorder_left = net.reorder_left();
  s.flood_left = net.flood_left();
  if (const CanSensorSender* can = sensors_.can()) {
    s.can_errors_left = can->error_periods_left();
    s.can_bus_off = can->bus_off();
  }
  s.monitor = judge_.monitor();
  s.program_info = program_.info();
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
