#pragma once
// A handshake on the fake backend, wired as the gpio-sim chip of the device tests: gpiochip0
// has the five handshake lines and three unnamed ones, gpiochip1 some unrelated lines.

#include <memory>
#include <utility>

#include "fake_gpio_backend.hpp"
#include "mpos/gpiod/gpio_handshake.hpp"

namespace mpos::gpiod::test {

inline constexpr std::int64_t kMs = 1'000'000;

inline GpioHandshakeConfig all_lines_config() {
  GpioHandshakeConfig config;
  config.line(HandshakeLine::kRequest).name = "mpos-request";
  config.line(HandshakeLine::kDone).name = "mpos-done";
  config.line(HandshakeLine::kFault).name = "mpos-fault";
  config.line(HandshakeLine::kInTolerance).name = "mpos-in-tolerance";
  config.line(HandshakeLine::kCameraTrigger).name = "mpos-camera-trigger";
  return config;
}

struct FakeHandshake {
  explicit FakeHandshake(GpioHandshakeConfig config = all_lines_config()) {
    auto backend = std::make_unique<FakeGpioBackend>();
    backend->add_chip("gpiochip0", {"mpos-request", "mpos-done", "mpos-fault", "mpos-in-tolerance",
                                    "mpos-camera-trigger", "", "", ""});
    backend->add_chip("gpiochip1", {"led0", "button0"});
    fake = backend.get();
    io = std::make_unique<GpioHandshake>(std::move(config), std::move(backend));
  }

  LineLevel request() {
    LineLevel level;
    if (!io->read(HandshakeLine::kRequest, level)) {
      throw std::logic_error("request line could not be read");
    }
    return level;
  }

  FakeGpioBackend* fake = nullptr;  // owned by io
  std::unique_ptr<GpioHandshake> io;
};

}  // namespace mpos::gpiod::test
