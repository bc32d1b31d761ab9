#pragma once
// Derived signals (the paper's evaluation step, Fig. 2): a signal computed from other signals of
// the same frame instead of measured — the difference or mean of distances, the offset or angle
// of a line fitted through several of them. Each is a weighted sum of its inputs (the weights
// fixed at configuration), the angle then atan of it, so one evaluation is a few multiplies: no
// heap, no locks, fixed size. Runs in the compute thread once every source's values (also the
// RSI-tag signals judged there) are in the frame, before Δs is formed.

#include <array>
#include <cstdint>
#include <limits>

#include "mpos/hal/signal_frame.hpp"

namespace mpos::rt {

enum class DerivedOp : std::uint8_t {
  kDifference,  // inputs[0] − inputs[1]
  kMean,        // of 2..N inputs
  kLineOffset,  // least-squares line value = offset + slope·position: the offset (at position 0)
  kLineAngle,   // that line's angle, atan(slope) in degrees (positions and values in mm)
};

const char* to_string(DerivedOp op) noexcept;

inline constexpr std::size_t kMaxDerivedInputs = 8;
inline constexpr std::size_t kMaxDerivedSignals = 16;

struct DerivedSignal {
  DerivedOp op = DerivedOp::kDifference;
  std::uint32_t slot = 0;  // the frame index written
  std::uint32_t inputs = 0;
  std::array<std::uint32_t, kMaxDerivedInputs> input{};   // frame indices read
  std::array<double, kMaxDerivedInputs> position{};       // mm along the line; line ops only
  double min = -std::numeric_limits<double>::infinity();  // outside: kOutOfRange
  double max = std::numeric_limits<double>::infinity();
};

class DerivedSignals {
 public:
  // Not RT. Signals are evaluated in the order added, so an input that is itself derived must
  // have been added first. Throws std::invalid_argument: a slot or input beyond the frame, a
  // slot written twice or read before it is written, an input count the op does not take, line
  // positions that coincide (no line through them).
  void add(const DerivedSignal& signal);

  bool empty() const noexcept { return count_ == 0; }
  std::size_t size() const noexcept { return count_; }
  std::uint64_t mask() const noexcept { return mask_; }  // bit i: slot i is derived

  // Writes every derived slot of `frame` from its inputs. A derived signal is invalid when an
  // input is (with that input's state: why it is missing), not finite, or outside [min, max];
  // its sample time is its oldest input's.
  void evaluate(SignalFrame& frame) const noexcept;

 private:
  struct Compiled {
    DerivedSignal signal;
    std::array<double, kMaxDerivedInputs> weight{};  // value = Σ weight·input (then atan)
    bool angle = false;
  };
  std::array<Compiled, kMaxDerivedSignals> signals_{};
  std::size_t count_ = 0;
  std::uint64_t mask_ = 0;
  std::uint64_t read_ = 0;  // slots some derived signal reads
};

}  // namespace mpos::rt
