#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>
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
void noise_statistics(const Pose3d& delta, const Matrix6d* factor, double dt, double inflation,
                      const MotionNoiseParams& params, int count, Vector6d& mean, Matrix6d& cov) {
  mean.setZero();
  cov.setZero();
  std::vector<Vector6d> samples;
  for (int i = 0; i < count; ++i) {
    RandomStream rng(7, 3, static_cast<std::uint64_t>(i), StreamPurpose::kMotion);
    samples.push_back(
        recovered_noise(delta, sample_noisy_delta(delta, factor, dt, inflation, params, rng)));
    mean += samples.back();
  }
  mean /= count;
  for (const Vector6d& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= count - 1;
}

MotionNoiseParams no_noise() {
  MotionNoiseParams p;
  p.trans_per_metre = p.trans_per_radian = p.rot_per_radian = p.rot_per_metre = 0.0;
  p.trans_per_second = p.rot_per_second = 0.0;
  return p;
}

/// Spread (σ of x) of a cloud of `n` particles after walking 1 m along body X in `steps` steps
/// over `seconds`, predicted with odometry.
double spread_after_walk(int steps, double seconds, const MotionNoiseParams& p, int n = 4000) {
  ParticleCloud cloud;
  cloud.particles.assign(static_cast<std::size_t>(n), Particle{});
  cloud.reset_weights();
  Odometry odometry;
  odometry.T_prev_curr.translation() = Eigen::Vector3d(1.0 / steps, 0.0, 0.0);
  for (int k = 0; k < steps; ++k)
    predict_particles(cloud, odometry, seconds / steps, 0.0, p, 11, static_cast<std::uint64_t>(k));
  double sum = 0.0, sum_sq = 0.0;
  for (const Particle& q : cloud.particles) {
    const double y = q.T_map_body.translation().y();  // sideways: no systematic motion
    sum += y;
    sum_sq += y * y;
  }
  const double mean = sum / n;
  return std::sqrt(sum_sq / n - mean * mean);
}

}  // namespace

TEST(MotionModel, VarianceGrowsWithDistanceAngleAndTime) {
  MotionNoiseParams p;
  const Eigen::Vector2d s = motion_noise_sigma(1.0, 0.5, 0.2, p);
  const auto sq = [](double v) { return v * v; };
  EXPECT_NEAR(
      s(0) * s(0),
      sq(p.trans_per_metre) * 1.0 + sq(p.trans_per_radian) * 0.5 + sq(p.trans_per_second) * 0.2,
      1e-15);
  EXPECT_NEAR(s(1) * s(1),
              sq(p.rot_per_radian) * 0.5 + sq(p.rot_per_metre) * 1.0 + sq(p.rot_per_second) * 0.2,
              1e-15);
  const Eigen::Vector2d rest = motion_noise_sigma(0.0, 0.0, 1.0, p);
  EXPECT_NEAR(rest(0), p.trans_per_second, 1e-15);
  EXPECT_NEAR(rest(1), p.rot_per_second, 1e-15);
  EXPECT_EQ(motion_noise_sigma(0.0, 0.0, -1.0, p), Eigen::Vector2d::Zero());  // no time: no noise
  EXPECT_EQ(motion_noise_sigma(-1.0, -0.5, 0.2, p), s);                       // magnitudes
  // Splitting a motion in k steps keeps the summed variance.
  for (int k : {1, 3, 10}) {
    const Eigen::Vector2d part = motion_noise_sigma(1.0 / k, 0.5 / k, 0.2 / k, p);
    EXPECT_NEAR(k * part(0) * part(0), s(0) * s(0), 1e-12) << k;
    EXPECT_NEAR(k * part(1) * part(1), s(1) * s(1), 1e-12) << k;
  }
  MotionNoiseParams bad;
  bad.rot_per_radian = -0.1;
  EXPECT_THROW(motion_noise_sigma(1.0, 0.0, 0.1, bad), std::invalid_argument);
  EXPECT_THROW(motion_noise_sigma(NAN, 0.0, 0.1, p), std::invalid_argument);
}

