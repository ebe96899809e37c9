#include "handheld_wobble.hpp"

#include <algorithm>
#include <cmath>

#include "raymcl/random.hpp"
#include "sim_streams.hpp"

namespace raymcl::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
// Slow sway periods (s): incommensurate so the motion never visibly repeats.
constexpr double kHeightPeriod = 17.0;
constexpr double kRollPeriod = 3.1;
constexpr double kPitchPeriod = 5.3;
constexpr double kYawPeriod = 4.1;
}  // namespace

HandheldWobble::HandheldWobble(const WobbleOptions& options) : options_(options) {
  RandomStream rng(options.seed, 0, kWobbleStream, StreamPurpose::kSimulator);
  for (double& p : phase_) p = rng.uniform(0.0, 2.0 * M_PI);
}

Wobble HandheldWobble::at(double t) const {
  const double s = options_.scale;
  const double mid = 0.5 * (options_.height_min_m + options_.height_max_m);
  const double half = 0.5 * (options_.height_max_m - options_.height_min_m);
  const double bob = std::min(half, s * options_.step_bob_m);
  const double slow = std::min(half - bob, s * half);
  const double step = 2.0 * M_PI * options_.step_hz * t;
  Wobble w;
  w.height_m = mid + slow * std::sin(2.0 * M_PI * t / kHeightPeriod + phase_[0]) +
               bob * std::sin(step + phase_[1]);  // one bob per step
  w.height_m = std::clamp(w.height_m, options_.height_min_m, options_.height_max_m);
  // Roll rocks once per stride (two steps: left, right); pitch and yaw sway slowly, plus a little
  // jitter at the step and stride frequencies.
  w.roll = s * kDeg *
           (0.7 * options_.roll_deg * std::sin(2.0 * M_PI * t / kRollPeriod + phase_[2]) +
            0.3 * options_.roll_deg * std::sin(0.5 * step + phase_[3]));
  w.pitch = s * kDeg *
            (0.85 * options_.pitch_deg * std::sin(2.0 * M_PI * t / kPitchPeriod + phase_[4]) +
             0.15 * options_.pitch_deg * std::sin(step + phase_[5]));
  w.yaw = s * kDeg *
          (0.85 * options_.yaw_deg * std::sin(2.0 * M_PI * t / kYawPeriod + phase_[6]) +
           0.15 * options_.yaw_deg * std::sin(0.5 * step + phase_[7]));
  return w;
}

}  // namespace raymcl::sim
