#include "mpos/rt/pipeline.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "mpos/hal/clock.hpp"
#include "mpos/rt/futex.hpp"
#include "mpos/rt/loop_hooks.hpp"
#include "mpos/rt/periodic_timer.hpp"

namespace mpos::rt {

namespace {

// Takes everything waiting in a ring and keeps the newest (the RT side wants "latest", and a
// backlog must not build up).
template <typename T>
bool drain_to_latest(SpscRing<T>& ring, T& latest) noexcept {
  bool any = false;
  while (ring.try_pop(latest)) {
    any = true;
  }
  return any;
}

// Copies the signals of `mask` (bit i: slot i) from `from` into `into`: the RSI-tag signals
// judged in compute over the acquisition stage's frame.
void overlay(SignalFrame& into, const SignalFrame& from, std::uint64_t mask) noexcept {
  for (std::size_t i = 0; i < into.count; ++i) {
    if (((mask >> i) & 1U) != 0) {
      into.values[static_cast<Eigen::Index>(i)] = from.values[static_cast<Eigen::Index>(i)];
      into.state[i] = from.state[i];
      into.sample_ns[i] = from.sample_ns[i];
    }
  }
}

// What the views show before the first frame: every signal without data. SignalFrame{}'s states
// are value-initialized to kValid, which would show zeros as valid values (seen: a status read
// before compute's first step showed a derived signal valid at 0).
SignalFrame no_data_frame() noexcept {
  SignalFrame f;
  f.state.fill(SignalState::kNoData);
  return f;
}

}  // namespace

void RsiTagSource::add_channel(Channel c) {
  if (count_ >= channels_.size() || c.tag >= kMaxRobotTags || c.frame_index >= kMaxSignals) {
    throw std::invalid_argument("RSI tag channel out of range");
  }
  channels_[count_++] = c;
  mask_ |= std::uint64_t{1} << c.frame_index;
}

void RsiTagSource::poll(std::int64_t /*now_ns*/, SignalFrame& frame) noexcept {
  if (!fresh_) {
    return;
  }
  fresh_ = false;
  const RobotInput& in = latest_;
  received_.store(received_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < count_; ++i) {
    const Channel& c = channels_[i];
    const bool present = (in.tag_mask >> c.tag) & 1U;
    frame.values[static_cast<Eigen::Index>(c.frame_index)] =
        present ? in.tags[c.tag] : std::numeric_limits<double>::quiet_NaN();
    frame.sample_ns[c.frame_index] = in.received_ns;
    // A tag sent but not a finite number invalidates that signal only. One missing from the
    // packet: the robot's RSI config does not send it.
    const bool invalid = (in.tag_invalid >> c.tag) & 1U;
    frame.state[c.frame_index] = present   ? SignalState::kValid
                                 : invalid ? SignalState::kNotFinite
                                           : SignalState::kSourceError;
  }
}

Pipeline::Pipeline(const PipelineConfig& config, RobotLink& link, AcquisitionStage& acquisition)
    : config_(config),
      link_(link),
      acquisition_(acquisition),
      answerer_(config.rsi),
      frames_(SignalFrame{}),
      commands_(config.ring_capacity),
      robot_samples_(config.ring_capacity),
      requests_(64),
      training_(config.training_ring_capacity),
      cycles_(config.cycle_ring_capacity),
      events_(1024),
      compute_events_(1024),
      model_(ActiveModel{}),
      command_view_(CorrectionCommand{}),
      frame_view_(no_data_frame()),
      compute_frame_view_(no_data_frame()),
      rsi_handshake_(config.request_tag) {}

void Pipeline::use_handshake(DigitalIo& io) {
  if (running_) {
    throw std::logic_error("handshake connected to a running pipeline");
  }
  if (config_.request_tag >= 0) {
    throw std::invalid_argument("one handshake at a time: a request tag is configured");
  }
  handshake_ = &io;
}

void Pipeline::take_request(DigitalIo& io, bool& request_flag) noexcept {
  LineLevel level;
  if (!io.has(HandshakeLine::kRequest) || !io.read(HandshakeLine::kRequest, level)) {
    return;  // not configured, or not readable now: the last known level stands
  }
  if (level.high != request_flag) {
    compute_.request(level.high ? LoopRequest::kPosition : LoopRequest::kStop);
  }
  request_flag = level.high;
  compute_.note_request_flag(level.high);
}

void Pipeline::drive_outputs(const CorrectionCommand& cmd, const ActiveModel& model) noexcept {
  DigitalIo& io = *handshake_;
  // As the RSI flags: no "done" while the robot's new request has not been seen yet.
  io.write(HandshakeLine::kDone, cmd.state == LoopState::kDone && cmd.request_flag);
  io.write(HandshakeLine::kFault, cmd.state == LoopState::kFault);
  io.write(HandshakeLine::kInTolerance, compute_.in_tolerance(model));
}

void Pipeline::use_rsi_tags(RsiTagSource& tags) {
  if (running_) {
    throw std::logic_error("RSI tags connected to a running pipeline");
  }
  tag_stage_.configure(acquisition_.count(), acquisition_.limits());
  tag_stage_.add_source(&tags);
  rsi_tags_ = &tags;
  compute_mask_ |= tags.frame_mask();
}

void Pipeline::use_derived_signals(const DerivedSignals& derived) {
  if (running_) {
    throw std::logic_error("derived signals connected to a running pipeline");
  }
  derived_ = derived;
  compute_mask_ |= derived.mask();
}

Pipeline::~Pipeline() { stop(); }

void Pipeline::start() {
  if (running_) {
    throw std::logic_error("pipeline already running");
  }
  stop_.store(false);
  // Consumers first, so nothing the RSI thread forwards is dropped for want of a reader.
  acquisition_thread_.start(config_.acquisition_thread, [this] { acquisition_loop(); });
  compute_thread_.start(config_.compute_thread, [this] { compute_loop(); });
  rsi_thread_.start(config_.rsi_thread, [this] { rsi_loop(); });
  running_ = true;
}

void Pipeline::stop() {
  stop_.store(true);
  compute_wake_.fetch_add(1, std::memory_order_release);
  compute_wake_.notify_one();
  if (rsi_thread_.joinable()) {
    rsi_thread_.join();
  }
  if (compute_thread_.joinable()) {
    compute_thread_.join();
  }
  if (acquisition_thread_.joinable()) {
    acquisition_thread_.join();
  }
  running_ = false;
}

const char* to_string(PipelineThread thread) noexcept {
  switch (thread) {
    case PipelineThread::kRsi:
      return "rsi";
    case PipelineThread::kCompute:
      return "compute";
    case PipelineThread::kAcquisition:
      return "acquisition";
  }
  return "?";
}

const RtReport& Pipeline::report(PipelineThread thread) const {
  switch (thread) {
    case PipelineThread::kRsi:
      return rsi_thread_.report();
    case PipelineThread::kCompute:
      return compute_thread_.report();
    case PipelineThread::kAcquisition:
      break;
  }
  return acquisition_thread_.report();
}

CorrectionCommand Pipeline::last_command() noexcept { return command_view_.latest(); }

SignalFrame Pipeline::last_frame() noexcept {
  SignalFrame frame = frame_view_.latest();
  if (compute_mask_ != 0) {
    overlay(frame, compute_frame_view_.latest(), compute_mask_);
  }
  return frame;
}

std::uint64_t Pipeline::ring_drops() const noexcept {
  return commands_.dropped() + robot_samples_.dropped() + requests_.dropped() + events_.dropped() +
         training_.dropped() + compute_events_.dropped();
}

void Pipeline::event(RtEvent::Kind kind, std::uint64_t value, const char* detail) noexcept {
  RtEvent e;
  e.kind = kind;
  e.at_ns = monotonic_ns();
  e.value = value;
  e.detail = detail;
  events_.try_push(e);  // full: dropped and counted, never waited for
}

void Pipeline::wake_compute() noexcept {
  compute_wake_.fetch_add(1, std::memory_order_release);
  compute_wake_.notify_one();
  compute_woken_ = true;
}

bool Pipeline::wait_for_command(std::uint64_t number, std::int64_t deadline_ns) noexcept {
  while (true) {
    const std::uint32_t seen = command_word_.load(std::memory_order_acquire);
    if (command_for_sample_.load(std::memory_order_acquire) >= number) {
      return true;
    }
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) {
      return false;
    }
    futex_wait_for(command_word_, seen, left);
  }
}

