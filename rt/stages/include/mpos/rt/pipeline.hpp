#pragma once
// The RT side assembled: three threads joined by SPSC rings and triple buffers (each thread is
// pinned to a CPU only when its RtThreadSettings name one).
//
//   acquisition (periodic) ── newest SignalFrame ─▶ compute (on each packet)  ── command ring ──▶
//   RSI
//                                                     ▲      ▲                                  │
//                                                     │      └──── RobotSample ring ────────────┘
//                                                     │            (the packet, its RSI tags)
//                                              request ring, model (triple buffer) ◀── non-RT
//
// The RSI thread is clocked by the robot: on each packet it hands the packet to compute (a
// futex, through std::atomic::wait) and waits, at most `answer_budget_ns` from the packet's
// receipt, for the command computed from that packet; then it answers with it, or with the
// newest command when compute did not make it in time (counted: compute_overruns). The RSI-tag
// signals are judged in the compute thread from the packet that carries them, so an answer
// reflects the sensor values of its own packet: no RSI → acquisition → compute hop, which cost
// up to two cycles and an acquisition phase of dead time.
// A compute thread on its own timer would beat against the controller's clock: the two drift
// apart by some ppm, and every so often a packet would carry two increments or none.
// Acquisition is periodic on its own timer, as the sensors are. Nothing here allocates, locks
// or logs after start(); the non-RT side reads counters, snapshots and events.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include "mpos/hal/robot_link.hpp"
#include "mpos/hal/signal_source.hpp"
#include "mpos/rt/acquisition_stage.hpp"
#include "mpos/rt/cache_line.hpp"
#include "mpos/rt/compute_stage.hpp"
#include "mpos/rt/derived_signals.hpp"
#include "mpos/rt/latency_stats.hpp"
#include "mpos/rt/rsi_answer.hpp"
#include "mpos/rt/rsi_handshake.hpp"
#include "mpos/rt/rt_setup.hpp"
#include "mpos/rt/spsc_ring.hpp"
#include "mpos/rt/triple_buffer.hpp"

namespace mpos::rt {

struct PipelineConfig {
  RtThreadSettings rsi_thread{"mpos-rsi", 0, -1, 0, false};
  RtThreadSettings compute_thread{"mpos-compute", 0, -1, 0, false};
  RtThreadSettings acquisition_thread{"mpos-acq", 0, -1, 0, false};
  std::int64_t acquisition_period_ns = 4'000'000;
  RsiParams rsi;
  std::size_t ring_capacity = 256;
  std::size_t training_ring_capacity = 8192;  // rows of trace in flight to the non-RT side
  std::size_t cycle_ring_capacity = 4096;     // answered packets in flight to telemetry
  // Index among the robot's input tags of the robot program's request flag (−1: none): a rising
  // edge starts positioning, a falling edge stops (the hand-back).
  int request_tag = -1;
  // How long after a packet's receipt the RSI thread waits for the command computed from it
  // (0: answer at once with the newest command, computed from the previous packet).
  std::int64_t answer_budget_ns = 400'000;
};

// What the RSI thread tells the compute stage besides the packets themselves.
struct RobotSample {
  std::uint64_t number = 0;    // the RSI thread's count of samples handed on
  std::int64_t handed_ns = 0;  // when the RSI thread handed it on (the compute thread's wake-up)
  RobotInput input;
  std::uint64_t link_session = 0;
  bool new_session = false;
  bool robot_lost = false;
  PoseVector applied = PoseVector::Zero();  // what the robot holds before this packet's answer
  LinkFault link_fault = LinkFault::kNone;  // why the robot must not move, if it must not
  bool period_ready = false;                // its packet period has been measured
};

// A problem seen on the RT side, reported through a ring and logged by the non-RT side.
struct RtEvent {
  enum class Kind : std::uint8_t {
    kMalformed,
    kLinkError,
    kSendFailed,
    kSilent,
    kRestart,
    kFault,        // compute: value = IPOC, code = FaultCode, detail_index = its detail
    kModelSwitch,  // compute: value = IPOC, code = model variant, mask = invalid signals
    kState,        // compute: value = IPOC, code = the new LoopState
    kBadValue,     // RSI: value = IPOC, mask = invalid input tags, detail = the first problem
    kResumed,      // RSI: the robot is back after a silence, in the same session
  };
  Kind kind = Kind::kMalformed;
  std::int64_t at_ns = 0;
  std::uint64_t value = 0;
  std::uint32_t code = 0;
  std::uint32_t detail_index = 0;
  std::uint64_t mask = 0;
  const char* detail = "";  // a static string (never freed)
};

// Reads the robot's input tags from the packet the compute thread is handling: a signal
// source the pipeline polls in the compute thread (Pipeline::use_rsi_tags), not in acquisition.
class RsiTagSource final : public SignalSource {
 public:
  struct Channel {
    std::size_t tag;          // index among the configured input tags
    std::size_t frame_index;  // slot in the SignalFrame
  };
  void add_channel(Channel c);  // before start
  std::string_view kind() const noexcept override { return "rsi"; }
  // The packet whose tags the next poll writes (the compute thread, each robot sample).
  void take(const RobotInput& in) noexcept {
    latest_ = in;
    fresh_ = true;
  }
  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override;
  // received: robot packets it took the tags of (the RSI link counts the malformed and lost ones).
  SourceCounters source_counters() const noexcept override {
    return {received_.load(std::memory_order_relaxed), 0, 0, 0, 0};
  }
  // The frame slots it writes, one bit each.
  std::uint64_t frame_mask() const noexcept { return mask_; }

