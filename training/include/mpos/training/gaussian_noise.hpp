#pragma once
// A seeded normal-noise source that gives the same sequence on every platform and standard
// library (std::normal_distribution does not: its algorithm is left to the implementation), so
// a simulated trace, or the predicted column of an added signal (added_signal.hpp), is
// reproducible from its seed.

#include <cmath>
#include <cstdint>

namespace mpos {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) {
    // splitmix64 spreads the seed over the xoshiro256** state.
    for (std::uint64_t& word : state_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31U);
    }
  }

  // Uniform in (0, 1), never 0, from the top 53 bits.
  double uniform() { return (static_cast<double>(next() >> 11U) + 0.5) * 0x1.0p-53; }

  // Standard normal by the Box–Muller transform (one of each pair is used: simple and exact).
  double normal() {
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

  double normal(double sigma) { return sigma * normal(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, unsigned k) { return (x << k) | (x >> (64U - k)); }

  // xoshiro256** (Blackman and Vigna, 2018).
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5U, 7U) * 9U;
    const std::uint64_t t = state_[1] << 17U;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45U);
    return result;
  }

  std::uint64_t state_[4]{};
};

}  // namespace mpos
