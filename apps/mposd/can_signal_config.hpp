#pragma once
// The keys of a signal with `source: can` (drivers/socketcan/README.md lists them with units).

#include "daemon_config.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

// Every key only a CAN signal may have.
inline constexpr std::initializer_list<const char*> kCanSignalKeys = {
    "interface", "id", "extended", "fd", "byte", "bytes", "byte_order", "signed", "request"};

// The keys a CAN signal shares with a camera signal: value = scale · raw + offset, in `unit`.
inline constexpr std::initializer_list<const char*> kScaledSignalKeys = {"scale", "offset", "unit"};

// Reads the CAN keys and the scaled keys from `r` (a signal's map). Throws FileError naming the
// key and the line.
void read_can_signal(const MapReader& r, CanSignalConfig& out);

// Reads the scaled keys; `scale` and `offset` keep their defaults when left out.
void read_scaling(const MapReader& r, double& scale, double& offset, std::string& unit);

}  // namespace mpos::config