 private:
  RobotInput latest_;
  bool fresh_ = false;
  std::atomic<std::uint64_t> received_{0};
  std::array<Channel, kMaxSignals> channels_{};
  std::size_t count_ = 0;
  std::uint64_t mask_ = 0;
};

// The threads of a pipeline, to ask for one's RT set-up report.
enum class PipelineThread : std::uint8_t { kRsi, kCompute, kAcquisition };
inline constexpr std::array<PipelineThread, 3> kPipelineThreads = {
    PipelineThread::kRsi, PipelineThread::kCompute, PipelineThread::kAcquisition};
const char* to_string(PipelineThread thread) noexcept;

// Members are grouped by the thread that writes them, not packed: the two counters the RSI and
// compute threads hand to each other sit on cache lines of their own.
class Pipeline {  // NOLINT(clang-analyzer-optin.performance.Padding)
 public:
  Pipeline(const PipelineConfig& config, RobotLink& link, AcquisitionStage& acquisition);
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;
  ~Pipeline();

  // The RSI-tag signals, judged in the compute thread with the same limits as the acquisition
  // stage's (configure that first). Connect before start().
  void use_rsi_tags(RsiTagSource& tags);
  const RsiTagSource* rsi_tags() const noexcept { return rsi_tags_; }
  // The derived signals, evaluated in the compute thread after the RSI-tag signals are judged
  // and before the compute stage forms Δs: training rows, the control trace and last_frame()
  // carry them like measured ones. Connect before start().
  void use_derived_signals(const DerivedSignals& derived);
  // The handshake on other lines than the RSI tags (GPIO): the compute thread reads its request
  // each packet and drives done, fault, in-tolerance and the camera trigger. Not with a request
  // tag configured (one handshake source at a time). Connect before start().
  void use_handshake(DigitalIo& io);

  // Starts the threads (acquisition, compute, RSI). Throws RtSetupError when a thread's
  // settings require RT and a step failed; the reports are in reports().
  void start();
  // Asks the threads to finish and joins them.
  void stop();
  bool running() const noexcept { return running_; }

  // Non-RT side.
  void publish_model(const ActiveModel& model) { model_.publish(model); }
  bool request(const ControlRequest& r) noexcept { return requests_.try_push(r); }
  bool request(LoopRequest r) noexcept {
    ControlRequest c;
    c.kind = r;
    return requests_.try_push(c);
  }
  // Rows of the training trace, in cycle order; a full ring drops rows (see training_drops()).
  bool pop_training_sample(TrainingSample& s) noexcept { return training_.try_pop(s); }
  std::uint64_t training_drops() const noexcept { return training_.dropped(); }
  // Every answered packet, for telemetry; a full ring drops (see cycle_drops()).
  bool pop_cycle(CycleSample& s) noexcept { return cycles_.try_pop(s); }
  std::uint64_t cycle_drops() const noexcept { return cycles_.dropped(); }
  // Events of the RSI thread, then of the compute thread (each ring is in order).
  bool pop_event(RtEvent& e) noexcept { return events_.try_pop(e) || compute_events_.try_pop(e); }

