#include "raymcl/motion_model.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raymcl/parallel.hpp"

namespace raymcl {
namespace {

void check_params(const MotionNoiseParams& p) {
  const double values[] = {p.trans_per_metre,       p.trans_per_radian,   p.rot_per_radian,
                           p.rot_per_metre,         p.trans_per_second,   p.rot_per_second,
                           p.accel_trans,           p.accel_rot,          p.no_odometry_inflation,
                           p.initial_speed_sigma,   p.initial_turn_sigma, p.accel_trans_no_odometry,
                           p.accel_rot_no_odometry, p.odometry_memory};
  for (double v : values) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument("MotionNoiseParams: noise terms must be finite and >= 0");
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

/// Particles per parallel task of the prediction.
constexpr std::size_t kPredictGrain = 256;

}  // namespace

Odometry camera_to_body_odometry(const Odometry& camera_odometry, const Pose3d& T_body_cam) {
  Odometry body;
  body.T_prev_curr = T_body_cam * camera_odometry.T_prev_curr * T_body_cam.inverse();
  if (camera_odometry.covariance) {
    // T_body_cam · T_c · exp(ξ) · T_body_cam⁻¹ = T_b · exp(Ad(T_body_cam) ξ).
    const Matrix6d ad = adjoint(T_body_cam);
    const Matrix6d covariance = ad * *camera_odometry.covariance * ad.transpose();
    body.covariance = 0.5 * (covariance + covariance.transpose());
  }
  return body;
}

Eigen::Vector2d motion_noise_sigma(double translation_m, double rotation_rad, double dt,
                                   const MotionNoiseParams& params) {
  check_params(params);
  if (!std::isfinite(translation_m) || !std::isfinite(rotation_rad) || std::isnan(dt)) {
    throw std::invalid_argument("motion_noise_sigma: non-finite motion");
  }
  const double t = std::abs(translation_m), r = std::abs(rotation_rad);
  const double seconds = std::max(dt, 0.0);
  const auto sq = [](double v) { return v * v; };
  // docs/filter.md eq. 3.1: variances proportional to distance, angle and time add up along a
  // path, so the spread after a motion does not depend on how many steps it took.
  const double var_t = sq(params.trans_per_metre) * t + sq(params.trans_per_radian) * r +
                       sq(params.trans_per_second) * seconds;
  const double var_r = sq(params.rot_per_radian) * r + sq(params.rot_per_metre) * t +
                       sq(params.rot_per_second) * seconds;
  return {std::sqrt(var_t), std::sqrt(var_r)};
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

Pose3d sample_noisy_delta(const Pose3d& T_prev_curr, const Matrix6d* covariance_factor, double dt,
                          double inflation, const MotionNoiseParams& params, RandomStream& rng) {
  if (!(inflation >= 0.0) || !std::isfinite(inflation)) {
    throw std::invalid_argument("sample_noisy_delta: inflation must be finite and >= 0");
  }
  const Eigen::Vector2d sigma =
      inflation * motion_noise_sigma(T_prev_curr.translation().norm(),
                                     rotation_angle(T_prev_curr.linear()), dt, params);
  // Noise twist in the current frame (right perturbation): T_prev_curr · exp(noise).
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

bool plausible_delta(const Pose3d& T_prev_curr, double dt, const MotionNoiseParams& params) {
  if (!T_prev_curr.matrix().allFinite()) return false;
  const double t = T_prev_curr.translation().norm();
  const double r = rotation_angle(T_prev_curr.linear());
  // No elapsed time: only a delta indistinguishable from rest.
  if (!(dt > 0.0)) return t <= 1e-3 && r <= 1e-3;
  return t <= params.max_speed * dt && r <= params.max_turn_rate * dt;
}

Vector6d sample_initial_velocity(const MotionNoiseParams& params, RandomStream& rng) {
  Vector6d v;
  for (int k = 0; k < 3; ++k) v(k) = params.initial_speed_sigma * rng.normal();
  for (int k = 3; k < 6; ++k) v(k) = params.initial_turn_sigma * rng.normal();
  return v;
}

Eigen::Vector2d velocity_walk_sigma(double seconds_without_odometry,
                                    const MotionNoiseParams& params) {
  check_params(params);
  if (std::isnan(seconds_without_odometry))
    throw std::invalid_argument("velocity_walk_sigma: NaN time without odometry");
  // docs/filter.md eq. 3.4: the velocities VO last gave are kept for odometry_memory, then the
  // walk widens to a camera's own accelerations, which the frames alone must follow.
  const double memory = params.odometry_memory;
  double blend = 1.0;  // 0: the VO's velocity is trusted; 1: no odometry for long (or ever).
  if (seconds_without_odometry <= memory)
    blend = 0.0;
  else if (std::isfinite(seconds_without_odometry) && memory > 0.0)
    blend = std::min(1.0, (seconds_without_odometry - memory) / memory);
  const auto lerp = [blend](double a, double b) { return a + blend * (b - a); };
  return {lerp(params.accel_trans, params.accel_trans_no_odometry),
          lerp(params.accel_rot, params.accel_rot_no_odometry)};
}

void predict_particles(ParticleCloud& cloud, const std::optional<Odometry>& odometry, double dt,
                       double seconds_without_odometry, const MotionNoiseParams& params,
                       std::uint64_t seed, std::uint64_t frame) {
  check_params(params);
  const Eigen::Vector2d accel =
      odometry ? Eigen::Vector2d::Zero() : velocity_walk_sigma(seconds_without_odometry, params);
  const double seconds = std::isfinite(dt) ? std::max(dt, 0.0) : 0.0;
  std::optional<Matrix6d> factor;  // Once per frame, not once per particle.
  if (odometry && odometry->covariance && valid_motion_covariance(*odometry->covariance))
    factor = covariance_factor(*odometry->covariance);
  const double sqrt_dt = std::sqrt(seconds);
  parallel_for(cloud.size(), kPredictGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(seed, frame, i, StreamPurpose::kMotion);
      Particle& p = cloud.particles[i];
      if (odometry) {
        const Pose3d delta = sample_noisy_delta(odometry->T_prev_curr, factor ? &*factor : nullptr,
                                                seconds, 1.0, params, rng);
        p.T_map_body = p.T_map_body * delta;
        if (seconds > 0.0) p.velocity = log_twist(delta) / seconds;
      } else {
        // Constant velocity with a random-walk velocity (docs/filter.md eq. 3.2): the particles
        // whose velocity matches the camera's survive the update, so the cloud learns it.
        for (int k = 0; k < 3; ++k) p.velocity(k) += accel(0) * sqrt_dt * rng.normal();
        for (int k = 3; k < 6; ++k) p.velocity(k) += accel(1) * sqrt_dt * rng.normal();
        const Pose3d delta = exp_twist(p.velocity * seconds);
        p.T_map_body = p.T_map_body * sample_noisy_delta(delta, nullptr, seconds,
                                                         params.no_odometry_inflation, params, rng);
      }
      // Keep the rotation orthonormal over long runs.
      const Eigen::Quaterniond q(p.T_map_body.linear());
      p.T_map_body.linear() = q.normalized().toRotationMatrix();
    }
  });
}

}  // namespace raymcl
