#pragma once
// The GpioBackend on the libgpiod found at build time (pkg-config libgpiod). Only the 1.x API
// (Debian 12: 1.6) is written so far: gpiod_chip_iter to search, one gpiod_line_request per
// line, gpiod_line_event_read_fd_multiple on the event fd made O_NONBLOCK.
//
// What a 2.x backend must change (libgpiod 2.0 rewrote the API around uAPI v2):
// - No struct gpiod_line, no chip iterator, no gpiod_line_find: scan /dev for chips
//   (gpiod_is_gpiochip_device), gpiod_chip_open each, gpiod_chip_get_line_offset_from_name.
// - A request is gpiod_line_settings (direction, edge detection, output value, active-low,
//   bias, debounce period, event clock) in a gpiod_line_config, plus a gpiod_request_config
//   (consumer), passed to gpiod_chip_request_lines, which returns a gpiod_line_request.
// - Events: a gpiod_edge_event_buffer allocated once at request time (non-RT), filled by
//   gpiod_line_request_read_edge_events (blocks; use the request fd O_NONBLOCK or
//   gpiod_line_request_wait_edge_events with a zero timeout first). Each event has
//   gpiod_edge_event_get_timestamp_ns and global/line sequence numbers, so dropped edges are
//   seen instead of guessed from a full batch.
// - Timestamps: CLOCK_MONOTONIC by default, or REALTIME / HTE per line
//   (gpiod_line_settings_set_event_clock); keep MONOTONIC.
// - Debounce can be the kernel's (gpiod_line_settings_set_debounce_period_us); the handshake's
//   software debounce would then be set to 0 for the request line.
// - Values: gpiod_line_request_set_value / get_value with enum gpiod_line_value.

#include <memory>

#include "mpos/gpiod/gpio_backend.hpp"

namespace mpos::gpiod {

// The backend for the real kernel.
std::unique_ptr<GpioBackend> make_libgpiod_backend();

}  // namespace mpos::gpiod
