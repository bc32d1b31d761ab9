#pragma once
// The configuration of mposd, read from a YAML file. board/config/mposd.example.yaml documents
// every key with its unit and default; this struct holds the same defaults.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mpos/gpiod/gpio_handshake.hpp"
#include "mpos/hal/dof.hpp"
#include "mpos/rt/derived_signals.hpp"
#include "mpos/socketcan/can_signal.hpp"
#include "mpos/v4l2/camera_config.hpp"

namespace mpos::config {

struct ThreadConfig {
  int priority = 0;  // SCHED_FIFO 1..99; 0 keeps the normal scheduler
  int cpu = -1;      // -1: no pinning
};

struct RtConfig {
  bool require_rt = false;  // true: a failed RT set-up step is fatal
  bool lock_memory = true;
  bool cpu_dma_latency = true;
  int stack_prefault_kib = 256;
  ThreadConfig rsi{90, -1};
  ThreadConfig compute{85, -1};
  ThreadConfig acquisition{80, -1};
};

enum class CorrectionMode { kRelative, kAbsolute };

struct RobotConfig {
  std::string listen_address = "0.0.0.0";
  int listen_port = 49152;
  std::string robot_address = "127.0.0.1";  // only packets from this address are answered
  // The controller's UDP source port; 0 learns it from the first packets of each RSI session.
  // Any other port on the robot's address is foreign.
  int robot_port = 0;
  int cycle_ms = 12;                   // 4 (KRC4 IPO_FAST) or 12 (KRC2 / IPO)
  std::string sensor_type = "ImFree";  // <Sen Type="…">, as in the robot's RSI config
  CorrectionMode mode = CorrectionMode::kRelative;
  int silence_cycles = 10;  // the robot is gone after this many cycles without a packet
  // How long after a packet's receipt its answer may wait for the command computed from that
  // packet's own values, µs (0: answer at once with the previous packet's command).
  int answer_budget_us = 400;
  std::vector<Dof> dofs{Dof::X, Dof::Y, Dof::Z};  // RKorr components mposd drives
  std::vector<std::string> input_tags;  // RSI tags read from <Rob> (signals refer to them)
  std::string status_tag;               // output tags written in <Sen>; empty: not sent
  std::string done_tag;
  std::string fault_tag;
  std::string request_tag;  // input tag: the robot program's request flag; empty: none
  // Must match HOLDON of the RKorr RECEIVE element in the robot's RSI Ethernet config: what the
  // controller does with a late answer (false: resets the value; true: repeats the last one).
  bool holdon = false;
};

// kDerived: computed from other signals (derived_signal_config.hpp), not measured.
enum class SourceKind { kRsiTag, kUdpStream, kReplay, kCan, kCamera, kDerived };

// A derived signal (source: derived): its op over the named inputs, evaluated in the compute
// thread (rt/stages derived_signals.hpp).
struct DerivedSignalConfig {
  rt::DerivedOp op = rt::DerivedOp::kDifference;
  std::vector<std::string> inputs;    // signal names, as configured
  std::vector<std::size_t> input_of;  // their indices in DaemonConfig::signals
  std::vector<double> positions;      // mm along the line, one per input (line ops only)
};

// A signal in a CAN frame (source: can): the interface, the field's layout, and an optional
// request frame for a sensor that answers only when asked.
struct CanSignalConfig {
  std::string interface;  // can0, vcan0
  socketcan::CanSignalLayout layout;
  bool fd = false;  // the frame is CAN FD (the interface must be in CAN FD mode)
  std::string unit;
  bool has_request = false;
  socketcan::CanMessage request;  // id, length and data of the request frame
  double request_period_ms = 0.0;
};

// A signal measured on a camera image (source: camera): which value of which feature of which
// camera. Its scale and offset live in that feature's v4l2::SignalOutput, where the driver
// applies them.
struct CameraSignalConfig {
  std::size_t camera = 0;   // index in DaemonConfig::cameras
  std::size_t feature = 0;  // index in that camera's features
  std::size_t output = 0;   // blob: 0 x, 1 y; edge: 0 position; gap: 0 width, 1 centre
  std::string unit;
};

struct SignalConfig {
  std::string name;
  SourceKind source = SourceKind::kRsiTag;
  std::string tag;              // kRsiTag: the RSI tag, e.g. "AK.A1" or "DiL"
  int channel = 0;              // kUdpStream: index of the value in the datagram
  std::string column;           // kReplay: the trace's signal name (default: name)
  CanSignalConfig can;          // kCan
  CameraSignalConfig camera;    // kCamera
  DerivedSignalConfig derived;  // kDerived
  // false: measured (and recorded in the training and control traces, shown in telemetry) but
  // not a model signal: the training's solve leaves it out. For the raw inputs of a derived
  // signal that the model should see only through it.
  bool model = true;
  std::string where;  // "mposd.yaml:42:5: signals[3] 'd4'": where it was configured
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double timeout_ms = 100.0;                                  // older is invalid
  double max_jump = std::numeric_limits<double>::infinity();  // per sample; larger is invalid
};

// A sender the UDP stream accepts datagrams from.
struct UdpSender {
  std::string address;  // dotted IPv4
  int port = 0;         // 0: any port of that address
};

struct UdpStreamConfig {
  std::string listen_address = "127.0.0.1";
  int port = 49200;
  // Datagrams from anyone else are dropped and counted (foreign). Must be given when
  // listen_address is not a loopback address and a signal uses the stream.
  std::vector<UdpSender> senders{{"127.0.0.1", 0}};
};

struct ReplayConfig {
  std::string trace;  // an mpos-trace v1 file
  bool loop = true;
};

enum class ControllerKind { kPredictive, kProportional };

struct ControllerConfig {
  ControllerKind kind = ControllerKind::kPredictive;
  double kp = 0.2;               // the paper's proportional gain
  double gain = 0.6;             // the predictive controller's gain
  int delay_cycles = 3;          // robot dead time until a training has measured it
  double lag_ms = 16.0;          // robot lag until a training has measured it
  double max_speed_mm_s = 10.0;  // the controller never commands faster than this
  double max_speed_deg_s = 1.0;
  // The DOFs a tracked part moves along (a conveyor's direction): `mpos track` feeds the part's
  // velocity forward on these only. Empty: nothing is fed forward.
  std::vector<Dof> conveyor_dofs;
  // One-side approach of positioning (rt/…/one_side_approach.hpp): per listed DOF the direction
  // its last motion goes in (+1 or −1), so the robot's play is taken up on the same flank every
  // time; and how far past the target that last leg starts (at least twice the play the
  // training measured is used). Empty: positioning ends from wherever the part lay.
  // A conveyor encoder: the signal that reads the conveyor's travel (a `model: false` signal)
  // and the part's motion in X, Y, Z (mm) per unit of it. `mpos track` then feeds its velocity
  // forward instead of estimating the part's. Empty signal: none.
  struct ConveyorEncoder {
    std::string signal;
    std::array<double, 3> direction{};
  } conveyor_encoder;
  std::vector<std::pair<Dof, int>> approach;
  double approach_overshoot_mm = 0.3;
  double approach_overshoot_deg = 0.03;
};

// Safety limits, checked after the controller: a violation stops motion and raises a fault.
struct LimitsConfig {
  double max_step_mm = 0.5;  // per cycle
  double max_step_deg = 0.05;
  double max_offset_mm = 10.0;  // total correction from where positioning started
  double max_offset_deg = 2.0;
  double max_rate_mm_s = 25.0;  // correction within any one second
  double max_rate_deg_s = 2.5;
};

// The stop criterion of positioning (paper 4.3) and its time limit.
struct PositioningConfig {
  double tolerance_mm = 0.01;
  double tolerance_deg = 0.001;
  double hold_ms = 120.0;
  double timeout_s = 20.0;
};

// The training motion (paper 4.2) and where its results go.
struct TrainingConfig {
  std::vector<Dof> dofs{Dof::X, Dof::Y, Dof::Z};
  double range_mm = 5.0;
  double range_deg = 0.5;
  double speed_mm_s = 5.0;
  double speed_deg_s = 0.5;
  int settle_cycles = 25;
  int nominal_cycles = 50;
  double min_r2 = 0.99;  // a model below this is not activated unless forced
  std::string directory = "/var/lib/mpos";
};

// Telemetry over Cyclone DDS (telemetry/README.md): domain, interface, per-cycle decimation.
struct TelemetrySettings {
  bool enabled = true;
  int domain_id = 0;
  std::string interface = "lo";  // loopback only unless configured otherwise
  std::string dds_config;        // extra Cyclone DDS XML, applied last
  int cycle_decimation = 1;      // publish every Nth cycle
  std::string daemon_id = "mposd";
  std::string partition;
  int status_period_ms = 1000;  // status and latency statistics
};

struct ControlConfig {
  std::string socket = "/run/mpos/mposd.sock";
  int mode = 0660;  // file permissions of the socket
};

// A camera (cameras[i]) as the driver takes it: every feature's outputs filled from the signals
// that use it, each output's frame index being that signal's position in `signals`.
struct CameraSetup {
  v4l2::CameraConfig config;
  std::string where;  // "mposd.yaml:60:5: cameras[0] 'cam'": where it was configured
};

enum class HandshakeSource { kRsi, kGpio };

// The robot handshake (hal/include/mpos/hal/digital_io.hpp), one carrier at a time: RSI tags
// (robot.request_tag, done_tag, fault_tag) or GPIO lines (drivers/gpiod/README.md).
struct HandshakeConfig {
  HandshakeSource source = HandshakeSource::kRsi;
  gpiod::GpioHandshakeConfig gpio;  // kGpio: the lines, each empty when not used
  std::string where;                // "mposd.yaml:80:3: handshake"; empty when not configured
};

struct DaemonConfig {
  std::string file;  // where it was read from
  RtConfig rt;
  RobotConfig robot;
  double acquisition_hz = 250.0;
  std::vector<SignalConfig> signals;
  std::vector<std::size_t> derived_order;  // the derived signals, inputs before their users
  std::vector<CameraSetup> cameras;
  HandshakeConfig handshake;
  UdpStreamConfig udp_stream;
  ReplayConfig replay;
  std::string model;  // model file (JSON) to activate at start; empty: none
  ControllerConfig controller;
  LimitsConfig limits;
  PositioningConfig positioning;
  TrainingConfig training;
  TelemetrySettings telemetry;
  ControlConfig control;
};

// Throws FileError (file:line:column: reason) for syntax errors, duplicate, unknown or missing
// keys, bad values and inconsistencies (a signal naming an RSI tag that is not an input tag, …),
// and for everything the daemon's start-up would refuse because of the configuration: addresses
// that are not IPv4, RSI tags or a sensor type the RSI link does not accept, a model or replay
// trace that does not load or does not fit, a control socket path that cannot be bound. What it
// cannot know without starting (a port in use, real-time rights) is left to start-up.
DaemonConfig load_daemon_config(const std::string& file);

}  // namespace mpos::config
