#include "daemon.hpp"

#include <chrono>
#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>
#include <span>
#include <thread>

#include "active_model_builder.hpp"
#include "derived_signal_config.hpp"
#include "mpos/hal/clock.hpp"
#include "mpos/training/model_file.hpp"
#include "rsi_link_setup.hpp"
#include "status_json.hpp"

namespace mpos::daemon {

namespace {

constexpr int kShutdownGraceMs = 2000;

rt::RtThreadSettings thread_settings(const char* name, const config::ThreadConfig& t,
                                     const config::RtConfig& rt) {
  rt::RtThreadSettings s;
  s.name = name;
  s.priority = t.priority;
  s.cpu = t.cpu;
  s.stack_prefault_bytes = static_cast<std::size_t>(rt.stack_prefault_kib) * 1024;
  s.require_rt = rt.require_rt;
  return s;
}

nlohmann::json latency_json(const rt::LatencySnapshot& s) {
  return {{"count", s.count}, {"p50_ns", s.p50()}, {"p99_ns", s.p99()}, {"max_ns", s.max_ns}};
}

const char* event_name(rt::RtEvent::Kind k) {
  switch (k) {
    case rt::RtEvent::Kind::kMalformed:
      return "malformed robot packet";
    case rt::RtEvent::Kind::kLinkError:
      return "robot link error";
    case rt::RtEvent::Kind::kSendFailed:
      return "answer not sent";
    case rt::RtEvent::Kind::kSilent:
      return "robot silent";
    case rt::RtEvent::Kind::kRestart:
      return "robot restarted RSI";
    case rt::RtEvent::Kind::kFault:
      return "fault";
    case rt::RtEvent::Kind::kModelSwitch:
      return "model switch";
    case rt::RtEvent::Kind::kState:
      return "state";
    case rt::RtEvent::Kind::kBadValue:
      return "unusable value";
    case rt::RtEvent::Kind::kResumed:
      return "robot back";
  }
  return "event";
}

}  // namespace

Daemon::Daemon(config::DaemonConfig cfg)
    : cfg_(std::move(cfg)),
      log_throttle_([](const std::string& line) { std::cerr << "mposd: " << line << "\n"; }) {
  rt::RtProcessSettings proc;
  proc.lock_memory = cfg_.rt.lock_memory;
  proc.hold_cpu_dma_latency = cfg_.rt.cpu_dma_latency;
  proc.require_rt = cfg_.rt.require_rt;
  proc.check_kernel = true;  // with require_rt, a kernel that is not PREEMPT_RT stops start-up
  process_report_ = rt::prepare_process(proc);
  std::cerr << "mposd: real-time set-up:\n" << process_report_.to_string();

  // The robot link.
  const rsi::UdpRsiLinkConfig lc = config::rsi_link_config(cfg_.robot);
  link_ = std::make_unique<rsi::UdpRsiLink>(lc);

  // Signals: judged by the acquisition stage, delivered by their sources.
  std::array<rt::SignalLimits, kMaxSignals> limits{};
  for (std::size_t i = 0; i < cfg_.signals.size(); ++i) {
    const config::SignalConfig& s = cfg_.signals[i];
    limits[i].min = s.min;
    limits[i].max = s.max;
    limits[i].timeout_ns = static_cast<std::int64_t>(s.timeout_ms * 1e6);
    limits[i].max_jump = s.max_jump;
  }
  acquisition_.configure(static_cast<std::uint32_t>(cfg_.signals.size()), limits);

  rt::PipelineConfig pc;
  pc.rsi_thread = thread_settings("mpos-rsi", cfg_.rt.rsi, cfg_.rt);
  pc.compute_thread = thread_settings("mpos-compute", cfg_.rt.compute, cfg_.rt);
  pc.acquisition_thread = thread_settings("mpos-acq", cfg_.rt.acquisition, cfg_.rt);
  pc.acquisition_period_ns = static_cast<std::int64_t>(1e9 / cfg_.acquisition_hz);
  pc.rsi.cycle_ns = static_cast<std::int64_t>(cfg_.robot.cycle_ms) * 1'000'000;
  pc.rsi.relative = cfg_.robot.mode == config::CorrectionMode::kRelative;
  pc.rsi.limits.dof_mask = 0;
  for (Dof d : cfg_.robot.dofs) {
    pc.rsi.limits.dof_mask =
        static_cast<std::uint8_t>(pc.rsi.limits.dof_mask | (1U << static_cast<unsigned>(d)));
  }
  pc.rsi.holdon = cfg_.robot.holdon;
  pc.rsi.robot_port = static_cast<std::uint16_t>(cfg_.robot.robot_port);
  // The RSI stage holds every limit again, as the robot will see it (answer_governor.hpp).
  pc.rsi.limits.max_step_mm = cfg_.limits.max_step_mm;
  pc.rsi.limits.max_step_deg = cfg_.limits.max_step_deg;
  pc.rsi.limits.max_speed_mm_s = cfg_.controller.max_speed_mm_s;
  pc.rsi.limits.max_speed_deg_s = cfg_.controller.max_speed_deg_s;
  pc.rsi.limits.max_rate_mm_s = cfg_.limits.max_rate_mm_s;
  pc.rsi.limits.max_rate_deg_s = cfg_.limits.max_rate_deg_s;
  pc.rsi.limits.max_offset_mm = cfg_.limits.max_offset_mm;
  pc.rsi.limits.max_offset_deg = cfg_.limits.max_offset_deg;
  pc.rsi.silence_cycles = cfg_.robot.silence_cycles;
  pc.answer_budget_ns = std::int64_t{cfg_.robot.answer_budget_us} * 1000;
  pc.rsi.status_output = config::tag_index(lc.output_tags, cfg_.robot.status_tag);
  pc.rsi.done_output = config::tag_index(lc.output_tags, cfg_.robot.done_tag);
  pc.rsi.fault_output = config::tag_index(lc.output_tags, cfg_.robot.fault_tag);
  pc.request_tag = config::tag_index(cfg_.robot.input_tags, cfg_.robot.request_tag);
  pc.rsi.request_input = pc.request_tag;
  pipeline_ = std::make_unique<rt::Pipeline>(pc, *link_, acquisition_);
  if (cfg_.handshake.source == config::HandshakeSource::kGpio) {
    handshake_ =
        std::make_unique<gpiod::GpioHandshake>(cfg_.handshake.gpio, gpiod::make_libgpiod_backend());
    try {
      handshake_->start();
    } catch (const DeviceError& e) {
      throw DeviceError(cfg_.handshake.where + ": " + e.what());
    }
    pipeline_->use_handshake(*handshake_);
  }

  bool any_rsi = false;
  for (std::size_t i = 0; i < cfg_.signals.size(); ++i) {
    const config::SignalConfig& s = cfg_.signals[i];
    if (s.source == config::SourceKind::kRsiTag) {
      if (!rsi_tags_) {
        rsi_tags_ = std::make_unique<rt::RsiTagSource>();
      }
      const auto& tags = cfg_.robot.input_tags;
      const auto tag =
          static_cast<std::size_t>(std::find(tags.begin(), tags.end(), s.tag) - tags.begin());
      rsi_tags_->add_channel({tag, i});
      any_rsi = true;
    }
  }
  if (any_rsi) {
    pipeline_->use_rsi_tags(*rsi_tags_);  // judged in the compute thread, from each packet
  }
  // Evaluated in the compute thread once every source's values are in (derived_signal_config.hpp).
  if (const rt::DerivedSignals derived = config::make_derived_signals(cfg_); !derived.empty()) {
    pipeline_->use_derived_signals(derived);
  }
  sources_ = std::make_unique<SignalSources>(cfg_, acquisition_);
  sources_->start();  // a missing device stops start-up here, named with its config line
  if (!cfg_.model.empty()) {
    load_model(cfg_.model);
  } else {
    // No model yet, but the configured limits and cycle apply from the start (a training moves
    // the robot under them).
    active_ = std::make_unique<rt::ActiveModel>();
    active_->params = loop_params(cfg_);
    pipeline_->publish_model(*active_);
  }
  control_ = std::make_unique<ControlSocket>(cfg_.control.socket, cfg_.control.mode);
  telemetry_ = std::make_unique<TelemetryBridge>(cfg_.telemetry);
}

Daemon::~Daemon() {
  if (pipeline_) {
    pipeline_->stop();
  }
}

void Daemon::remember(nlohmann::json event) {
  history_.push_back(std::move(event));
  if (history_.size() > 64) {
    history_.pop_front();
  }
}

std::string Daemon::status_json() {
  nlohmann::json j = daemon::status_json(status_record());
  if (active_) {
    const rt::LoopParams& p = active_->params;
    j["controller"] = {
        {"kind", p.controller == rt::ControllerKind::kPredictive ? "predictive" : "proportional"},
        {"kp", p.kp},
        {"gain", p.gain},
        {"delay_cycles", p.delay_cycles},
        {"lag_s", p.lag_s}};
  }
  j["training"] = training_status_;
  j["history"] = nlohmann::json(std::vector<nlohmann::json>(history_.begin(), history_.end()));
  nlohmann::json latency;
  for (std::size_t i = 0; i < rt::Pipeline::kLatencySeries; ++i) {
    const auto series = static_cast<rt::Pipeline::Latency>(i);
    latency[rt::Pipeline::latency_name(series)] = latency_json(pipeline_->latency(series));
  }
  // How the answers' send times were taken: the kernel's stamp, or the clock after sendto.
  latency["answers_send_stamped"] = pipeline_->stamped_answers();
  j["latency"] = latency;
  return j.dump(2);
}

std::string Daemon::handle(const std::string& request) {
  if (request == "ping") {
    return "pong";
  }
  if (request == "status") {
    return status_json();
  }
  const auto ask = [this](rt::LoopRequest r, const char* what) {
    return pipeline_->request(r) ? std::string("ok: ") + what
                                 : std::string("error: request queue full, try again");
  };
  if (request == "stop") {
    return ask(rt::LoopRequest::kStop, "motion stopped");
  }
  if (request == "track" || request == "track plain" || request == "track no-encoder") {
    rt::ControlRequest r;
    r.kind = rt::LoopRequest::kTrack;
    r.feed_forward = request != "track plain";
    r.use_encoder = request == "track";
    const char* how = !r.feed_forward ? " (no velocity feed-forward)"
                      : cfg_.controller.conveyor_encoder.signal.empty() ? ""
                      : r.use_encoder ? " (the conveyor encoder's velocity fed forward)"
                                      : " (the estimated velocity fed forward, not the encoder's)";
    return pipeline_->request(r) ? std::string("ok: tracking") + how
                                 : std::string("error: request queue full, try again");
  }
  if (request == "position") {
    return ask(rt::LoopRequest::kPosition, "positioning");
  }
  if (request == "train" || request == "train force") {
    return start_training(request == "train force");
  }
  if (request == "training") {
    return training_status_.dump(2);
  }
  if (request == "model" || request.rfind("model ", 0) == 0) {
    return model_request(request);
  }
  if (request == "shutdown") {
    shutdown_requested_ = true;
    return "ok: shutting down";
  }
  return "error: unknown request '" + request +
         "' (ping, status, stop, track, track plain, position, train, train force, training, "
         "model, model accept SIGNAL, model reteach SIGNAL, shutdown)";
}

std::string Daemon::variant_name(std::uint32_t variant) const {
  return model_variant_name(
      static_cast<std::uint8_t>(variant),
      model_ ? std::span<const std::string>(model_->signals) : std::span<const std::string>());
}

void Daemon::log_events() {
  const auto invalid_tags = [this](std::uint64_t mask) {
    std::string names;
    for (std::size_t i = 0; i < cfg_.robot.input_tags.size(); ++i) {
      if ((mask >> i) & 1U) {
        names += (names.empty() ? "" : ", ") + cfg_.robot.input_tags[i];
      }
    }
    return names.empty() ? std::string("none") : names;
  };
  rt::RtEvent e;
  while (pipeline_->pop_event(e)) {
    nlohmann::json h = {{"ipoc", e.value}, {"t_ns", e.at_ns}};
    switch (e.kind) {
      case rt::RtEvent::Kind::kModelSwitch:
        std::cerr << "mposd: IPOC " << e.value << ": switched to model " << variant_name(e.code)
                  << "\n";
        h["event"] = "model_switch";
        h["variant"] = variant_name(e.code);
        h["invalid_mask"] = e.mask;
        break;
      case rt::RtEvent::Kind::kFault: {
        const auto code = static_cast<rt::FaultCode>(e.code);
        telemetry::FaultRecord f;
        f.t_ns = e.at_ns;
        f.ipoc = e.value;
        f.code = e.code;
        f.detail = e.detail_index;
        f.text = "fault " + fault_text(code, e.detail_index, fault_context());
        telemetry_->publish(f);
        std::cerr << "mposd: IPOC " << e.value << ": " << f.text << "\n";
        h["event"] = "fault";
        h["fault"] = rt::to_string(code);
        h["text"] = f.text;
        if (code == rt::FaultCode::kUnobservable) {
          h["dof"] = std::string(dof_name(static_cast<Dof>(e.detail_index)));
        } else {
          h["detail"] = e.detail_index;
        }
        break;
      }
      case rt::RtEvent::Kind::kMalformed:
        log_throttle_.event(LogThrottle::kMalformed, e.at_ns,
                            std::string("malformed robot datagram: ") + e.detail,
                            "malformed robot datagrams");
        continue;
      case rt::RtEvent::Kind::kSendFailed:
        log_throttle_.event(LogThrottle::kSendFailed, e.at_ns,
                            "answer to IPOC " + std::to_string(e.value) + " not sent: " + e.detail,
                            "answers not sent");
        continue;
      case rt::RtEvent::Kind::kBadValue:
        log_throttle_.event(LogThrottle::kBadValue, e.at_ns,
                            "IPOC " + std::to_string(e.value) + ": a value in the robot's packet " +
                                "is not a number (" + e.detail + "; input tags " +
                                invalid_tags(e.mask) + "): only it is dropped",
                            "robot packets with an unusable value");
        continue;
      case rt::RtEvent::Kind::kState: {
        const auto state = static_cast<rt::LoopState>(e.code);
        std::cerr << "mposd: IPOC " << e.value << ": " << rt::to_string(state) << "\n";
        h["event"] = "state";
        h["state"] = rt::to_string(state);
        break;
      }
      default:
        std::cerr << "mposd: " << event_name(e.kind) << ": " << e.detail;
        if (e.value != 0) {
          std::cerr << " (" << e.value << ")";
        }
        std::cerr << "\n";
        continue;
    }
    remember(std::move(h));
  }
  log_throttle_.flush(monotonic_ns());
}

FaultContext Daemon::fault_context() const {
  return {pipeline_->link_counters().period_ns.load(), cfg_.robot.cycle_ms};
}

void Daemon::tend_watchdog(std::int64_t now_ns) {
  if (systemd_.watchdog_ns() <= 0 || now_ns < next_watchdog_ns_) {
    return;
  }
  next_watchdog_ns_ = now_ns + systemd_.watchdog_ns() / 2;
  const char* stalled = progress_.stalled(pipeline_->progress());
  if (stalled != nullptr) {
    if (stalled_thread_ == nullptr) {
      std::cerr << "mposd: the " << stalled << " RT thread made no progress in "
                << systemd_.watchdog_ns() / 2'000'000
                << " ms: systemd's watchdog is no longer fed and will restart mposd\n";
    }
    stalled_thread_ = stalled;
    return;
  }
  if (stalled_thread_ != nullptr) {
    std::cerr << "mposd: the " << stalled_thread_ << " RT thread runs again\n";
    stalled_thread_ = nullptr;
  }
  if (!systemd_.notify("WATCHDOG=1")) {
    log_throttle_.event(LogThrottle::kNotifyFailed, now_ns,
                        "systemd's watchdog not fed: " + systemd_.last_error(),
                        "watchdog notifications failed");
  }
}

int Daemon::run(const std::atomic<bool>& stop) {
  pipeline_->start();
  // The RT threads were created with SIGTERM and SIGINT blocked (main blocks them first); only
  // this thread takes them.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  for (const rt::PipelineThread t : rt::kPipelineThreads) {
    std::cerr << "mposd: thread " << rt::to_string(t) << ":\n" << pipeline_->report(t).to_string();
  }
  std::cerr << "mposd: answering the robot on " << link_->local().to_string() << ", control at "
            << control_->path() << "\n";
  // Ready only now: every RT thread runs (start() returned) and the socket answers.
  if (!systemd_.notify("READY=1\nSTATUS=answering the robot on " + link_->local().to_string())) {
    std::cerr << "mposd: cannot tell systemd it is ready: " << systemd_.last_error() << "\n";
  }
  if (systemd_.watchdog_ns() > 0) {
    std::cerr << "mposd: feeding systemd's watchdog every " << systemd_.watchdog_ns() / 2'000'000
              << " ms while the RT threads make progress\n";
    if (systemd_.watchdog_ns() / 2 < std::int64_t{cfg_.robot.cycle_ms} * 20'000'000) {
      std::cerr << "mposd: warning: the watchdog is fed every fewer than 20 robot cycles "
                   "(WatchdogSec under 40); an RT thread may look stalled when it is not\n";
    }
  }
  while (!stop.load() && !shutdown_requested_) {
    // A short wait: the loop also collects the training trace and answers a lost signal mask.
    // serve() never blocks on a client (each has a deadline), so this work stays on time.
    control_->serve(10, [this](const std::string& r) { return handle(r); });
    log_events();
    drain_trace_rows();
    poll_training();
    poll_signal_mask();
    sources_->service(monotonic_ns());
    if (handshake_) {
      handshake_->service(monotonic_ns());
    }
    publish_telemetry();
    tend_watchdog(monotonic_ns());
  }
  systemd_.notify("STOPPING=1");
  // The robot gets zero corrections (relative) or the held offset (absolute) until it stops.
  pipeline_->request(rt::LoopRequest::kStop);
  const std::int64_t until = monotonic_ns() + std::int64_t{kShutdownGraceMs} * 1'000'000;
  while (pipeline_->link_connected() && monotonic_ns() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pipeline_->stop();
  log_events();
  const rt::LinkCounters& c = pipeline_->link_counters();
  std::cerr << "mposd: stopped after " << c.answers.load() << " answers (" << c.late.load()
            << " late, " << c.lost.load() << " lost, " << c.malformed.load() << " malformed, "
            << c.foreign.load() << " foreign)\n";
  sources_->stop();
  if (handshake_) {
    handshake_->stop();
  }
  if (const udp::UdpSignalSource* udp = sources_->udp()) {
    const udp::StreamCounters& u = udp->counters();
    std::cerr << "mposd: UDP stream: " << u.datagrams.load() << " datagrams (" << u.lost.load()
              << " lost, " << u.stale.load() << " stale, " << u.malformed.load() << " malformed, "
              << u.foreign.load() << " foreign)\n";
  }
  return 0;
}

}  // namespace mpos::daemon