const char* Pipeline::latency_name(Latency series) noexcept {
  switch (series) {
    case Latency::kAnswer:
      return "answer";
    case Latency::kCompute:
      return "compute";
    case Latency::kAcquisitionJitter:
      return "acquisition_jitter";
    case Latency::kRsiWakeup:
      return "rsi_wakeup";
    case Latency::kComputeWakeup:
      return "compute_wakeup";
  }
  return "?";
}

void Pipeline::on_robot_packet(const RobotInput& in) noexcept {
  const PacketOutcome o = answerer_.on_packet(in, counters_);
  if (!o.answer) {
    return;  // another port of the robot's address: not the robot
  }
  if (in.tag_invalid != 0 || in.pose_invalid || in.delay_invalid) {
    RtEvent e;
    e.kind = RtEvent::Kind::kBadValue;
    e.at_ns = in.received_ns;
    e.value = in.ipoc;
    e.mask = in.tag_invalid;
    const char* problem = link_.last_value_problem();
    e.detail = problem != nullptr ? problem : "";
    events_.try_push(e);
  }
  // A packet that drives the loop goes to compute first, so its answer can carry the command
  // computed from its own values (the books were settled by on_packet: `applied` is what the
  // robot holds before this answer).
  bool handed_on = false;
  if (o.drives_loop && !o.repeat) {
    RobotSample& sample = sample_;
    sample.number = ++samples_sent_;
    sample.handed_ns = monotonic_ns();
    sample.input = in;
    sample.link_session = answerer_.session();
    sample.new_session = o.new_session;
    sample.robot_lost = false;
    sample.applied = answerer_.applied();
    sample.link_fault = answerer_.fault();
    sample.period_ready = answerer_.period_ready();
    handed_on = robot_samples_.try_push(sample);
    wake_compute();
  }
  RobotOutput& out = out_;
  if (o.repeat) {
    // The same IPOC again: the same answer, so whichever copy the controller takes, it applies
    // that correction once.
    out = last_out_;
  } else {
    if (o.drives_loop && config_.answer_budget_ns > 0) {
      const bool in_time =
          handed_on && wait_for_command(samples_sent_, in.arrival_ns + config_.answer_budget_ns);
      if (!in_time) {
        compute_overruns_.fetch_add(1, std::memory_order_relaxed);
      }
    } else if (o.drives_loop) {
      const std::uint64_t made = commands_made_.load(std::memory_order_acquire);
      if (made == commands_seen_ && compute_woken_) {
        compute_overruns_.fetch_add(1, std::memory_order_relaxed);
      }
      commands_seen_ = made;
    }
    drain_to_latest(commands_, latest_);
    answerer_.answer(in, o, latest_, out);
  }
  const bool sent = link_.reply(out);
  // Wire to wire: from the packet's kernel receive stamp to the answer's send stamp, as the
  // controller sees it (its deadline runs from the packet leaving it, not from our wake-up).
  const std::int64_t link_sent = sent ? link_.last_sent_ns() : 0;
  const std::int64_t took = (link_sent != 0 ? link_sent : monotonic_ns()) - in.arrival_ns;
  if (sent) {
    counters_.answers.fetch_add(1, std::memory_order_relaxed);
    if (link_.last_sent_stamped()) {
      stamped_answers_.fetch_add(1, std::memory_order_relaxed);
    }
  } else {
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    event(RtEvent::Kind::kSendFailed, in.ipoc, link_.last_problem());
  }
  stats(Latency::kAnswer).record(took);
  stats(Latency::kRsiWakeup).record(in.received_ns - in.arrival_ns);
  // The controller's limit: an answer a whole cycle after its packet misses the next one.
  if (took >= config_.rsi.cycle_ns) {
    counters_.late.fetch_add(1, std::memory_order_relaxed);
  }
  if (o.repeat) {
    return;
  }
  cycle_.ipoc = in.ipoc;
  cycle_.received_ns = in.received_ns;
  cycle_.answered_ns = in.arrival_ns + took;
  cycle_.correction_sent = out.correction;
  cycle_.command = latest_;
  cycles_.try_push(cycle_);  // full: dropped and counted; telemetry never holds us up
  if (o.new_session && answerer_.session() > 1) {
    event(RtEvent::Kind::kRestart, answerer_.session(), "new RSI session");
  }
  if (o.resumed) {
    event(RtEvent::Kind::kResumed, in.ipoc, "the robot is back, in the same RSI session");
  }
  connected_.store(answerer_.connected(), std::memory_order_relaxed);
  if (o.drives_loop) {
    last_out_ = out;
  }
}

