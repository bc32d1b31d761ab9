#pragma once
// For tests: waits for another thread to reach a state, without asserting anything on time;
// the cap only stops a broken test from hanging.

#include <chrono>
#include <thread>

namespace mpos::v4l2::test {

template <typename Condition>
bool wait_for(Condition done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace mpos::v4l2::test