  const LinkCounters& link_counters() const noexcept { return counters_; }
  CorrectionCommand last_command() noexcept;  // newest command the compute stage produced
  // The newest signal values: the acquisition stage's frame, with the RSI-tag and derived
  // signals of the newest frame the compute thread stepped on.
  SignalFrame last_frame() noexcept;
  // Packets answered with an older command because compute had not finished the command of the
  // packet itself within the answer budget (or, with a budget of 0, the previous packet's).
  std::uint64_t compute_overruns() const noexcept { return compute_overruns_.load(); }
  std::uint64_t acquisition_overruns() const noexcept { return acquisition_overruns_.load(); }
  // Values a consumer wanted and never got because its ring was full: robot samples the compute
  // thread missed, commands and input tags the RSI thread could not hand on, requests, events
  // and training rows the non-RT side did not drain in time. Frames are not among them: the
  // compute stage only ever runs on the newest frame, so one that a newer frame replaced before
  // compute looked (the robot is silent, compute sleeps) was never going to be read, not lost.
  // A silent robot therefore counts no drops, however long it is silent.
  std::uint64_t ring_drops() const noexcept;
  // The RT side's latency statistics, since start (rt::LatencySnapshot::since gives a period's).
  // Every time is taken on the wire where the link can: a packet's kernel receive stamp and its
  // answer's kernel send stamp, so a thread woken late is seen, not hidden.
  enum class Latency : std::uint8_t {
    kAnswer,             // a packet reaching the host → its answer leaving it
    kCompute,            // a packet reaching the host → its command made
    kAcquisitionJitter,  // the acquisition thread's wake-up after its period's deadline
    kRsiWakeup,          // a packet reaching the host → the RSI thread reading it
    kComputeWakeup,      // the RSI thread waking compute → compute running
  };
  static constexpr std::size_t kLatencySeries = 5;
  static const char* latency_name(Latency series) noexcept;
  LatencySnapshot latency(Latency series) const {
    return latency_[static_cast<std::size_t>(series)].snapshot();
  }
  LatencySnapshot answer_latency() const { return latency(Latency::kAnswer); }
  // Answers whose send time is the kernel's stamp (the others: the clock after sendto).
  std::uint64_t stamped_answers() const noexcept { return stamped_answers_.load(); }
  // How far each RT thread has got, for a watchdog on the non-RT side (apps/mposd's
  // ProgressWatch): the RSI and acquisition loops turn at least once a cycle or period whatever
  // the robot does; compute turns only when woken, so it is behind when work waits for it.
  struct Progress {
    std::uint64_t rsi_turns = 0;
    std::uint64_t acquisition_turns = 0;
    std::uint64_t compute_woken = 0;  // wake-ups posted to the compute thread
    std::uint64_t compute_taken = 0;  // of those, the ones it has taken
  };
  Progress progress() const noexcept {
    return {rsi_turns_.load(std::memory_order_relaxed),
            acquisition_turns_.load(std::memory_order_relaxed),
            compute_wake_.load(std::memory_order_relaxed),
            compute_taken_.load(std::memory_order_relaxed)};
  }
  const RtReport& report(PipelineThread thread) const;
  bool link_connected() const noexcept { return connected_.load(std::memory_order_relaxed); }

