#pragma once
/// \file random.hpp
/// Counter-based random streams: the numbers a particle draws in a frame depend only on
/// (seed, frame, particle, purpose), never on which thread runs it (docs/filter.md determinism).
#include <cmath>
#include <cstdint>

namespace raymcl {

/// SplitMix64 finaliser: a bijective 64-bit mixer (Steele, Lea, Flood 2014).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// What a stream is used for, so that two uses in one frame never share numbers.
enum class StreamPurpose : std::uint64_t {
  kInit = 1,
  kMotion = 2,
  kResample = 3,
  kRecovery = 4,
  kSimulator = 5,
  kTest = 6,
  kSearch = 7,
};

/// A small, fast generator seeded from a key. xoshiro256** (Blackman & Vigna 2018) state is
/// filled from the key by SplitMix64, so each key yields an independent-looking stream.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t frame, std::uint64_t index, StreamPurpose purpose);
  explicit RandomStream(std::uint64_t seed);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, both values used).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace raymcl
