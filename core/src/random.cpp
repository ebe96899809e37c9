#include "raymcl/random.hpp"

#include <cmath>

namespace raymcl {
namespace {
constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t frame, std::uint64_t index,
                           StreamPurpose purpose) {
  // Hash the key (seed, frame, index, purpose) into one 64-bit value, then expand it with
  // SplitMix64 into the xoshiro state: distinct keys give unrelated streams.
  std::uint64_t key = mix64(seed);
  key = mix64(key ^ frame);
  key = mix64(key ^ (index * 0xd1342543de82ef95ULL));
  key = mix64(key ^ static_cast<std::uint64_t>(purpose));
  for (auto& s : s_) {
    key += 0x9e3779b97f4a7c15ULL;
    s = mix64(key);
  }
}

RandomStream::RandomStream(std::uint64_t seed) : RandomStream(seed, 0, 0, StreamPurpose::kTest) {}

std::uint64_t RandomStream::next_u64() {
  // xoshiro256** 1.0.
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double RandomStream::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * M_PI * u2;
  spare_normal_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

}  // namespace raymcl
