#include "vo_dropout_bursts.hpp"

#include <cmath>
#include <stdexcept>

#include "raymcl/random.hpp"
#include "sim_streams.hpp"

namespace raymcl::sim {

std::vector<VoBurst> schedule_vo_bursts(const VoBurstOptions& options, std::int64_t first_utime,
                                        std::int64_t last_utime, std::uint64_t seed) {
  if (!(options.every_s > 0.0) || !(options.duration_s >= 0.0) ||
      options.duration_s > options.every_s)
    throw std::invalid_argument("schedule_vo_bursts: need 0 <= duration <= every, every > 0");
  std::vector<VoBurst> bursts;
  if (options.duration_s == 0.0) return bursts;
  RandomStream rng(seed, 0, kVoBurstStream, StreamPurpose::kSimulator);
  const auto us = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); };
  const std::int64_t every = us(options.every_s), length = us(options.duration_s);
  for (std::int64_t window = first_utime; window + every <= last_utime + 1; window += every) {
    const std::int64_t start = window + us(rng.uniform() * (options.every_s - options.duration_s));
    bursts.push_back({start, start + length});
  }
  return bursts;
}

bool in_burst(const std::vector<VoBurst>& bursts, std::int64_t utime) {
  for (const VoBurst& b : bursts)
    if (utime >= b.start_utime && utime < b.end_utime) return true;
  return false;
}

}  // namespace raymcl::sim