 private:
  void rsi_loop() noexcept;
  void on_robot_packet(const RobotInput& in) noexcept;
  void wake_compute() noexcept;
  // The RSI thread: waits for the command of sample `number`, until `deadline_ns`.
  bool wait_for_command(std::uint64_t number, std::int64_t deadline_ns) noexcept;
  // The compute thread: the frame to step on (acquisition's, with the RSI tags of this packet).
  const SignalFrame& current_frame(std::int64_t now_ns) noexcept;
  void compute_loop() noexcept;
  void acquisition_loop() noexcept;
  void event(RtEvent::Kind kind, std::uint64_t value, const char* detail) noexcept;
  // The compute thread: the handshake's request, as a loop request when it changed.
  void take_request(DigitalIo& io, bool& request_flag) noexcept;
  void drive_outputs(const CorrectionCommand& cmd, const ActiveModel& model) noexcept;
  void report_changes(const CorrectionCommand& cmd, LoopState& last_state,
                      std::uint8_t& last_variant) noexcept;

  PipelineConfig config_;
  RobotLink& link_;
  AcquisitionStage& acquisition_;
  RsiAnswerer answerer_;
  ComputeStage compute_;
  LinkCounters counters_;

  TripleBuffer<SignalFrame> frames_;              // acquisition → compute (the newest frame)
  SpscRing<CorrectionCommand> commands_;          // compute → RSI
  SpscRing<RobotSample> robot_samples_;           // RSI → compute
  SpscRing<ControlRequest> requests_;             // non-RT → compute
  SpscRing<TrainingSample> training_;             // compute → non-RT (the training trace)
  SpscRing<CycleSample> cycles_;                  // RSI → non-RT (telemetry)
  SpscRing<RtEvent> events_;                      // RSI → non-RT
  SpscRing<RtEvent> compute_events_;              // compute → non-RT
  TripleBuffer<ActiveModel> model_;               // non-RT → compute
  TripleBuffer<CorrectionCommand> command_view_;  // compute → non-RT
  TripleBuffer<SignalFrame> frame_view_;          // acquisition → non-RT
  TripleBuffer<SignalFrame> compute_frame_view_;  // compute → non-RT (RSI-tag, derived signals)
  AcquisitionStage tag_stage_;                    // compute: judges the RSI-tag signals
  RsiTagSource* rsi_tags_ = nullptr;
  DerivedSignals derived_;          // compute: evaluated on every frame it steps on
  std::uint64_t compute_mask_ = 0;  // the slots compute writes: RSI-tag and derived signals
  RsiTagHandshake rsi_handshake_;   // compute: the request tag, when no other handshake is used
  DigitalIo* handshake_ = nullptr;  // compute: the GPIO handshake, if any
  SignalFrame merged_;              // compute's scratch: the frame it steps on

  LatencyStats& stats(Latency series) noexcept {
    return latency_[static_cast<std::size_t>(series)];
  }
  std::array<LatencyStats, kLatencySeries> latency_;
  std::atomic<std::uint64_t> stamped_answers_{0};
  std::atomic<std::uint64_t> compute_overruns_{0};
  std::atomic<std::uint64_t> acquisition_overruns_{0};
  std::atomic<bool> connected_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> compute_wake_{0};   // RSI → compute: one increment per packet
  std::atomic<std::uint64_t> commands_made_{0};  // compute → RSI: for the overrun count
  std::atomic<std::uint64_t> compute_taken_{0};  // compute: the wake-ups it has taken
  std::atomic<std::uint64_t> rsi_turns_{0};
  std::atomic<std::uint64_t> acquisition_turns_{0};
  // compute → RSI: the number of the newest robot sample a command was computed from, and a
  // word bumped with it for the RSI thread's bounded wait.
  alignas(kCacheLine) std::atomic<std::uint64_t> command_for_sample_{0};
  std::atomic<std::uint32_t> command_word_{0};
  std::uint64_t samples_sent_ = 0;  // RSI thread
  bool running_ = false;
  // The RSI thread's scratch (too big for its stack frame each packet).
  CycleSample cycle_;
  RobotSample sample_;
  RobotOutput out_;
  RobotOutput last_out_;  // the answer to the newest packet of the session, for its duplicates
  CorrectionCommand latest_;
  std::uint64_t commands_seen_ = 0;
  bool compute_woken_ = false;
  RtThread rsi_thread_;
  RtThread compute_thread_;
  RtThread acquisition_thread_;
};

}  // namespace mpos::rt
