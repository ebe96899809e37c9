#pragma once
/// \file velocity_filter.hpp
/// What raymcl-vo expects the next frame-to-frame motion to be before it looks: a constant
/// velocity twist with a covariance (a small Kalman filter). The velocity is what the last
/// estimates implied; its uncertainty grows with how fast a hand-held or robot camera can
/// accelerate, is capped at the fastest plausible motion, and starts there (nothing known).
///
/// The prior only matters where the depth images do not constrain the motion (see
/// visual_odometry.hpp): there the estimate keeps the previous velocity, and, until a direction
/// has been seen, the prior is too wide for the estimate to count as valid.
#include "raymcl/pose.hpp"

namespace raymcl::vo {

struct VelocityPriorParams {
  double accel_mps2 = 2.0;           ///< σ of linear acceleration (m/s²).
  double angular_accel_rps2 = 10.0;  ///< σ of angular acceleration (rad/s²).
  double max_speed_mps = 1.5;        ///< σ of an unknown linear velocity (m/s), and its cap.
  double max_turn_rate_rps = 1.5;    ///< σ of an unknown angular velocity (rad/s), and its cap.
};

struct MotionPrior {
  Pose3d T_prev_curr = Pose3d::Identity();  ///< Predicted delta.
  Matrix6d covariance = Matrix6d::Identity();  ///< Of ξ = log(T_pred⁻¹·T), (x y z roll pitch yaw).
};

class VelocityFilter {
 public:
  explicit VelocityFilter(const VelocityPriorParams& params = {});

  /// Forgets the velocity (zero, with the widest uncertainty).
  void reset();
  /// The prior on the delta over the next dt_s seconds.
  MotionPrior predict(double dt_s) const;
  /// The estimated delta over dt_s and its covariance become the velocity.
  void update(const Pose3d& delta, const Matrix6d& covariance, double dt_s);
  /// dt_s passed without an estimate: the velocity is kept, its uncertainty grows.
  void skip(double dt_s);

  /// σ of a delta over dt_s with nothing known (the cap): translation, rotation.
  double unknown_sigma_trans(double dt_s) const { return params_.max_speed_mps * dt_s; }

 private:
  Matrix6d process_noise(double dt_s) const;  ///< Velocity random walk over dt_s.
  void clamp();

  VelocityPriorParams params_;
  Vector6d velocity_ = Vector6d::Zero();    ///< (v, ω) per second, current camera frame.
  Matrix6d covariance_ = Matrix6d::Zero();  ///< Of velocity_.
};

}  // namespace raymcl::vo
