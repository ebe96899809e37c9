#include "velocity_filter.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace raymcl::vo {

VelocityFilter::VelocityFilter(const VelocityPriorParams& params) : params_(params) { reset(); }

void VelocityFilter::reset() {
  velocity_.setZero();
  covariance_.setZero();
  const double s = params_.max_speed_mps, w = params_.max_turn_rate_rps;
  covariance_.diagonal() << s * s, s * s, s * s, w * w, w * w, w * w;
}

Matrix6d VelocityFilter::process_noise(double dt_s) const {
  Matrix6d Q = Matrix6d::Zero();
  const double a = params_.accel_mps2 * dt_s, b = params_.angular_accel_rps2 * dt_s;
  Q.diagonal() << a * a, a * a, a * a, b * b, b * b, b * b;
  return Q;
}

MotionPrior VelocityFilter::predict(double dt_s) const {
  MotionPrior prior;
  prior.T_prev_curr = exp_twist(velocity_ * dt_s);
  prior.covariance = (covariance_ + process_noise(dt_s)) * (dt_s * dt_s);
  return prior;
}

void VelocityFilter::update(const Pose3d& delta, const Matrix6d& covariance, double dt_s) {
  if (!(dt_s > 0.0)) return;
  velocity_ = log_twist(delta) / dt_s;
  covariance_ = covariance / (dt_s * dt_s);
  clamp();
}

void VelocityFilter::skip(double dt_s) {
  if (dt_s > 0.0) covariance_ += process_noise(dt_s);
  clamp();
}

void VelocityFilter::clamp() {
  // No direction more uncertain than "unknown": with rotations scaled so that both caps are the
  // same number, cap the eigenvalues there.
  const double s = params_.max_speed_mps, k = params_.max_speed_mps / params_.max_turn_rate_rps;
  Vector6d d;
  d << 1, 1, 1, k, k, k;
  const Matrix6d scaled = d.asDiagonal() * covariance_ * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (scaled + scaled.transpose()));
  Vector6d lambda = eig.eigenvalues();
  for (int i = 0; i < 6; ++i) lambda[i] = std::clamp(lambda[i], 0.0, s * s);
  covariance_ = d.cwiseInverse().asDiagonal() *
                (eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose()) *
                d.cwiseInverse().asDiagonal();
}

}  // namespace raymcl::vo
