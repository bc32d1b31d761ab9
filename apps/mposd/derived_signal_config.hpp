#pragma once
// The keys of a signal with `source: derived` (README.md "mposd", board/config/mposd.example.yaml):
// `op` (difference, mean, line_offset, line_angle), `inputs` (signal names) and, for the line
// ops, `positions` (mm along the line, one per input). Inputs may be any signals, derived ones
// too, in any order in the list; a cycle is an error.

#include "daemon_config.hpp"
#include "mpos/rt/derived_signals.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

// Every key only a derived signal may have.
inline constexpr std::initializer_list<const char*> kDerivedSignalKeys = {"op", "inputs",
                                                                          "positions"};
// Keys of a measured signal that a derived one must not have: its validity is its inputs'.
inline constexpr std::initializer_list<const char*> kMeasuredSignalKeys = {"timeout_ms",
                                                                           "max_jump"};

// Reads the derived keys of one signal (`r`, its map) into `s.derived`; the input names are
// resolved later, when every signal is known. Throws FileError naming the signal's key.
void read_derived_signal(const MapReader& r, SignalConfig& s);

// Once all signals are read (`top`: the file's map): every input names a configured signal and
// no derived signal depends on itself. Fills each derived signal's input_of and
// cfg.derived_order (inputs before the signals that read them).
void resolve_derived_signals(const MapReader& top, DaemonConfig& cfg);

// The RT evaluation of cfg's derived signals (slot = index in cfg.signals), in derived_order.
rt::DerivedSignals make_derived_signals(const DaemonConfig& cfg);

}  // namespace mpos::config
