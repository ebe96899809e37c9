#include "motion_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raymcl::sim {

MotionProfile::MotionProfile(double distance, double speed, double accel)
    : distance_(distance), accel_(accel) {
  if (!(distance >= 0.0) || !(speed > 0.0) || !(accel >= 0.0) || !std::isfinite(distance))
    throw std::invalid_argument("MotionProfile: need distance >= 0, speed > 0, accel >= 0");
  if (accel == 0.0) {
    peak_speed_ = speed;
    duration_ = distance / speed;
    return;
  }
  // Ramps of v²/(2a) at each end; a move shorter than both never reaches `speed`.
  const double ramp_distance = speed * speed / (2.0 * accel);
  if (2.0 * ramp_distance >= distance) {
    peak_speed_ = std::sqrt(accel * distance);
    ramp_s_ = peak_speed_ / accel;
    duration_ = 2.0 * ramp_s_;
  } else {
    peak_speed_ = speed;
    ramp_s_ = speed / accel;
    duration_ = 2.0 * ramp_s_ + (distance - 2.0 * ramp_distance) / speed;
  }
}

double MotionProfile::at(double t) const {
  if (t <= 0.0) return 0.0;
  if (t >= duration_) return distance_;
  if (accel_ == 0.0) return distance_ * (t / duration_);
  if (t < ramp_s_) return 0.5 * accel_ * t * t;
  const double to_end = duration_ - t;
  if (to_end < ramp_s_) return distance_ - 0.5 * accel_ * to_end * to_end;
  return 0.5 * accel_ * ramp_s_ * ramp_s_ + peak_speed_ * (t - ramp_s_);
}

double MotionProfile::speed_at(double t) const {
  if (t < 0.0 || t > duration_) return 0.0;
  if (accel_ == 0.0) return peak_speed_;
  return std::min({peak_speed_, accel_ * t, accel_ * (duration_ - t)});
}

}  // namespace raymcl::sim
