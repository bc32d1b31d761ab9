#pragma once
// The cell simulator's control requests, one text line each (see main.cpp's help):
//   status | part DX DY DZ DA DB DC | conveyor VX [VY VZ] | fault SENSOR dead|freeze|nan|ok |
//   zero SENSOR MM |
//   net lose N |
//   net delay MS N | net dup N | net reorder N DEPTH | net stray IPOC_OFFSET [same|other] |
//   net flood garbage|rob|foreign EVERY_MS N | can error N | can busoff MS | home | teach |
//   program position [TIMEOUT_S] | wait [TIMEOUT_S] | quit

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/sim/simulated_cell.hpp"

namespace mpos::cellsim {

enum class CommandKind {
  kStatus,
  kPart,
  kFault,
  kZero,      // a sensor replaced by one whose zero differs by `value` mm
  kConveyor,  // the part moves on at `part` (X, Y, Z in mm/s) from now on
  kNetLose,
  kNetDelay,
  kNetDuplicate,  // the next `count` packets go out twice
  kNetReorder,    // the next `count` packets each held back 0..`depth` cycles, at random
  kNetStray,      // one copy of the next packet with IPOC + `ipoc_offset`
  kNetFlood,      // `count` datagrams of `flood` every `delay_ms`
  kCanError,      // --sensors can: an error frame in place of the next `count` periods' data
  kCanBusOff,     // --sensors can: bus-off for `delay_ms`
  kHome,
  kTeach,
  kProgramPosition,
  kWait,
  kQuit,
};

inline constexpr double kDefaultProgramTimeoutS = 30.0;
inline constexpr double kDefaultWaitTimeoutS = 60.0;

enum class FloodKind {
  kGarbage,  // datagrams that are not RSI, from another port of the controller's address
  kRob,      // <Rob> packets repeating one IPOC, from another port of its address
  kForeign,  // <Rob> packets from another address (127.0.0.2)
};

struct Command {
  CommandKind kind = CommandKind::kStatus;
  PoseVector part = PoseVector::Zero();  // kPart: mm, deg; kConveyor: mm/s
  std::size_t sensor = 0;                // kFault: index into the sensor names
  sim::SensorFault fault = sim::SensorFault::kNone;
  int count = 0;     // kNetLose, kNetDelay, kNetDuplicate, kNetReorder, kNetFlood, kCanError
  int delay_ms = 0;  // kNetDelay, kCanBusOff; kNetFlood: the interval
  int depth = 0;     // kNetReorder: cycles
  std::int64_t ipoc_offset = 0;  // kNetStray
  bool same_port = false;        // kNetStray: from the controller's own port
  FloodKind flood = FloodKind::kGarbage;
  double timeout_s = 0;   // kProgramPosition, kWait
  double value = 0.0;     // kZero: mm
  std::uint64_t seq = 0;  // set when queued for the cycle thread
};

// Whitespace-separated words.
std::vector<std::string> split_words(std::string_view line);

// Parses one request. Throws std::invalid_argument with a message meant for the client, e.g.
// "fault: unknown sensor 's9' (have s1, s2, s3, s4)".
Command parse_command(std::string_view line, std::span<const std::string> sensor_names);

}  // namespace mpos::cellsim
