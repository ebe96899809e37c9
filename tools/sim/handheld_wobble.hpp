#pragma once
/// \file handheld_wobble.hpp
/// The unsteadiness of a hand-held camera carried at walking pace: a slow drift of the carrying
/// height through its range, the bob of the steps, and small roll, pitch and yaw sways. Sums of
/// sinusoids with seeded phases: smooth, deterministic, and bounded by construction.
#include <cstdint>

namespace raymcl::sim {

struct WobbleOptions {
  double scale = 1.0;         ///< Multiplies every amplitude (0 = a perfectly steady camera).
  double height_min_m = 1.0;  ///< Lowest camera height above the floor (m).
  double height_max_m = 1.8;  ///< Highest camera height above the floor (m).
  double step_bob_m = 0.015;  ///< Vertical bob of the steps (m), within the height range.
  double step_hz = 1.8;       ///< Step frequency (Hz), typical walking cadence.
  double roll_deg = 2.0;      ///< Roll sway amplitude (deg).
  double pitch_deg = 4.0;     ///< Pitch sway amplitude (deg).
  double yaw_deg = 3.0;       ///< Yaw sway about the walking direction (deg).
  std::uint64_t seed = 0;     ///< Chooses the phases.
};

/// Offsets of the camera from a steady walk at time t: height above the floor and body-style
/// roll, pitch, yaw (radians) to add to the heading.
struct Wobble {
  double height_m = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

class HandheldWobble {
 public:
  explicit HandheldWobble(const WobbleOptions& options);
  /// Always within [height_min_m, height_max_m] and the angle amplitudes (times scale).
  Wobble at(double t_s) const;

 private:
  WobbleOptions options_;
  double phase_[8] = {};
};

}  // namespace raymcl::sim
