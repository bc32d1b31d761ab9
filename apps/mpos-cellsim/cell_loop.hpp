#pragma once
// The simulated KUKA controller and its cell, run by one dedicated cycle thread. This is the
// cycle that calls the pieces, each in a file of its own:
//   rsi_judge.hpp      the robot side of RSI: matching answers, late/lost, HOLDON, Delay.D
//   robot_program.hpp  RSI on/off, `home`, `program position`, the request tag
//   cell_network.hpp   the controller's sockets and the `net` faults on the way to mposd
//   sensor_sender.hpp  the sensors' readings into <Rob> tags, the MPSG stream or CAN frames
//
// Every --cycle-ms, on an absolute clock_nanosleep schedule, the thread
//   1. takes the <Sen> answers waiting on its socket and judges the previous packet
//      (rsi_judge.hpp); a taken answer's flags may finish the program, too many late packets
//      in a row stop RSI;
//   2. applies queued control commands (part, fault, net, home, teach, program);
//   3. lets the robot program switch RSI on after a pause (a new session);
//   4. advances the plant one cycle with the held correction and samples the sensors;
//   5. sends the next <Rob> packet (unless RSI is off) through the faulty network;
//   6. publishes a status snapshot and the CSV row.
// Between cycles it sends held-back packets, `net flood` datagrams and (--sensors udp) MPSG
// datagrams (--sensors can: CAN frames) as they fall due.
//
// The control side never blocks this thread: commands and snapshots are handed over under
// mutexes that the cycle thread only ever try_locks (a busy lock postpones the hand-over by a
// cycle).

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cell_network.hpp"
#include "cellsim_types.hpp"
#include "commands.hpp"
#include "mpos/net/udp_socket.hpp"
#include "mpos/sim/simulated_cell.hpp"
#include "rob_packet.hpp"
#include "robot_program.hpp"
#include "rsi_judge.hpp"
#include "sensor_sender.hpp"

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
  net::Endpoint local_endpoint() const { return network_.local(); }

 private:
  void run();
  void cycle(std::int64_t scheduled);
  void close_previous(std::int64_t scheduled);  // judges the previous packet, ends its CSV row
  void apply_commands();
  void apply(const Command& c);
  void home(bool program, double timeout_s);
  void stop_rsi(const char* why);
  void send_packet(std::int64_t scheduled);
  void publish(bool wait = false);  // wait: block for the locks (only at exit)
  void event(std::string line);

  // Members are grouped by alignment (Eigen's 16-byte types first, flags last) to keep the
  // padding down; config_ comes first so that it is checked before anything is built from it.
  // "cycle" marks state only the cycle thread touches, "shared" what the control side reads.
  CellSimConfig config_;
  CsvRow pending_row_;                        // cycle: this cycle's row, completed next cycle
  sim::SimulatedCell cell_;                   // cycle
  PoseVector conveyor_ = PoseVector::Zero();  // the part's speed, mm/s (cycle)
  Snapshot shared_snapshot_;                  // shared, under snapshot_mutex_

  std::vector<std::string> sensor_names_;
  std::int64_t cycle_ns_;
  double dt_;
  std::vector<std::string> events_out_;  // cycle: the pieces log here
  Counters counters_;                    // cycle: the pieces count here
  std::vector<std::string> rsi_tags_;    // kRsi: the sensor tags, then the encoder's
  RobPacketWriter writer_;
  RsiJudge judge_;        // cycle
  RobotProgram program_;  // cycle
  CellNetwork network_;   // cycle
  SensorSender sensors_;  // cycle

  // Cycle-thread state.
  std::vector<double> rsi_values_;  // the values for rsi_tags_ (with an encoder)
  double encoder_mm_ = 0.0;         // the conveyor's travel along X since start
  std::array<std::uint64_t, kMaxCellSensors> fault_since_{};
  std::uint64_t cycle_count_ = 0;  // cycles run so far
  std::uint64_t ipoc_ = 0;         // of the current cycle
  std::int64_t start_ns_ = 0;
  std::uint64_t applied_seq_ = 0;
  std::vector<Command> commands_in_;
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

  bool has_pending_row_ = false;  // cycle
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
};

}  // namespace mpos::cellsim
