#pragma once
// Portable random numbers: splitmix64 seeding + xoshiro256** (Blackman & Vigna).
// The distributions are written here rather than taken from <random>, whose
// distributions differ between standard libraries; a fixed seed must give the same
// numbers on every machine.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace polyshear {

// One splitmix64 step: advances `state` and returns a well-mixed 64-bit word.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t s = seed;
    for (auto& word : state_) word = splitmix64(s);
  }

  // An independent stream for item `index` of a run seeded with `seed`: item i's
  // numbers depend on (seed, i) only, so items can be made in any order.
  static Rng for_item(std::uint64_t seed, std::uint64_t index) {
    std::uint64_t s = seed;
    std::uint64_t mixed_seed = splitmix64(s);
    std::uint64_t t = index ^ 0xD1B54A32D192ED03ULL;
    return Rng(mixed_seed ^ splitmix64(t));
  }

  // xoshiro256**
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // [0, 1) on the 2^-53 grid: the top 53 bits fill a double's mantissa exactly.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  double uniform(double a, double b) { return a + (b - a) * uniform01(); }

  // Uniform integer in [lo, hi], unbiased: words from the incomplete last block of
  // `span` values are rejected.
  int uniform_int(int lo, int hi) {
    if (hi < lo) throw std::invalid_argument("Rng::uniform_int: hi < lo");
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t word = next();
    while (word >= limit) word = next();
    return static_cast<int>(lo + static_cast<std::int64_t>(word % span));
  }

  // Standard normal by Box-Muller; the second variate of each pair is kept for the
  // next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform01();  // (0, 1]: log stays finite
    const double u2 = uniform01();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

  // Gamma(shape, 1) by Marsaglia & Tsang (2000); shape < 1 via the boost
  // Gamma(k) = Gamma(k + 1) U^(1/k).
  double gamma(double shape) {
    if (!(shape > 0)) throw std::invalid_argument("Rng::gamma: shape must be positive");
    if (shape < 1) return gamma(shape + 1) * std::pow(1.0 - uniform01(), 1.0 / shape);
    const double d = shape - 1.0 / 3.0;
    const double c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      const double x = normal();
      const double cube_root = 1.0 + c * x;
      if (cube_root <= 0) continue;
      const double v = cube_root * cube_root * cube_root;
      const double u = 1.0 - uniform01();
      if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
    }
  }

  // Beta(a, b) on [0, 1] as X / (X + Y), X ~ Gamma(a), Y ~ Gamma(b).
  double beta(double a, double b) {
    const double x = gamma(a);
    const double y = gamma(b);
    return x / (x + y);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::array<std::uint64_t, 4> state_{};
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace polyshear
