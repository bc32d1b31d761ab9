#include "mpos/rt/derived_signals.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mpos::rt {

namespace {

std::uint64_t bit(std::uint32_t slot) { return std::uint64_t{1} << slot; }

void check_input_count(const DerivedSignal& s) {
  const bool pair = s.op == DerivedOp::kDifference;
  if (s.inputs < 2 || s.inputs > kMaxDerivedInputs || (pair && s.inputs != 2)) {
    throw std::invalid_argument(std::string("derived signal ") + to_string(s.op) + " in slot " +
                                std::to_string(s.slot) + " has " + std::to_string(s.inputs) +
                                " inputs; it takes " + (pair ? "2" : "2 to 8"));
  }
}

// The least-squares line through (position_k, value_k): slope = Σ (x_k − x̄)·y_k / Sxx and
// offset = ȳ − slope·x̄, both linear in the values, so their weights are fixed by the positions.
void line_weights(const DerivedSignal& s, std::array<double, kMaxDerivedInputs>& weight) {
  const double n = s.inputs;
  double mean = 0.0;
  for (std::uint32_t k = 0; k < s.inputs; ++k) {
    mean += s.position[k] / n;
    for (std::uint32_t j = 0; j < k; ++j) {
      if (s.position[j] == s.position[k]) {
        throw std::invalid_argument("derived signal in slot " + std::to_string(s.slot) +
                                    ": two inputs at one position");
      }
    }
  }
  double sxx = 0.0;
  for (std::uint32_t k = 0; k < s.inputs; ++k) {
    sxx += (s.position[k] - mean) * (s.position[k] - mean);
  }
  for (std::uint32_t k = 0; k < s.inputs; ++k) {
    const double slope_weight = (s.position[k] - mean) / sxx;
    weight[k] = s.op == DerivedOp::kLineAngle ? slope_weight : 1.0 / n - mean * slope_weight;
  }
}

}  // namespace

const char* to_string(DerivedOp op) noexcept {
  switch (op) {
    case DerivedOp::kDifference:
      return "difference";
    case DerivedOp::kMean:
      return "mean";
    case DerivedOp::kLineOffset:
      return "line_offset";
    case DerivedOp::kLineAngle:
      return "line_angle";
  }
  return "?";
}

void DerivedSignals::add(const DerivedSignal& signal) {
  if (count_ >= kMaxDerivedSignals) {
    throw std::invalid_argument("more than " + std::to_string(kMaxDerivedSignals) +
                                " derived signals");
  }
  check_input_count(signal);
  if (signal.slot >= kMaxSignals || (mask_ & bit(signal.slot)) != 0 ||
      (read_ & bit(signal.slot)) != 0) {
    throw std::invalid_argument("derived signal slot " + std::to_string(signal.slot) +
                                " is beyond the frame, written twice or read before it is written");
  }
  for (std::uint32_t k = 0; k < signal.inputs; ++k) {
    if (signal.input[k] >= kMaxSignals || signal.input[k] == signal.slot) {
      throw std::invalid_argument("derived signal in slot " + std::to_string(signal.slot) +
                                  ": input " + std::to_string(signal.input[k]) +
                                  " is beyond the frame or the signal itself");
    }
  }
  Compiled c;
  c.signal = signal;
  c.angle = signal.op == DerivedOp::kLineAngle;
  switch (signal.op) {
    case DerivedOp::kDifference:
      c.weight[0] = 1.0;
      c.weight[1] = -1.0;
      break;
    case DerivedOp::kMean:
      for (std::uint32_t k = 0; k < signal.inputs; ++k) {
        c.weight[k] = 1.0 / signal.inputs;
      }
      break;
    case DerivedOp::kLineOffset:
    case DerivedOp::kLineAngle:
      line_weights(signal, c.weight);
      break;
  }
  for (std::uint32_t k = 0; k < signal.inputs; ++k) {
    read_ |= bit(signal.input[k]);
  }
  mask_ |= bit(signal.slot);
  signals_[count_++] = c;
}

void DerivedSignals::evaluate(SignalFrame& frame) const noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    const Compiled& c = signals_[i];
    const DerivedSignal& s = c.signal;
    SignalState state = SignalState::kValid;
    std::int64_t oldest = std::numeric_limits<std::int64_t>::max();
    double sum = 0.0;
    for (std::uint32_t k = 0; k < s.inputs; ++k) {
      const std::uint32_t in = s.input[k];
      if (in >= frame.count) {
        state = SignalState::kSourceError;  // a frame of another configuration: never valid
        break;
      }
      if (!frame.valid(in)) {
        state = frame.state[in];  // the first input missing says why
        break;
      }
      sum += c.weight[k] * frame.values[static_cast<Eigen::Index>(in)];
      oldest = std::min(oldest, frame.sample_ns[in]);
    }
    double value = std::numeric_limits<double>::quiet_NaN();
    if (state == SignalState::kValid) {
      value = c.angle ? std::atan(sum) * (180.0 / std::numbers::pi) : sum;
      if (!std::isfinite(value)) {
        state = SignalState::kNotFinite;
      } else if (value < s.min || value > s.max) {
        state = SignalState::kOutOfRange;
      }
      frame.sample_ns[s.slot] = oldest;
    }
    frame.values[static_cast<Eigen::Index>(s.slot)] = value;
    frame.state[s.slot] = state;
  }
}

}  // namespace mpos::rt
