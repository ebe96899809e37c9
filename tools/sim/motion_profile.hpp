#pragma once
/// \file motion_profile.hpp
/// How far one move (a straight leg, or a turn in place) has got after t seconds. A person's
/// walk starts and stops at once (acceleration 0: constant speed from the first instant, as the
/// hand-held walk always did); a robot accelerates and brakes (a trapezoidal velocity profile:
/// up to speed at `accel`, cruise, down to rest at the end; a triangle when the move is too
/// short to reach full speed), so its velocity is continuous.
namespace raymcl::sim {

class MotionProfile {
 public:
  /// Preconditions (else std::invalid_argument): distance >= 0, speed > 0, accel >= 0.
  MotionProfile(double distance, double speed, double accel);

  double distance() const { return distance_; }
  /// Time the whole move takes (s).
  double duration() const { return duration_; }
  /// Distance covered t seconds after the start: 0 before it, distance() after the end.
  double at(double t) const;
  /// Speed t seconds after the start (0 before and after the move).
  double speed_at(double t) const;

 private:
  double distance_ = 0.0;
  double accel_ = 0.0;
  double peak_speed_ = 0.0;  ///< The cruise speed, or the top of the triangle.
  double ramp_s_ = 0.0;      ///< Time to reach peak_speed_ (0 without acceleration).
  double duration_ = 0.0;
};

}  // namespace raymcl::sim
