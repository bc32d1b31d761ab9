#pragma once
// What the cell simulator is configured with, and what its cycle thread publishes: the status
// snapshot (read by the control socket) and the per-cycle CSV rows. The snapshot and the rows
// are fixed-size values, so handing them over copies them and never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/sim/simulated_cell.hpp"
#include "robot_monitor.hpp"

namespace mpos::cellsim {

inline constexpr std::size_t kMaxCellSensors = 32;

enum class SensorTransport { kRsi, kUdp, kCan };

std::string_view to_string(SensorTransport transport) noexcept;

struct CellSimConfig {
  net::Endpoint mposd;  // where the <Rob> packets go
  int local_port = 0;   // the controller's own UDP port (0: any free one)
  int cycle_ms = 4;     // 4 (IPO_FAST) or 12 (IPO); also the IPOC step
  std::uint64_t first_ipoc = 1000;
  std::uint64_t net_seed = 1;          // for `net reorder`
  std::string sensor_type = "ImFree";  // the <Sen Type> expected (SENTYPE)
  int late_limit = 100;                // consecutive late answers that stop RSI; 0: never stop
  bool relative = true;  // RKorr adds to the held correction; false: it is the correction
  bool holdon = false;   // on a late answer, repeat the last RKorr value (HOLDON=1)
  SensorTransport sensors = SensorTransport::kRsi;
  std::vector<std::string> sensor_tags;  // kRsi: one per sensor, in order
  net::Endpoint udp_target;              // kUdp: where the MPSG datagrams go
  double sensor_hz = 250.0;              // kUdp, kCan: datagrams (frame sets) per second
  std::string can_interface = "vcan0";   // kCan: the bus
  std::uint32_t can_base_id = 0x180;     // kCan: sensor i sends standard id base + i
  bool can_fd = false;                   // kCan: CAN FD frames (the interface needs mtu 72)
  std::string request_tag;               // written in <Rob>; empty: none
  // kRsi: a conveyor encoder's tag after the sensor tags, reading the conveyor's travel along
  // X in mm (0.01 mm steps) since start; empty: none.
  std::string encoder_tag;
  std::string status_tag;  // read from <Sen>; empty: not expected
  std::string done_tag;
  std::string fault_tag;
  int pause_cycles = 15;  // RSI off during `home`
  PoseVector initial_part = PoseVector::Zero();
  bool csv = false;          // produce CSV rows
  bool nan_as_text = false;  // a NaN sensor is sent as "nan" (else its tag is left out)
  int rt_priority = 0;       // SCHED_FIFO priority of the cycle thread; 0: normal
  MonitorLimits limits;      // the controller's own correction limits (0: not checked)
  // The process after a positioning program ends done: a force pushes the tool along this
  // (per DOF −1, 0, +1) across the robot's play; the program's loaded error is judged then.
  PoseVector process_force = PoseVector::Zero();
  sim::SimulatedCellConfig cell;
};

// `config` when it is usable; else throws std::invalid_argument saying what is wrong.
const CellSimConfig& checked(const CellSimConfig& config);

enum class ProgramState { kIdle, kHoming, kPositioning, kDone, kFault, kTimeout };

std::string_view to_string(ProgramState state) noexcept;

// "(x, y, z, a, b, c)" with 4 decimals, for the log.
std::string pose_text(const PoseVector& p);

struct Counters {
  std::uint64_t packets = 0;           // <Rob> packets that went on the wire
  std::uint64_t answers = 0;           // answers taken: right IPOC and Type, on time
  std::uint64_t late = 0;              // packets without a taken answer by the next packet's
                                       // due time (late, lost, wrong Type or never answered)
  std::uint64_t consecutive_late = 0;  // the current run of those
  std::uint64_t missing = 0;           // late packets whose answer never came (so far)
  std::uint64_t late_arrived = 0;      // answers that came after their deadline
  std::uint64_t wrong_ipoc = 0;        // answers echoing no packet that was sent
  std::uint64_t duplicate = 0;         // a second answer to the same packet
  std::uint64_t wrong_type = 0;        // answers with another Type (dropped, as a KRC does)
  std::uint64_t malformed = 0;         // datagrams that do not parse as <Sen>
  std::uint64_t lost = 0;              // packets dropped by `net lose`
  std::uint64_t delayed = 0;           // packets held back by `net delay` or `net reorder`
  std::uint64_t duplicated = 0;        // packets sent twice by `net dup`
  std::uint64_t strays = 0;            // stray copies sent by `net stray`
  std::uint64_t flood = 0;             // datagrams sent by `net flood`
  std::uint64_t udp_datagrams = 0;     // MPSG datagrams sent (--sensors udp)
  std::uint64_t can_frames = 0;        // sensor data frames sent (--sensors can)
  std::uint64_t can_error_frames = 0;  // error frames sent by `can error` and `can busoff`
  std::uint64_t can_unencodable = 0;   // readings not sent: NaN or beyond the frame's field
  std::uint64_t overruns = 0;          // cycles the thread started a whole cycle late
  std::uint64_t send_errors = 0;       // datagrams (or frames) the socket refused to send
};

struct ProgramInfo {
  PoseVector true_error = PoseVector::Zero();  // when it finished
  // After the process force (CellSimConfig::process_force) acted on a done program.
  PoseVector loaded_error = PoseVector::Zero();
  bool loaded = false;
  const char* reason = "";  // static text: why it finished
  double timeout_s = 0.0;
  std::uint64_t started_ipoc = 0;   // the first packet with request = 1
  std::uint64_t finished_ipoc = 0;  // the packet whose answer finished it
  std::uint64_t cycles = 0;         // packets from the first request packet to that one
  double seconds = 0.0;             // first request packet sent → finishing answer arrived
  ProgramState state = ProgramState::kIdle;
  bool finished = false;
};

struct Flags {
  double status = 0.0;
  double done = 0.0;
  double fault = 0.0;
  bool received = false;  // any answer taken yet
};

// Fields by alignment (poses first) to keep the padding down.
struct Snapshot {
  PoseVector reported = PoseVector::Zero();
  PoseVector program = PoseVector::Zero();
  PoseVector tool = PoseVector::Zero();
  PoseVector target = PoseVector::Zero();
  PoseVector part_offset = PoseVector::Zero();
  PoseVector conveyor = PoseVector::Zero();  // the part's speed, mm/s (X, Y, Z)
  PoseVector true_error = PoseVector::Zero();
  PoseVector correction = PoseVector::Zero();  // held
  PoseVector max_step = PoseVector::Zero();    // largest change of the held correction by an answer
  PoseVector max_total = PoseVector::Zero();   // largest |held correction|
  ProgramInfo program_info;
  std::array<double, kMaxCellSensors> sensor_values{};
  std::array<std::uint64_t, kMaxCellSensors> fault_since_ipoc{};  // 0: never changed
  Counters counters;
  MonitorReport monitor;
  Flags flags;                    // from the latest answer taken
  std::uint64_t applied_seq = 0;  // the last control command the cycle thread has applied
  std::uint64_t ipoc = 0;         // of the latest cycle (sent or not)
  std::uint64_t cycles = 0;
  double t = 0.0;  // s since the first cycle
  std::uint64_t session = 0;
  const char* why = "";    // static text
  std::int64_t delay = 0;  // Delay.D: late packets in this session
  std::size_t sensor_count = 0;
  std::int64_t last_latency_ns = -1;
  std::int64_t max_latency_ns = -1;
  std::array<sim::SensorFault, kMaxCellSensors> faults{};
  int pause_left = 0;  // cycles of a `home` pause still to go
  int request = 0;     // as sent in the latest packet
  int lose_left = 0;
  int delay_left = 0;
  int delay_ms = 0;
  int duplicate_left = 0;
  int reorder_left = 0;
  int flood_left = 0;
  int can_errors_left = 0;  // sensor periods `can error` still replaces
  bool can_bus_off = false;
  bool sending = false;  // RSI on
  bool stopped = false;
};

struct CsvRow {
  PoseVector reported = PoseVector::Zero();
  PoseVector tool = PoseVector::Zero();
  PoseVector true_error = PoseVector::Zero();
  PoseVector correction = PoseVector::Zero();  // held when the packet went out
  std::array<double, kMaxCellSensors> sensors{};
  Flags flags;  // from its answer (received = false: none taken)
  std::uint64_t ipoc = 0;
  double t = 0.0;
  std::uint64_t session = 0;
  std::int64_t latency_ns = -1;  // its answer's latency; −1: none
  int request = 0;
  bool sent = false;  // a <Rob> packet went out for this cycle (now or delayed)
  bool late = false;
};

}  // namespace mpos::cellsim
