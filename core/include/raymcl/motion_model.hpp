#pragma once
/// \file motion_model.hpp
/// Prediction (docs/filter.md §3): the odometry delta composed on each particle with noise
/// whose variance grows with the distance travelled, the angle turned and the time elapsed, so
/// that a 30 Hz and a 10 Hz camera get the same spread for the same motion; without odometry,
/// each particle moves with its own velocity, which itself random-walks, the more widely the
/// longer odometry has been absent (eq. 3.4).
#include <cstdint>
#include <optional>

#include "raymcl/particle_cloud.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

/// Rate-independent noise (docs/filter.md eq. 3.1): per axis,
///   σ_t² = trans_per_metre²·|Δp| + trans_per_radian²·|Δθ| + trans_per_second²·Δt
///   σ_r² = rot_per_radian²·|Δθ| + rot_per_metre²·|Δp| + rot_per_second²·Δt
/// Variances add along a path, so splitting a motion into more steps changes nothing.
struct MotionNoiseParams {
  double trans_per_metre = 0.03;   ///< σ (m) a position accumulates over 1 m travelled.
  double trans_per_radian = 0.01;  ///< σ (m) a position accumulates over 1 rad turned.
  double rot_per_radian = 0.03;    ///< σ (rad) a rotation accumulates over 1 rad turned.
  double rot_per_metre = 0.01;     ///< σ (rad) a rotation accumulates over 1 m travelled.
  double trans_per_second = 0.01;  ///< σ (m) of the random walk over 1 s, moving or not.
  double rot_per_second = 0.005;   ///< σ (rad) of the random walk over 1 s.
  double accel_trans = 0.2;        ///< Without odometry, while the particles' velocities are still
                                   ///< the VO's (up to odometry_memory s after its last delta): σ
                                   ///< ((m/s)/√s) of a particle's velocity change over 1 s.
  double accel_rot = 0.5;          ///< ... σ ((rad/s)/√s) of its turn-rate change.
  double accel_trans_no_odometry = 1.0;  ///< Once odometry has been absent for twice
                                         ///< odometry_memory, or never came: σ ((m/s)/√s) of
                                         ///< the velocity change, a hand-held camera's
                                         ///< accelerations (README "Tuning").
  double accel_rot_no_odometry = 2.0;    ///< ... σ ((rad/s)/√s) of the turn-rate change.
  double odometry_memory = 2.0;  ///< s: how long the velocity VO last gave is trusted (accel_*);
                                 ///< the σ then grows linearly to the *_no_odometry values over
                                 ///< as long again (eq. 3.4).
  double no_odometry_inflation = 2.0;  ///< Multiplies the pose noise when predicting without
                                       ///< odometry.
  double initial_speed_sigma = 0.5;    ///< σ (m/s, per axis) of the velocity a new particle starts
                                       ///< with: unknown until odometry or the frames tell.
  double initial_turn_sigma = 0.5;     ///< σ (rad/s, per axis) of its initial turn rate.
  double max_speed = 3.0;              ///< Odometry implying more than this (m/s) is rejected.
  double max_turn_rate = 3.0;          ///< Odometry implying more than this (rad/s) is rejected.
  bool use_message_covariance = true;  ///< Add the odometry message's covariance when valid.
};

/// One odometry increment between two depth frames: T_prev_curr of the BODY (maps points of the
/// current body frame into the previous one).
struct Odometry {
  Pose3d T_prev_curr = Pose3d::Identity();
  std::optional<Matrix6d> covariance;  ///< Of the right perturbation ξ (v, w) in the current
                                       ///< body frame, T_true = T_prev_curr · exp(ξ), if valid.
};

/// The body's odometry from a camera's (whose delta is in its optical frame):
/// T_body_prev_curr = T_body_cam · T_cam_prev_curr · T_body_cam⁻¹, and the right-perturbation
/// covariance carried over with the adjoint, Ad Σ Adᵀ (docs/frames.md).
Odometry camera_to_body_odometry(const Odometry& camera_odometry, const Pose3d& T_body_cam);

/// Per-axis σ (trans m, rot rad) of eq. 3.1 for a step of translation (m), rotation (rad) and
/// duration dt (s, negative read as 0). Preconditions (std::invalid_argument): parameters finite
/// and ≥ 0, motion finite.
Eigen::Vector2d motion_noise_sigma(double translation_m, double rotation_rad, double dt,
                                   const MotionNoiseParams& params);

/// A factor S with S·Sᵀ = covariance, from a pivoted LDLᵀ with negative pivots clamped to 0, so
/// a positive semi-definite (even singular) covariance works. Precondition: finite, symmetric
/// within 1e-9 relative (std::invalid_argument). Compute once per message, not per particle.
Matrix6d covariance_factor(const Matrix6d& covariance);

/// True when an odometry covariance can be used: finite, symmetric, no negative pivot beyond
/// rounding (positive semi-definite), non-negative diagonal.
bool valid_motion_covariance(const Matrix6d& covariance);

/// Samples a noisy delta T_prev_curr · exp(ξ), ξ in the current frame with per-axis σ from
/// motion_noise_sigma × inflation, plus S·u (u standard normal) when a covariance factor is
/// given and use_message_covariance is set. Draws 6 normals, then 6 more for the covariance.
/// Precondition: inflation finite and ≥ 0.
Pose3d sample_noisy_delta(const Pose3d& T_prev_curr, const Matrix6d* covariance_factor, double dt,
                          double inflation, const MotionNoiseParams& params, RandomStream& rng);

/// True when a delta over dt seconds is plausible (speed and turn rate within bounds). With
/// dt ≤ 0 or NaN only a delta within 1 mm and 1 mrad passes. Never for a non-finite delta.
bool plausible_delta(const Pose3d& T_prev_curr, double dt, const MotionNoiseParams& params);

/// A velocity for a new particle: N(0, initial_speed_sigma²) per translation axis and
/// N(0, initial_turn_sigma²) per rotation axis (6 draws).
Vector6d sample_initial_velocity(const MotionNoiseParams& params, RandomStream& rng);

/// σ (trans (m/s)/√s, rot (rad/s)/√s) of the velocity random walk after
/// `seconds_without_odometry` without odometry (docs/filter.md eq. 3.4): accel_trans/accel_rot
/// up to odometry_memory, the *_no_odometry values from twice that on, linear in between. +∞
/// (a camera that never had odometry) gives the *_no_odometry values. Precondition: not NaN
/// (std::invalid_argument); negative reads as 0.
Eigen::Vector2d velocity_walk_sigma(double seconds_without_odometry,
                                    const MotionNoiseParams& params);

/// Moves every particle of `cloud` over dt seconds: by the odometry delta with noise (and sets
/// its velocity to the sampled delta / dt), or, with no odometry, by its own velocity after a
/// random-walk step of that velocity (σ from velocity_walk_sigma at seconds_without_odometry,
/// the time since the last odometry at the end of this step), with the pose noise inflated.
/// Particle i draws from the stream (seed, frame, i, kMotion): the result does not depend on
/// the thread count.
void predict_particles(ParticleCloud& cloud, const std::optional<Odometry>& odometry, double dt,
                       double seconds_without_odometry, const MotionNoiseParams& params,
                       std::uint64_t seed, std::uint64_t frame);

}  // namespace raymcl
