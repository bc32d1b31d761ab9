#pragma once
// The top-level `cameras:` list and the signals with `source: camera` that read their features
// (drivers/v4l2/README.md describes the driver; board/config/mposd.sensor-cell.example.yaml
// lists the keys with units and defaults).

#include "daemon_config.hpp"
#include "yaml_reader.hpp"

namespace mpos::config {

// Every key only a camera signal may have (scale, offset and unit it shares with CAN).
inline constexpr std::initializer_list<const char*> kCameraSignalKeys = {"camera", "feature",
                                                                         "output"};

// Reads `cameras:` into cfg.cameras, before the signals that name them. Throws FileError naming
// the key and the line.
void read_cameras(const MapReader& top, DaemonConfig& cfg);

// Reads the camera keys of signal `index` (a signal's map, source: camera) into `s` and routes
// the feature's output to that signal's frame slot. cfg.signals holds the signals before it.
void read_camera_signal(const MapReader& r, std::size_t index, DaemonConfig& cfg, SignalConfig& s);

// After the signals: every camera feeds at least one signal (a camera no signal uses is an
// error: it would hold a device for nothing), and each passes v4l2::validate_camera_config, its
// error placed at the camera or the feature it is about.
void check_cameras(const MapReader& top, const DaemonConfig& cfg);

}  // namespace mpos::config