void Pipeline::rsi_loop() noexcept {
  const std::int64_t wait_ns = config_.rsi.cycle_ns;
  RobotInput in;
  notify_loop_entry("rsi");
  while (!stop_.load(std::memory_order_relaxed)) {
    rsi_turns_.fetch_add(1, std::memory_order_relaxed);
    const LinkEvent ev = link_.receive(in, wait_ns);
    // Silence is judged at the moment this datagram reached the host (or now, when none came):
    // a stall of this thread does not make the robot look silent, and a datagram from anyone
    // else does not make it look alive.
    std::int64_t at = in.arrival_ns;
    switch (ev) {
      case LinkEvent::kPacket:
        on_robot_packet(in);
        break;
      case LinkEvent::kTimeout:
        at = monotonic_ns();
        break;
      case LinkEvent::kForeign:
        counters_.foreign.fetch_add(1, std::memory_order_relaxed);
        break;
      case LinkEvent::kMalformed:
        counters_.malformed.fetch_add(1, std::memory_order_relaxed);
        event(RtEvent::Kind::kMalformed, 0, link_.last_problem());
        break;
      case LinkEvent::kError:
        at = monotonic_ns();
        event(RtEvent::Kind::kLinkError, 0, link_.last_problem());
        break;
    }
    if (answerer_.check_silence(at, counters_)) {
      connected_.store(false, std::memory_order_relaxed);
      event(RtEvent::Kind::kSilent, answerer_.session(), "the robot stopped sending");
      sample_ = RobotSample{};
      sample_.link_session = answerer_.session();
      sample_.robot_lost = true;
      sample_.applied = answerer_.applied();
      robot_samples_.try_push(sample_);
      wake_compute();
    }
  }
  notify_loop_exit("rsi");
}