TEST(MotionModel, NoiseStatisticsMatchSigma) {
  const MotionNoiseParams p;
  const Pose3d delta = make_pose_rpy(0.1, -0.2, 0.9, 0.05, -0.1, 0.4);
  const double t = delta.translation().norm();
  const double r = Eigen::AngleAxisd(delta.linear()).angle();
  for (double inflation : {1.0, 3.0}) {
    const Eigen::Vector2d sigma = inflation * motion_noise_sigma(t, r, 0.1, p);
    Vector6d mean;
    Matrix6d cov;
    noise_statistics(delta, nullptr, 0.1, inflation, p, 20000, mean, cov);
    // 20000 samples: σ of a sample σ is σ/√(2n) = 0.5 %; allow 3 %.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / sigma(0), 1.0, 0.03) << k;
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(std::sqrt(cov(k, k)) / sigma(1), 1.0, 0.03) << k;
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(mean(k) / sigma(k < 3 ? 0 : 1), 0.0, 0.04) << k;
    EXPECT_NEAR(cov(0, 1) / sigma(0) / sigma(0), 0.0, 0.05);  // independent axes
  }
}

TEST(MotionModel, TheSameWalkAt10And30HzGivesTheSameSpread) {
  const MotionNoiseParams p;
  const double at_10hz = spread_after_walk(10, 1.0, p);
  const double at_30hz = spread_after_walk(30, 1.0, p);
  // σ of 1 m in 1 s from eq. 3.1: sqrt(trans_per_metre² + trans_per_second²) per axis.
  const double expected = std::hypot(p.trans_per_metre, p.trans_per_second);
  // 4000 particles: a sample σ is good to ~1.1 %; the rotation noise adds a little sideways.
  EXPECT_NEAR(at_10hz / expected, 1.0, 0.08);
  EXPECT_NEAR(at_30hz / at_10hz, 1.0, 0.06);
}

TEST(MotionModel, MessageCovarianceIsSampled) {
  MotionNoiseParams p = no_noise();  // only the message covariance remains
  Matrix6d sigma = Matrix6d::Zero();
  sigma.diagonal() << 4e-4, 1e-4, 9e-4, 1e-4, 4e-4, 2.5e-5;
  sigma(0, 2) = sigma(2, 0) = 3e-4;  // correlated x, z (ρ = 0.5)
  const Matrix6d S = covariance_factor(sigma);
  const Pose3d delta = make_pose_rpy(0.0, 0.0, 0.5, 0.0, 0.1, 0.0);
  Vector6d mean;
  Matrix6d cov;
  noise_statistics(delta, &S, 0.1, 1.0, p, 20000, mean, cov);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      // Standard error of a sample covariance ≈ √((σᵢᵢσⱼⱼ + σᵢⱼ²)/n); 5 of them.
      const double se =
          std::sqrt((sigma(i, i) * sigma(j, j) + sigma(i, j) * sigma(i, j)) / 20000.0);
      EXPECT_NEAR(cov(i, j), sigma(i, j), 5 * se) << i << "," << j;
    }
  }
  // Disabled: the covariance is ignored and the delta comes back exactly.
  p.use_message_covariance = false;
  RandomStream rng(1);
  EXPECT_NEAR((sample_noisy_delta(delta, &S, 0.1, 1.0, p, rng).matrix() - delta.matrix()).norm(),
              0.0, 1e-15);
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
  const MotionNoiseParams p = no_noise();
  for (int i = 0; i < 100; ++i) {
    RandomStream rng(2, 0, static_cast<std::uint64_t>(i), StreamPurpose::kMotion);
    const Vector6d n = recovered_noise(
        Pose3d::Identity(), sample_noisy_delta(Pose3d::Identity(), &S, 0.1, 1.0, p, rng));
    EXPECT_NEAR((n - n.dot(v) / v.squaredNorm() * v).norm(), 0.0, 1e-12);  // parallel to v
  }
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

