#pragma once
// The top-level `handshake:` section: which carrier the robot handshake uses, RSI tags (the
// default, robot.request_tag, done_tag, fault_tag) or GPIO lines (drivers/gpiod/README.md).

#include "daemon_config.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

// Reads `handshake:` into cfg.handshake, after `robot:` (a GPIO handshake refuses robot's
// handshake tags, naming both places). Throws FileError naming the key and the line.
void read_handshake(const MapReader& top, DaemonConfig& cfg);

}  // namespace mpos::config