void Pipeline::compute_loop() noexcept {
  RobotSample sample;
  ControlRequest request;
  std::uint64_t seen = 0;
  LoopState last_state = LoopState::kIdle;
  std::uint8_t last_variant = kFullModelVariant;
  bool request_flag = false;  // the robot program's request, as last seen
  notify_loop_entry("compute");
  while (true) {
    compute_wake_.wait(seen, std::memory_order_acquire);
    seen = compute_wake_.load(std::memory_order_acquire);
    compute_taken_.store(seen, std::memory_order_relaxed);
    if (stop_.load(std::memory_order_relaxed)) {
      break;
    }
    std::int64_t packet_ns = 0;
    std::uint64_t newest_sample = 0;
    while (robot_samples_.try_pop(sample)) {
      newest_sample = std::max(newest_sample, sample.number);
      if (sample.new_session || sample.robot_lost) {
        compute_.link_reset(sample.link_session, sample.robot_lost, sample.applied);
        request_flag = false;  // a new session's first raised flag is a new request
        rsi_handshake_.reset();
        compute_.note_request_flag(false);
      }
      if (sample.robot_lost) {
        continue;
      }
      compute_.robot_input(sample.input,
                           RobotLinkState{sample.applied, sample.link_fault, sample.period_ready});
      packet_ns = sample.input.arrival_ns;
      stats(Latency::kComputeWakeup).record(monotonic_ns() - sample.handed_ns);
      if (rsi_tags_ != nullptr) {
        rsi_tags_->take(sample.input);
      }
      if (handshake_ == nullptr) {
        rsi_handshake_.take(sample.input);  // every packet's flag, in order
        take_request(rsi_handshake_, request_flag);
      }
    }
    if (handshake_ != nullptr) {
      take_request(*handshake_, request_flag);
      handshake_->write(HandshakeLine::kCameraTrigger, true);  // a pulse as long as the step
    }
    while (requests_.try_pop(request)) {
      compute_.request(request);
    }
    const std::int64_t now = monotonic_ns();
    const SignalFrame& frame = current_frame(now);
    const ActiveModel& model = model_.latest();
    const CorrectionCommand& cmd = compute_.step(model, frame, now);
    commands_.try_push(cmd);
    if (handshake_ != nullptr) {
      drive_outputs(cmd, model);
      handshake_->write(HandshakeLine::kCameraTrigger, false);
    }
    if (newest_sample != 0) {
      command_for_sample_.store(newest_sample, std::memory_order_release);
      command_word_.fetch_add(1, std::memory_order_release);
      futex_wake_all(command_word_);
    }
    report_changes(cmd, last_state, last_variant);
    if (const TrainingSample* row = compute_.training_sample()) {
      training_.try_push(*row);
    }
    commands_made_.fetch_add(1, std::memory_order_release);
    command_view_.publish(cmd);
    if (packet_ns != 0) {
      stats(Latency::kCompute).record(monotonic_ns() - packet_ns);
    }
  }
  notify_loop_exit("compute");
}

