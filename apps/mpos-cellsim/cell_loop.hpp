#pragma once
// The simulated KUKA controller and its cell, run by one dedicated cycle thread.
//
// Every --cycle-ms, on an absolute clock_nanosleep schedule, the thread
//   1. takes the <Sen> answers waiting on its socket (kernel arrival stamps) and judges the
//      previous packet: an answer is taken when it parses, echoes that packet's IPOC, has the
//      expected Type and arrived before this packet was due; otherwise the packet counts late
//      (Delay.D), and `late_limit` late packets in a row stop RSI;
//   2. applies a taken answer's RKorr to the held correction (relative: added; absolute: it is
//      the correction; a missing RKorr is zero) — or, for a late packet, does what HOLDON says;
//   3. applies queued control commands (part, fault, net, home, program);
//   4. advances the plant one cycle with the held correction and samples the sensors;
//   5. sends the next <Rob> packet (unless RSI is off), as the network faults set it
//      (net_faults.hpp: lost, late, twice, reordered, with a stray copy);
//   6. publishes a status snapshot and the CSV row.
// With --sensors udp it also sends MPSG datagrams at --sensor-hz from the same thread, and
// `net flood` datagrams as they fall due. Every answer taken is judged by the controller's
// own correction limits (robot_monitor.hpp).
//
// The control side never blocks this thread: commands and snapshots are handed over under
// mutexes that the cycle thread only ever try_locks (a busy lock postpones the hand-over by a
// cycle).

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cellsim_types.hpp"
#include "commands.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/rsi/reply_layout.hpp"
#include "mpos/sim/simulated_cell.hpp"
#include "net_faults.hpp"
#include "rob_packet.hpp"
#include "robot_monitor.hpp"

namespace mpos::cellsim {

class CellLoop {
 public:
  // Opens the sockets and builds the cell; throws std::invalid_argument or std::runtime_error
  // with a message for the user.
  explicit CellLoop(const CellSimConfig& config);
  CellLoop(const CellLoop&) = delete;
  CellLoop& operator=(const CellLoop&) = delete;
  ~CellLoop();

  void start();
  void stop();  // joins the cycle thread; safe to call twice

  // Queues a command for the next cycle; returns its sequence number (Snapshot::applied_seq
  // reaches it once applied). Thread-safe.
  std::uint64_t submit(Command command);
  std::uint64_t last_submitted() const { return submitted_.load(); }

  // The latest published snapshot. Thread-safe.
  Snapshot snapshot() const;

  // Moves out the events (one log line each) and CSV rows published since the last call.
  void take_output(std::vector<std::string>& events, std::vector<CsvRow>& rows);

  const std::vector<std::string>& sensor_names() const { return sensor_names_; }
  const CellSimConfig& config() const { return config_; }
  // The cycle thread ended on an exception (it printed why).
  bool failed() const { return failed_.load(); }
  net::Endpoint local_endpoint() const { return socket_.local(); }

 private:
  struct Packet;  // one <Rob> packet of the recent past, by cycle number
  struct Delayed {
    std::int64_t due_ns;  // CLOCK_MONOTONIC
    std::uint64_t cycle;
    std::string bytes;
  };

  void run();
  void cycle(std::int64_t scheduled);
  void drain_answers();
  void judge(Packet& p);
  void apply_commands();
  void apply(const Command& c);
  void begin_home(bool program, double timeout_s);
  void abandon_pending();
  void start_session(std::int64_t scheduled);
  void stop_rsi(const char* why);
  void finish_program(ProgramState state, const char* reason, std::uint64_t ipoc,
                      std::uint64_t cycle, double seconds);
  void send_packet(std::int64_t scheduled);
  void send_delayed(std::int64_t now);
  void send_stray(const RobValues& v, const Stray& stray);
  void send_flood(FloodKind kind);
  void send_sensor_datagram();
  void publish(bool wait = false);  // wait: block for the locks (only at exit)
  void event(std::string line);
  Packet* find_packet(std::uint64_t ipoc);

  // Members are grouped by alignment (Eigen's 16-byte types first, flags last) to keep the
  // padding down; config_ comes first so that it is checked before anything is built from it.
  // "cycle" marks state only the cycle thread touches, "shared" what the control side reads.
  CellSimConfig config_;
  PoseVector held_ = PoseVector::Zero();        // cycle: the correction the controller holds
  PoseVector last_rkorr_ = PoseVector::Zero();  // cycle: the last RKorr taken (for HOLDON)
  PoseVector max_step_ = PoseVector::Zero();    // cycle
  PoseVector max_total_ = PoseVector::Zero();   // cycle
  ProgramInfo program_;                         // cycle
  CsvRow pending_row_;                          // cycle: this cycle's row, completed next cycle
  sim::SimulatedCell cell_;                     // cycle
  Snapshot shared_snapshot_;                    // shared, under snapshot_mutex_

  std::vector<std::string> sensor_names_;
  std::int64_t cycle_ns_;
  double dt_;
  rsi::ReplyLayout layout_;
  RobPacketWriter writer_;
  std::unique_ptr<net::UdpSocket> sensor_socket_;
  net::UdpSocket stray_socket_;    // another port of the controller's address
  net::UdpSocket foreign_socket_;  // another address (127.0.0.2)
  NetFaults net_;
  RobotMonitor monitor_;

  // Cycle-thread state.
  std::vector<Packet> ring_;
  std::deque<Delayed> delayed_;
  std::vector<char> rx_;
  std::vector<double> readings_;
  std::uint64_t cycle_count_ = 0;  // cycles run so far
  std::uint64_t ipoc_ = 0;         // of the current cycle
  std::int64_t cycle_ns_now_ = 0;  // scheduled time of the current cycle
  std::int64_t start_ns_ = 0;
  std::uint64_t session_ = 0;
  const char* why_ = "";
  std::int64_t session_late_ = 0;
  Flags flags_;
  Counters counters_;
  std::int64_t last_latency_ns_ = -1;
  std::int64_t max_latency_ns_ = -1;
  std::array<std::uint64_t, kMaxCellSensors> fault_since_{};
  std::uint64_t program_start_cycle_ = 0;
  std::int64_t program_start_ns_ = 0;     // scheduled time of the first request packet
  std::int64_t program_start_rt_ns_ = 0;  // when it went out (CLOCK_REALTIME)
  std::uint64_t udp_sequence_ = 0;
  std::uint64_t applied_seq_ = 0;
  std::vector<Command> commands_in_;
  std::vector<std::string> events_out_;
  std::vector<CsvRow> rows_out_;

  // Shared with the control side.
  mutable std::mutex snapshot_mutex_;
  std::mutex command_mutex_;
  std::vector<Command> queued_;
  std::atomic<std::uint64_t> submitted_{0};
  std::mutex output_mutex_;
  std::vector<std::string> shared_events_;
  std::vector<CsvRow> shared_rows_;
  std::thread thread_;

  net::UdpSocket socket_;
  int status_index_ = -1;
  int done_index_ = -1;
  int fault_index_ = -1;
  int pause_left_ = 0;            // cycle
  int request_ = 0;               // cycle
  bool sending_ = false;          // cycle
  bool pausing_ = false;          // cycle
  bool stopped_ = false;          // cycle
  bool has_pending_row_ = false;  // cycle
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
};

}  // namespace mpos::cellsim
