#pragma once
/// \file motion_model.hpp
/// Prediction by visual odometry with motion-proportional noise (the Probabilistic Robotics
/// α-model, extended to 3D) and the constant-velocity fallback (SPEC §3).
#include <optional>

#include "raymcl/pose.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

struct MotionNoiseParams {
  double alpha_trans_from_trans = 0.05;  ///< α3: σ_trans per metre travelled.
  double alpha_trans_from_rot = 0.02;    ///< α4: σ_trans (m) per radian turned.
  double alpha_rot_from_rot = 0.05;      ///< α1: σ_rot per radian turned.
  double alpha_rot_from_trans = 0.02;    ///< α2: σ_rot (rad) per metre travelled.
  double floor_trans = 0.005;            ///< σ_trans floor per step (m).
  double floor_rot = 0.002;              ///< σ_rot floor per step (rad).
  double constant_velocity_inflation = 3.0;  ///< Noise multiplier when predicting without VO.
  double max_speed = 3.0;                ///< VO deltas implying more than this (m/s) are rejected.
  double max_turn_rate = 3.0;            ///< VO deltas implying more than this (rad/s) are rejected.
  double velocity_decay = 1.0;           ///< Per-step decay of the remembered velocity without VO
                                         ///< (1 = constant velocity; measured best over 2 s dropouts).
  bool use_message_covariance = true;    ///< Add the VO message covariance when it is valid.
};

/// One VO increment between two depth frames, T_prev_curr in the optical frame.
struct Odometry {
  Pose3d T_prev_curr = Pose3d::Identity();
  std::optional<Matrix6d> covariance;  ///< (x, y, z, roll, pitch, yaw) of the delta, if valid.
};

/// Per-step noise σ (trans, rot) of the α-model for a delta of translation t (m) and rotation r (rad):
/// σ_trans = α3·|t| + α4·|r| + floor_trans, σ_rot = α1·|r| + α2·|t| + floor_rot
/// (Probabilistic Robotics §5.4, as standard deviations). Preconditions (std::invalid_argument):
/// α's and floors finite and ≥ 0, t and r finite.
Eigen::Vector2d motion_noise_sigma(double translation_m, double rotation_rad,
                                   const MotionNoiseParams& params);

/// A factor S with S·Sᵀ = covariance, from a pivoted LDLᵀ with negative pivots clamped to 0, so
/// a positive semi-definite (even singular) covariance works. Precondition: finite, symmetric
/// within 1e-9 relative (std::invalid_argument). Compute once per VO message, not per particle.
Matrix6d covariance_factor(const Matrix6d& covariance);

/// True when a VO message covariance can be used: finite, symmetric, no negative pivot beyond
/// rounding (positive semi-definite), non-negative diagonal.
bool valid_motion_covariance(const Matrix6d& covariance);

/// Samples a noisy delta: T_prev_curr · exp(noise) with noise in the current camera frame,
/// σ from motion_noise_sigma × inflation, plus the message covariance when given and enabled.
/// The noise twist is (vx, vy, vz, wx, wy, wz); the covariance order (x, y, z, roll, pitch, yaw)
/// of the delta maps onto it one to one (small angles). Draws 6 normals for the α-noise, then 6
/// more when the covariance is used. Precondition: inflation finite and ≥ 0.
Pose3d sample_noisy_delta(const Pose3d& T_prev_curr, const std::optional<Matrix6d>& covariance,
                          double inflation, const MotionNoiseParams& params, RandomStream& rng);

/// As sample_noisy_delta, with the covariance already factored (covariance_factor), or null for
/// none; identical draws for the same inputs. use_message_covariance is honoured here too.
Pose3d sample_noisy_delta_factored(const Pose3d& T_prev_curr, const Matrix6d* covariance_factor,
                                   double inflation, const MotionNoiseParams& params,
                                   RandomStream& rng);

/// True when a delta over dt seconds is plausible (speed and turn rate within bounds). With
/// dt ≤ 0 or NaN (no elapsed time) only a near-identity delta passes: translation within
/// floor_trans and rotation within floor_rot. A non-finite delta is never plausible.
bool plausible_delta(const Pose3d& T_prev_curr, double dt, const MotionNoiseParams& params);

}  // namespace raymcl