const SignalFrame& Pipeline::current_frame(std::int64_t now_ns) noexcept {
  const SignalFrame& acquired = frames_.latest();
  if (compute_mask_ == 0) {
    return acquired;
  }
  merged_ = acquired;
  if (rsi_tags_ != nullptr) {
    overlay(merged_, tag_stage_.step(now_ns), rsi_tags_->frame_mask());
  }
  // After every source's values are in: a derived signal may read RSI-tag signals.
  derived_.evaluate(merged_);
  compute_frame_view_.publish(merged_);
  return merged_;
}

void Pipeline::report_changes(const CorrectionCommand& cmd, LoopState& last_state,
                              std::uint8_t& last_variant) noexcept {
  RtEvent e;
  e.at_ns = monotonic_ns();
  e.value = cmd.ipoc;
  if (cmd.model_variant != last_variant) {
    e.kind = RtEvent::Kind::kModelSwitch;
    e.code = cmd.model_variant;
    e.mask = cmd.invalid_mask;
    e.detail = "model switched";
    compute_events_.try_push(e);
    last_variant = cmd.model_variant;
  }
  if (cmd.state != last_state) {
    e.kind = cmd.state == LoopState::kFault ? RtEvent::Kind::kFault : RtEvent::Kind::kState;
    e.code = cmd.state == LoopState::kFault ? static_cast<std::uint32_t>(cmd.fault)
                                            : static_cast<std::uint32_t>(cmd.state);
    e.detail_index = cmd.fault_detail;
    e.mask = cmd.invalid_mask;
    e.detail = cmd.state == LoopState::kFault ? "fault" : "state";
    compute_events_.try_push(e);
    last_state = cmd.state;
  }
}

void Pipeline::acquisition_loop() noexcept {
  PeriodicTimer timer(config_.acquisition_period_ns);
  notify_loop_entry("acquisition");
  while (!stop_.load(std::memory_order_relaxed)) {
    acquisition_turns_.fetch_add(1, std::memory_order_relaxed);
    acquisition_overruns_.fetch_add(timer.wait_next(), std::memory_order_relaxed);
    stats(Latency::kAcquisitionJitter).record(timer.last_lateness_ns());
    const SignalFrame& frame = acquisition_.step(monotonic_ns());
    frames_.publish(frame);
    frame_view_.publish(frame);
  }
  notify_loop_exit("acquisition");
}

}  // namespace mpos::rt
