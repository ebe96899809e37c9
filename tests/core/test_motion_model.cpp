#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "raymcl/motion_model.hpp"

using namespace raymcl;

namespace {

/// The noise twist that produced `sample` from `delta`: exp_twist applies translation and
/// rotation independently, so T_delta⁻¹ · sample = (noise translation, exp(noise rotation)).
Vector6d recovered_noise(const Pose3d& delta, const Pose3d& sample) {
  const Pose3d e = delta.inverse() * sample;
  const Eigen::AngleAxisd aa(e.linear());
  Vector6d n;
  n.head<3>() = e.translation();
  n.tail<3>() = aa.angle() * aa.axis();
  return n;
}

/// Sample mean and covariance of `count` recovered noise twists.
void noise_statistics(const Pose3d& delta, const std::optional<Matrix6d>& covariance, double inflation,
                      const MotionNoiseParams& params, int count, Vector6d& mean, Matrix6d& cov) {
  mean.setZero();
  cov.setZero();
  std::vector<Vector6d> samples;
  for (int i = 0; i < count; ++i) {
    RandomStream rng(7, 3, static_cast<std::uint64_t>(i), StreamPurpose::kMotion);
    samples.push_back(recovered_noise(delta, sample_noisy_delta(delta, covariance, inflation, params, rng)));
    mean += samples.back();
  }
  mean /= count;
  for (const Vector6d& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= count - 1;
}

}  // namespace

TEST(MotionModel, SigmaFollowsTheAlphaModel) {
  const MotionNoiseParams p;
  const Eigen::Vector2d s = motion_noise_sigma(1.0, 0.5, p);
  EXPECT_NEAR(s(0), 0.05 * 1.0 + 0.02 * 0.5 + 0.005, 1e-15);
  EXPECT_NEAR(s(1), 0.05 * 0.5 + 0.02 * 1.0 + 0.002, 1e-15);
  const Eigen::Vector2d z = motion_noise_sigma(0.0, 0.0, p);
  EXPECT_EQ(z(0), p.floor_trans);
  EXPECT_EQ(z(1), p.floor_rot);
  EXPECT_EQ(motion_noise_sigma(-1.0, -0.5, p), s);  // magnitudes
  MotionNoiseParams bad;
  bad.alpha_rot_from_rot = -0.1;
  EXPECT_THROW(motion_noise_sigma(1.0, 0.0, bad), std::invalid_argument);
  EXPECT_THROW(motion_noise_sigma(NAN, 0.0, p), std::invalid_argument);
}

TEST(MotionModel, ZeroMotionGivesFloorNoise) {
  const MotionNoiseParams p;
  Vector6d mean;
  Matrix6d cov;
  noise_statistics(Pose3d::Identity(), std::nullopt, 1.0, p, 20000, mean, cov);
  // 20000 samples: σ of a sample σ is σ/√(2n) = 0.5 %; allow 3 %.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / p.floor_trans, 1.0, 0.03) << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / p.floor_rot, 1.0, 0.03) << k;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean(k), 0.0, 5 * p.floor_trans / std::sqrt(20000.0));
  EXPECT_NEAR(cov(0, 1) / p.floor_trans / p.floor_trans, 0.0, 0.05);  // independent axes
}

TEST(MotionModel, NoiseStatisticsMatchSigma) {
  const MotionNoiseParams p;
  const Pose3d delta = make_pose_rpy(0.1, -0.2, 0.9, 0.05, -0.1, 0.4);
  const double t = delta.translation().norm();
  const double r = Eigen::AngleAxisd(delta.linear()).angle();
  for (double inflation : {1.0, 3.0}) {
    const Eigen::Vector2d sigma = inflation * motion_noise_sigma(t, r, p);
    Vector6d mean;
    Matrix6d cov;
    noise_statistics(delta, std::nullopt, inflation, p, 20000, mean, cov);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / sigma(0), 1.0, 0.03) << k;
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / sigma(1), 1.0, 0.03) << k;
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(mean(k) / sigma(k < 3 ? 0 : 1), 0.0, 0.04) << k;
  }
}

TEST(MotionModel, MessageCovarianceIsSampled) {
  MotionNoiseParams p;  // no α-noise: only the message covariance remains
  p.alpha_trans_from_trans = p.alpha_trans_from_rot = p.alpha_rot_from_rot = p.alpha_rot_from_trans = 0;
  p.floor_trans = p.floor_rot = 0;
  Matrix6d sigma = Matrix6d::Zero();
  sigma.diagonal() << 4e-4, 1e-4, 9e-4, 1e-4, 4e-4, 2.5e-5;
  sigma(0, 2) = sigma(2, 0) = 3e-4;  // correlated x, z (ρ = 0.5)
  const Pose3d delta = make_pose_rpy(0.0, 0.0, 0.5, 0.0, 0.1, 0.0);
  Vector6d mean;
  Matrix6d cov;
  noise_statistics(delta, sigma, 1.0, p, 20000, mean, cov);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      // Standard error of a sample covariance ≈ √((σᵢᵢσⱼⱼ + σᵢⱼ²)/n); 5 of them.
      const double se = std::sqrt((sigma(i, i) * sigma(j, j) + sigma(i, j) * sigma(i, j)) / 20000.0);
      EXPECT_NEAR(cov(i, j), sigma(i, j), 5 * se) << i << "," << j;
    }
  }
  // Disabled: the covariance is ignored and the delta comes back exactly.
  p.use_message_covariance = false;
  RandomStream rng(1);
  EXPECT_NEAR((sample_noisy_delta(delta, sigma, 1.0, p, rng).matrix() - delta.matrix()).norm(), 0.0, 1e-15);
}

