#pragma once
// mposd assembled from its configuration: the RSI link, the signal sources, the RT pipeline,
// the active model and the control socket, and the non-RT main loop that serves requests, logs
// the RT side's events and shuts down cleanly.

#include <atomic>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "control_socket.hpp"
#include "control_trace.hpp"
#include "daemon_config.hpp"
#include "fault_text.hpp"
#include "log_throttle.hpp"
#include "mpos/gpiod/gpio_handshake.hpp"
#include "mpos/gpiod/libgpiod_backend.hpp"
#include "mpos/rsi/udp_rsi_link.hpp"
#include "mpos/rt/pipeline.hpp"
#include "progress_watch.hpp"
#include "signal_sources.hpp"
#include "systemd_notifier.hpp"
#include "telemetry_bridge.hpp"
#include "training_session.hpp"

namespace mpos::daemon {

class Daemon {
 public:
  // Builds everything; throws with a message naming what failed (a port in use, a model that
  // does not fit the configuration, a required RT step that failed, …).
  explicit Daemon(config::DaemonConfig cfg);
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon();

  // Runs until `stop` becomes true (SIGTERM/SIGINT) or a shutdown request; then answers the
  // robot with zero corrections until it stops sending (at most shutdown_grace_ms) and returns.
  int run(const std::atomic<bool>& stop);

  // A control request ("status", "stop", "track", "position", "train", "train force",
  // "training", "model", "model accept SIGNAL", "model reteach SIGNAL", "shutdown", "ping")
  // → reply.
  std::string handle(const std::string& request);

  std::string status_json();
  rt::Pipeline& pipeline() { return *pipeline_; }
  net::Endpoint robot_endpoint() const { return link_->local(); }

 private:
  void log_events();
  void load_model(const std::string& path);
  // Makes `model` the active one, with its drop models solved from `trace` when there is one.
  void activate(const Model& model, const std::string& path, std::optional<Trace> trace,
                std::vector<ModelVariantSolution> without);
  std::string start_training(bool force);
  void poll_training();
  void finish_training();
  // Once per positioning or tracking, at its first row with every model signal valid: a warning
  // (log and history) naming each signal outside the interval in which the training saw it
  // linear (paper 5.2).
  void check_linear_range(const rt::TrainingSample& row);
  // Hands the RT side's trace rows on: a training's to the session, the others to the control
  // trace (daemon_model_changes.cpp).
  void drain_trace_rows();
  // "model", "model accept SIGNAL", "model reteach SIGNAL".
  std::string model_request(const std::string& request);
  std::string accept_added_signal(const std::string& signal);
  // The added signal's row of the J a model with it would have now (null until every DOF moved).
  nlohmann::json offered_weights(const std::string& signal) const;
  std::string start_reteach(const std::string& signal);
  void finish_reteach();
  // The model's trace with an added signal's column predicted (poses corrected as the model's
  // solve corrected them).
  Trace predicted_trace(const AddedSignalEstimate& e) const;
  // Writes `trace` and the model solved from it as the active model was solved, beside the
  // training's files ("trace-<time>-<suffix>.csv", "model-…json").
  // `added`: a signal the new model has beyond the active one's.
  TrainingOutcome write_model_change(Trace trace, const std::string& suffix,
                                     const std::string& added = "");
  // The active model's solve options for a trace of it: its signals (and `added`) and DOFs.
  SolveOptions options_for(const Trace& trace, const std::string& added) const;
  // Activates a model made without a training, if its solve is acceptable (else throws).
  void adopt_model_change(TrainingOutcome& out, const std::string& what);
  // Two or more signals invalid at once: solve J without them from the trace and swap it in.
  void poll_signal_mask();
  nlohmann::json model_json() const;
  void publish_telemetry();
  // The one status record: the `status` reply and the DDS Status are both made from it.
  telemetry::StatusRecord status_record();
  std::string variant_name(std::uint32_t variant) const;  // hal/model_variant.hpp's name
  FaultContext fault_context() const;
  // Feeds systemd's watchdog, at half its timeout, while the RT threads make progress.
  void tend_watchdog(std::int64_t now_ns);

  config::DaemonConfig cfg_;
  rt::RtReport process_report_;
  std::unique_ptr<rsi::UdpRsiLink> link_;
  rt::AcquisitionStage acquisition_;
  std::unique_ptr<rt::Pipeline> pipeline_;
  std::unique_ptr<rt::RsiTagSource> rsi_tags_;
  std::unique_ptr<SignalSources> sources_;
  std::unique_ptr<gpiod::GpioHandshake> handshake_;  // handshake.source: gpio
  std::unique_ptr<ControlSocket> control_;
  std::string model_path_;
  std::uint64_t model_version_ = 0;
  std::unique_ptr<rt::ActiveModel> active_;  // what the RT side was last given (~200 KB)
  std::optional<Model> model_;
  std::optional<Trace> trace_;                 // the active model's trace, for re-solves
  std::vector<ModelVariantSolution> without_;  // single-signal drops
  std::optional<ModelVariantSolution> mask_solution_;
  std::unique_ptr<TrainingSession> training_;
  ControlTrace control_trace_;
  bool range_checked_ = false;  // this motion's start was checked against the linear ranges
  AddedSignalCriteria added_criteria_;
  std::uint64_t trainings_done_ = 0;
  std::uint64_t training_requested_at_ = 0;
  std::uint64_t training_drops_at_start_ = 0;  // the trace ring's drops before this training  //
                                               // the newest command's sequence when it was asked
  nlohmann::json training_status_ = {{"state", "none"}};
  std::unique_ptr<TelemetryBridge> telemetry_;
  std::array<rt::LatencySnapshot, rt::Pipeline::kLatencySeries>
      latency_before_{};  // for statistics per period
  std::int64_t latency_before_ns_ = 0;
  std::deque<nlohmann::json> history_;  // recent model switches and faults, with their IPOC
  void remember(nlohmann::json event);  // into history_, the oldest going past 64
  LogThrottle log_throttle_;
  bool shutdown_requested_ = false;
  SystemdNotifier systemd_ = SystemdNotifier::from_environment();
  ProgressWatch progress_;
  std::int64_t next_watchdog_ns_ = 0;
  const char* stalled_thread_ = nullptr;  // the RT thread that stopped, while it is stopped
};

}  // namespace mpos::daemon
