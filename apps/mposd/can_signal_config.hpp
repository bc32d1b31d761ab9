#pragma once
// The keys of a signal with `source: can` (drivers/socketcan/README.md lists them with units).

#include "daemon_config.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

// Every key only a CAN signal may have.
inline constexpr std::initializer_list<const char*> kCanSignalKeys = {
    "interface",  "id",     "extended", "fd",     "byte", "bytes",
    "byte_order", "signed", "scale",    "offset", "unit", "request"};

// Reads them from `r` (a signal's map). Throws FileError naming the key and the line.
void read_can_signal(const MapReader& r, CanSignalConfig& out);

// Fails on the first CAN key in `r` (a signal that is not `source: can`).
void refuse_can_keys(const MapReader& r);

}  // namespace mpos::config