TEST(MotionModel, CameraOdometryBecomesBodyOdometry) {
  // A camera pitched down 20° and 0.3 m above the body origin, moving 0.1 m along its own +Z:
  // the body moves by the same rigid motion seen from its frame.
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = rpy_to_rotation(0.0, 20.0 * M_PI / 180.0, 0.0) * R_body_optical();
  T_body_cam.translation() = Eigen::Vector3d(0.1, 0.0, 0.3);
  Odometry camera;
  camera.T_prev_curr = make_pose_rpy(0.0, 0.0, 0.1, 0.01, -0.02, 0.03);
  Matrix6d sigma = Matrix6d::Zero();
  sigma.diagonal() << 1e-4, 2e-4, 3e-4, 1e-5, 2e-5, 3e-5;
  camera.covariance = sigma;
  const Odometry body = camera_to_body_odometry(camera, T_body_cam);
  // Composing the body delta with the mount gives the camera's new pose either way.
  const Pose3d T_map_body = make_pose_rpy(3.0, 4.0, 0.0, 0.0, 0.0, 1.0);
  const Pose3d via_body = T_map_body * body.T_prev_curr * T_body_cam;
  const Pose3d via_camera = T_map_body * T_body_cam * camera.T_prev_curr;
  EXPECT_NEAR((via_body.matrix() - via_camera.matrix()).norm(), 0.0, 1e-12);
  // Noise sampled in the camera and mapped to the body has the adjoint-transformed covariance.
  const Matrix6d ad = adjoint(T_body_cam);
  ASSERT_TRUE(body.covariance.has_value());
  EXPECT_NEAR((*body.covariance - ad * sigma * ad.transpose()).norm(), 0.0, 1e-15);
  // A small camera perturbation ξ equals the body perturbation Ad ξ.
  Vector6d xi;
  xi << 1e-4, -2e-4, 3e-4, 1e-4, 2e-4, -1e-4;
  const Pose3d perturbed_camera =
      T_body_cam * (camera.T_prev_curr * exp_twist(xi)) * T_body_cam.inverse();
  const Pose3d perturbed_body = body.T_prev_curr * exp_twist(ad * xi);
  EXPECT_NEAR((perturbed_camera.matrix() - perturbed_body.matrix()).norm(), 0.0, 1e-6);
}

TEST(MotionModel, WithoutOdometryParticlesKeepTheirVelocity) {
  MotionNoiseParams p = no_noise();
  p.accel_trans = p.accel_rot = p.accel_trans_no_odometry = p.accel_rot_no_odometry = 0.0;
  ParticleCloud cloud;
  cloud.particles.assign(3, Particle{});
  cloud.reset_weights();
  Odometry odometry;
  odometry.T_prev_curr = make_pose_rpy(0.05, 0.0, 0.0, 0.0, 0.0, 0.01);
  predict_particles(cloud, odometry, 0.1, 0.0, p, 1, 1);  // learns 0.5 m/s, 0.1 rad/s
  EXPECT_NEAR(cloud.particles[0].velocity(0), 0.5, 1e-12);
  EXPECT_NEAR(cloud.particles[0].velocity(5), 0.1, 1e-12);
  predict_particles(cloud, std::nullopt, 0.2, 0.2, p, 1, 2);  // coasts 0.1 m more
  EXPECT_NEAR(cloud.particles[0].T_map_body.translation().norm(), 0.15, 2e-3);
}

