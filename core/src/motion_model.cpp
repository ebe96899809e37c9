#include "raymcl/motion_model.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raymcl {
namespace {

void check_params(const MotionNoiseParams& p) {
  const double values[] = {p.alpha_trans_from_trans, p.alpha_trans_from_rot, p.alpha_rot_from_rot,
                           p.alpha_rot_from_trans, p.floor_trans, p.floor_rot};
  for (double v : values) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("MotionNoiseParams: alphas and floors must be finite and >= 0");
    }
  }
}

/// Rotation angle of R in [0, π].
double rotation_angle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

/// Pivoted LDLᵀ of the symmetrised matrix; throws when it is not finite or not symmetric.
Eigen::LDLT<Matrix6d> checked_ldlt(const Matrix6d& covariance) {
  if (!covariance.allFinite()) throw std::invalid_argument("motion covariance: not finite");
  const double scale = std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::invalid_argument("motion covariance: not symmetric");
  }
  return Eigen::LDLT<Matrix6d>(0.5 * (covariance + covariance.transpose()));
}

}  // namespace

Eigen::Vector2d motion_noise_sigma(double translation_m, double rotation_rad,
                                   const MotionNoiseParams& params) {
  check_params(params);
  if (!std::isfinite(translation_m) || !std::isfinite(rotation_rad)) {
    throw std::invalid_argument("motion_noise_sigma: non-finite motion");
  }
  const double t = std::abs(translation_m), r = std::abs(rotation_rad);
  // Probabilistic Robotics §5.4 α-model: each noise grows with both parts of the motion.
  return {params.alpha_trans_from_trans * t + params.alpha_trans_from_rot * r + params.floor_trans,
          params.alpha_rot_from_rot * r + params.alpha_rot_from_trans * t + params.floor_rot};
}

Matrix6d covariance_factor(const Matrix6d& covariance) {
  const Eigen::LDLT<Matrix6d> ldlt = checked_ldlt(covariance);
  // Σ = Pᵀ L D Lᵀ P (Eigen's robust pivoted LDLᵀ) → S = Pᵀ L √D. Negative pivots are rounding
  // of a semi-definite matrix and are dropped.
  const Vector6d sqrt_d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  Matrix6d L = ldlt.matrixL();
  const Matrix6d LD = L * sqrt_d.asDiagonal();
  return ldlt.transpositionsP().transpose() * LD;
}

bool valid_motion_covariance(const Matrix6d& covariance) {
  if (!covariance.allFinite()) return false;
  const double scale = std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  if ((covariance.diagonal().array() < 0.0).any()) return false;
  // Eigen flags rounding-negative pivots of a singular matrix as a NumericalIssue; judge the
  // pivots ourselves instead.
  const Eigen::LDLT<Matrix6d> ldlt(0.5 * (covariance + covariance.transpose()));
  const double tolerance = 1e-12 * std::max(covariance.diagonal().maxCoeff(), 1e-300);
  return (ldlt.vectorD().array() >= -tolerance).all();
}

Pose3d sample_noisy_delta_factored(const Pose3d& T_prev_curr, const Matrix6d* covariance_factor,
                                   double inflation, const MotionNoiseParams& params,
                                   RandomStream& rng) {
  if (!(inflation >= 0.0) || !std::isfinite(inflation)) {
    throw std::invalid_argument("sample_noisy_delta: inflation must be finite and >= 0");
  }
  const Eigen::Vector2d sigma =
      inflation * motion_noise_sigma(T_prev_curr.translation().norm(),
                                     rotation_angle(T_prev_curr.linear()), params);
  // Noise twist in the current camera frame (right perturbation): T_prev_curr · exp(noise).
  Vector6d noise;
  for (int i = 0; i < 3; ++i) noise(i) = sigma(0) * rng.normal();
  for (int i = 3; i < 6; ++i) noise(i) = sigma(1) * rng.normal();
  if (covariance_factor != nullptr && params.use_message_covariance) {
    Vector6d unit;
    for (int i = 0; i < 6; ++i) unit(i) = rng.normal();
    noise += *covariance_factor * unit;  // covariance S Sᵀ = Σ
  }
  return T_prev_curr * exp_twist(noise);
}

Pose3d sample_noisy_delta(const Pose3d& T_prev_curr, const std::optional<Matrix6d>& covariance,
                          double inflation, const MotionNoiseParams& params, RandomStream& rng) {
  if (covariance && params.use_message_covariance) {
    const Matrix6d factor = covariance_factor(*covariance);
    return sample_noisy_delta_factored(T_prev_curr, &factor, inflation, params, rng);
  }
  return sample_noisy_delta_factored(T_prev_curr, nullptr, inflation, params, rng);
}

bool plausible_delta(const Pose3d& T_prev_curr, double dt, const MotionNoiseParams& params) {
  if (!T_prev_curr.matrix().allFinite()) return false;
  const double t = T_prev_curr.translation().norm();
  const double r = rotation_angle(T_prev_curr.linear());
  // No elapsed time: only a delta within one step's noise floor is indistinguishable from rest.
  if (!(dt > 0.0)) return t <= params.floor_trans && r <= params.floor_rot;
  return t <= params.max_speed * dt && r <= params.max_turn_rate * dt;
}

}  // namespace raymcl