TEST(MotionModel, SemiDefiniteCovarianceFactor) {
  // Rank one: all noise along v.
  Vector6d v;
  v << 0.01, -0.02, 0.0, 0.003, 0.0, 0.001;
  const Matrix6d sigma = v * v.transpose();
  const Matrix6d S = covariance_factor(sigma);
  EXPECT_NEAR((S * S.transpose() - sigma).norm(), 0.0, 1e-15);
  EXPECT_TRUE(valid_motion_covariance(sigma));
  EXPECT_TRUE(valid_motion_covariance(Matrix6d::Zero()));
  MotionNoiseParams p;
  p.alpha_trans_from_trans = p.alpha_trans_from_rot = p.alpha_rot_from_rot = p.alpha_rot_from_trans = 0;
  p.floor_trans = p.floor_rot = 0;
  for (int i = 0; i < 100; ++i) {
    RandomStream rng(2, 0, static_cast<std::uint64_t>(i), StreamPurpose::kMotion);
    const Vector6d n = recovered_noise(Pose3d::Identity(), sample_noisy_delta(Pose3d::Identity(), sigma, 1.0, p, rng));
    EXPECT_NEAR((n - n.dot(v) / v.squaredNorm() * v).norm(), 0.0, 1e-12);  // parallel to v
  }
  // Factored and unfactored paths draw the same numbers.
  RandomStream a(9), b(9);
  const Pose3d delta = make_pose_rpy(0.2, 0, 0, 0, 0, 0.1);
  const MotionNoiseParams q;
  EXPECT_EQ(sample_noisy_delta(delta, sigma, 2.0, q, a).matrix(),
            sample_noisy_delta_factored(delta, &S, 2.0, q, b).matrix());

  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(0, 0) = -1e-3;
  EXPECT_FALSE(valid_motion_covariance(indefinite));
  Matrix6d nan = Matrix6d::Identity();
  nan(2, 3) = NAN;
  EXPECT_FALSE(valid_motion_covariance(nan));
  EXPECT_THROW(covariance_factor(nan), std::invalid_argument);
  Matrix6d asymmetric = Matrix6d::Identity();
  asymmetric(0, 1) = 0.5;
  EXPECT_FALSE(valid_motion_covariance(asymmetric));
}

TEST(MotionModel, DeterministicByStream) {
  const MotionNoiseParams p;
  const Pose3d delta = make_pose_rpy(0.3, 0, 0, 0, 0, 0.2);
  RandomStream a(5, 10, 77, StreamPurpose::kMotion), b(5, 10, 77, StreamPurpose::kMotion);
  RandomStream c(5, 10, 78, StreamPurpose::kMotion);
  const Pose3d x = sample_noisy_delta(delta, std::nullopt, 1.0, p, a);
  EXPECT_EQ(x.matrix(), sample_noisy_delta(delta, std::nullopt, 1.0, p, b).matrix());
  EXPECT_NE(x.matrix(), sample_noisy_delta(delta, std::nullopt, 1.0, p, c).matrix());
  EXPECT_THROW(sample_noisy_delta(delta, std::nullopt, -1.0, p, a), std::invalid_argument);
}

TEST(MotionModel, PlausibleDelta) {
  const MotionNoiseParams p;  // 3 m/s, 3 rad/s
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0, 0, 10.0, 0, 0, 0), 0.1, p));  // 100 m/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0.1, 0, 0.2, 0, 0, 0), 0.1, p));  // 2.2 m/s
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0, 0, 0, 0, 0.5, 0), 0.1, p));   // 5 rad/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0, 0, 0, 0, 0.25, 0), 0.1, p));   // 2.5 rad/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0, 0, 5.0, 0, 0, 0), 2.0, p));    // 2.5 m/s
  // No elapsed time: only (near) identity.
  EXPECT_TRUE(plausible_delta(Pose3d::Identity(), 0.0, p));
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0.001, 0, 0, 0, 0, 0.001), 0.0, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.1, 0, 0, 0, 0, 0), 0.0, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.1, 0, 0, 0, 0, 0), -0.1, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.0, 0, 0, 0, 0, 0.1), NAN, p));
  Pose3d broken = Pose3d::Identity();
  broken.translation().x() = NAN;
  EXPECT_FALSE(plausible_delta(broken, 0.1, p));
}