TEST(MotionModel, VelocityWalkWidensWithTheTimeWithoutOdometry) {
  MotionNoiseParams p;
  p.accel_trans = 0.2;
  p.accel_rot = 0.5;
  p.accel_trans_no_odometry = 1.0;
  p.accel_rot_no_odometry = 2.0;
  p.odometry_memory = 2.0;
  // eq. 3.4: the VO's velocity is kept for odometry_memory, then the walk widens linearly to the
  // camera's own accelerations over as long again; a camera that never had VO has those at once.
  for (const auto& [seconds, trans, rot] : {std::tuple{0.0, 0.2, 0.5},
                                            {2.0, 0.2, 0.5},
                                            {3.0, 0.6, 1.25},
                                            {4.0, 1.0, 2.0},
                                            {60.0, 1.0, 2.0},
                                            {std::numeric_limits<double>::infinity(), 1.0, 2.0},
                                            {-1.0, 0.2, 0.5}}) {
    const Eigen::Vector2d sigma = velocity_walk_sigma(seconds, p);
    EXPECT_NEAR(sigma(0), trans, 1e-12) << seconds;
    EXPECT_NEAR(sigma(1), rot, 1e-12) << seconds;
  }
  EXPECT_THROW(velocity_walk_sigma(std::nan(""), p), std::invalid_argument);
  p.odometry_memory = 0.0;  // no memory: the no-odometry walk right away
  EXPECT_NEAR(velocity_walk_sigma(0.0, p)(0), 0.2, 1e-12);
  EXPECT_NEAR(velocity_walk_sigma(0.1, p)(0), 1.0, 1e-12);
  p.accel_trans_no_odometry = -1.0;
  EXPECT_THROW(velocity_walk_sigma(1.0, p), std::invalid_argument);

  // The particles' velocities spread as σ = accel·√t: 0.5 over 1 s right after VO stopped, the
  // no-odometry σ of 1.0 once it has been gone long.
  for (const auto& [since, expected] : {std::pair{0.0, 0.5}, {100.0, 1.0}}) {
    MotionNoiseParams q = no_noise();
    q.accel_trans = 0.5;
    q.accel_trans_no_odometry = 1.0;
    q.odometry_memory = 2.0;
    ParticleCloud many;
    many.particles.assign(4000, Particle{});
    many.reset_weights();
    for (int k = 0; k < 30; ++k)
      predict_particles(many, std::nullopt, 1.0 / 30, since + k / 30.0, q, 3, k);
    double sum_sq = 0.0;
    for (const Particle& particle : many.particles)
      sum_sq += particle.velocity(1) * particle.velocity(1);
    EXPECT_NEAR(std::sqrt(sum_sq / 4000.0), expected, 0.06 * expected) << since;
  }
}

TEST(MotionModel, DeterministicByStream) {
  const MotionNoiseParams p;
  const Pose3d delta = make_pose_rpy(0.3, 0, 0, 0, 0, 0.2);
  RandomStream a(5, 10, 77, StreamPurpose::kMotion), b(5, 10, 77, StreamPurpose::kMotion);
  RandomStream c(5, 10, 78, StreamPurpose::kMotion);
  const Pose3d x = sample_noisy_delta(delta, nullptr, 0.1, 1.0, p, a);
  EXPECT_EQ(x.matrix(), sample_noisy_delta(delta, nullptr, 0.1, 1.0, p, b).matrix());
  EXPECT_NE(x.matrix(), sample_noisy_delta(delta, nullptr, 0.1, 1.0, p, c).matrix());
  EXPECT_THROW(sample_noisy_delta(delta, nullptr, 0.1, -1.0, p, a), std::invalid_argument);
}

TEST(MotionModel, PlausibleDelta) {
  const MotionNoiseParams p;                                                  // 3 m/s, 3 rad/s
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0, 0, 10.0, 0, 0, 0), 0.1, p));  // 100 m/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0.1, 0, 0.2, 0, 0, 0), 0.1, p));  // 2.2 m/s
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0, 0, 0, 0, 0.5, 0), 0.1, p));   // 5 rad/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0, 0, 0, 0, 0.25, 0), 0.1, p));   // 2.5 rad/s
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0, 0, 5.0, 0, 0, 0), 2.0, p));    // 2.5 m/s
  // No elapsed time: only (near) identity.
  EXPECT_TRUE(plausible_delta(Pose3d::Identity(), 0.0, p));
  EXPECT_TRUE(plausible_delta(make_pose_rpy(0.0005, 0, 0, 0, 0, 0.0005), 0.0, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.1, 0, 0, 0, 0, 0), 0.0, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.1, 0, 0, 0, 0, 0), -0.1, p));
  EXPECT_FALSE(plausible_delta(make_pose_rpy(0.0, 0, 0, 0, 0, 0.1), NAN, p));
  Pose3d broken = Pose3d::Identity();
  broken.translation().x() = NAN;
  EXPECT_FALSE(plausible_delta(broken, 0.1, p));
}
