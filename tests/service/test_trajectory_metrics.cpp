// raymcl-eval's metrics on hand-made trajectories whose errors and covariances are known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "raymcl/service/trajectory_metrics.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::service;

constexpr std::int64_t kStep = 100'000;  // 10 Hz

// Ground truth: a straight walk along x with a slow turn, n samples at 10 Hz.
std::vector<StampedPose> truth_walk(int n) {
  std::vector<StampedPose> truth;
  for (int i = 0; i < n; ++i)
    truth.push_back({i * kStep, make_pose_rpy(0.05 * i, 1.0, 1.4, 0.0, 0.0, 0.01 * i)});
  return truth;
}

Matrix6d diag_cov(double sigma_pos, double sigma_rot = 0.05) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << Vector6d::Constant(sigma_pos * sigma_pos);
  c.diagonal().tail<3>().setConstant(sigma_rot * sigma_rot);
  return c;
}

TEST(TrajectoryMetrics, ChiSquareThresholds) {
  // χ² quantiles at the 1-D 3σ mass 0.99730: dof 1 → 9 exactly, dof 2 → 11.83, dof 3 → 14.16.
  EXPECT_NEAR(sigma_bound_chi2(1, 3.0), 9.0, 1e-9);
  EXPECT_NEAR(sigma_bound_chi2(2, 3.0), 11.829, 1e-3);
  EXPECT_NEAR(sigma_bound_chi2(3, 3.0), 14.156, 1e-3);
  EXPECT_NEAR(sigma_bound_chi2(3, 1.0), 3.527, 1e-3);
  EXPECT_THROW(sigma_bound_chi2(6, 3.0), std::invalid_argument);
}

TEST(TrajectoryMetrics, MahalanobisSingularCovarianceStaysFinite) {
  const Eigen::Vector3d e(0.1, 0.0, 0.0);
  EXPECT_NEAR(mahalanobis_squared(e, 0.01 * Eigen::Matrix3d::Identity(), 0.0), 1.0, 1e-12);
  const double d2 = mahalanobis_squared(e, Eigen::Matrix3d::Zero(), 1e-12);
  EXPECT_TRUE(std::isfinite(d2));
  EXPECT_GT(d2, 1e6);
  EXPECT_EQ(mahalanobis_squared(e, -Eigen::Matrix3d::Identity(), 1e-12),
            std::numeric_limits<double>::infinity());
}

TEST(TrajectoryMetrics, ConstantOffsetGivesMedianAndRms) {
  const auto truth = truth_walk(100);
  std::vector<StampedEstimate> est;
  for (const auto& t : truth) {
    StampedEstimate e;
    e.utime = t.utime + kStep / 2;  // between ground-truth samples: exercises interpolation
    Pose3d T_true;
    ASSERT_TRUE(interpolate_pose(truth, e.utime, 200'000, T_true));
    e.T_map_cam = T_true;
    e.T_map_cam.translation() += Eigen::Vector3d(0.0, 0.1, 0.0);
    e.covariance = diag_cov(0.1);
    e.step_ms = 7.0;
    est.push_back(e);
  }
  const RunMetrics m = evaluate_run(est, truth);
  EXPECT_EQ(m.estimates, 100);
  EXPECT_EQ(m.matched, 100);  // the last one is 50 ms past the end: within max_gap_us
  EXPECT_NEAR(m.median_error_m, 0.1, 1e-9);
  EXPECT_NEAR(m.rms_error_m, 0.1, 1e-9);
  EXPECT_NEAR(m.median_rot_deg, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.within_3sigma, 1.0);  // d² = 1 under σ = 0.1 m
  EXPECT_FALSE(m.lost);
  EXPECT_DOUBLE_EQ(m.ms_per_frame, 7.0);
}

TEST(TrajectoryMetrics, RotationErrorIsTheAngleOfTheRelativeRotation) {
  const auto truth = truth_walk(10);
  std::vector<StampedEstimate> est;
  for (const auto& t : truth) {
    StampedEstimate e{t.utime, t.T_map_cam, diag_cov(0.1), 1.0};
    e.T_map_cam.linear() =
        e.T_map_cam.linear() *
        Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    est.push_back(e);
  }
  const RunMetrics m = evaluate_run(est, truth);
  EXPECT_NEAR(m.median_rot_deg, 2.0, 1e-9);
  EXPECT_NEAR(m.median_error_m, 0.0, 1e-12);
}

// Gaussian errors with a correlated covariance: the right covariance covers ≈ 99.73 % of them,
// a 10× too small one (σ/√10 … here variance/10) far fewer.
TEST(TrajectoryMetrics, WithinThreeSigmaRewardsAnHonestCovariance) {
  const int n = 4000;
  const auto truth = truth_walk(n);
  Eigen::Matrix3d A;
  A << 0.20, 0.00, 0.00, 0.08, 0.10, 0.00, 0.01, 0.02, 0.03;
  const Eigen::Matrix3d P = A * A.transpose();
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<StampedEstimate> honest, overconfident, tiny;
  for (const auto& t : truth) {
    const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
    StampedEstimate e{t.utime, t.T_map_cam, Matrix6d::Identity() * 1e-3, 5.0};
    e.T_map_cam.translation() += A * z;
    e.covariance.topLeftCorner<3, 3>() = P;
    honest.push_back(e);
    e.covariance.topLeftCorner<3, 3>() = P / 10.0;
    overconfident.push_back(e);
    e.covariance.topLeftCorner<3, 3>() = P / 100.0;
    tiny.push_back(e);
  }
  const double honest_share = evaluate_run(honest, truth).within_3sigma;
  const double over_share = evaluate_run(overconfident, truth).within_3sigma;
  const double tiny_share = evaluate_run(tiny, truth).within_3sigma;
  EXPECT_NEAR(honest_share, 0.9973, 0.003);
  EXPECT_GT(honest_share, 0.99);
  // 10× too small: d² ~ 10·χ²₃, P(10·χ²₃ ≤ 14.16) = P(χ²₃ ≤ 1.416) ≈ 0.30.
  EXPECT_NEAR(over_share, 0.298, 0.03);
  EXPECT_LT(over_share, 0.4);
  EXPECT_LT(tiny_share, 0.02);  // P(χ²₃ ≤ 0.1416) ≈ 0.014
}

// 2 m off for 6 s is lost (> 5 s); for 4 s it is not. Several short excursions do not add up.
TEST(TrajectoryMetrics, LostNeedsALongContinuousExcursion) {
  const auto truth = truth_walk(400);  // 40 s
  const auto with_excursion = [&](double start_s, double length_s) {
    std::vector<StampedEstimate> est;
    for (const auto& t : truth) {
      StampedEstimate e{t.utime, t.T_map_cam, diag_cov(0.2), 1.0};
      const auto start = std::llround(start_s * 1e6),
                 end = std::llround((start_s + length_s) * 1e6);
      if (t.utime >= start && t.utime < end) e.T_map_cam.translation().x() += 2.0;
      est.push_back(e);
    }
    return est;
  };
  const RunMetrics six = evaluate_run(with_excursion(10.0, 6.0), truth);
  EXPECT_TRUE(six.lost);
  EXPECT_NEAR(six.longest_off_s, 5.9, 1e-6);  // 60 samples at 10 Hz: first to last
  const RunMetrics four = evaluate_run(with_excursion(10.0, 4.0), truth);
  EXPECT_FALSE(four.lost);
  EXPECT_NEAR(four.longest_off_s, 3.9, 1e-6);
  EXPECT_NEAR(four.median_error_m, 0.0, 1e-12);
  EXPECT_NEAR(four.rms_error_m, std::sqrt(40.0 * 4.0 / 400.0), 1e-9);

  // Two 4 s excursions separated by one good estimate: still not lost.
  auto est = with_excursion(10.0, 8.1);
  est[140].T_map_cam = truth[140].T_map_cam;
  const RunMetrics split = evaluate_run(est, truth);
  EXPECT_FALSE(split.lost);
  EXPECT_LT(split.longest_off_s, 5.0);

  // A threshold just above the excursion: never off.
  MetricsOptions options;
  options.lost_error_m = 2.5;
  EXPECT_FALSE(evaluate_run(with_excursion(10.0, 20.0), truth, options).lost);
}

TEST(TrajectoryMetrics, EstimatesOutsideTheGroundTruthAreIgnored) {
  const auto truth = truth_walk(10);  // 0 .. 0.9 s
  std::vector<StampedEstimate> est;
  for (int i = 0; i < 20; ++i)  // 0 .. 1.9 s
    est.push_back({i * kStep, truth[std::min(i, 9)].T_map_cam, diag_cov(0.1), 2.0});
  const RunMetrics m = evaluate_run(est, truth);
  EXPECT_EQ(m.estimates, 20);
  EXPECT_EQ(m.matched, 12);  // up to 0.9 s + max_gap_us 0.2 s
  EXPECT_DOUBLE_EQ(m.ms_per_frame, 2.0);

  const RunMetrics none = evaluate_run({}, truth);
  EXPECT_EQ(none.matched, 0);
  EXPECT_TRUE(none.lost);
  EXPECT_TRUE(std::isnan(none.median_error_m));
}

TEST(TrajectoryMetrics, Median) {
  EXPECT_DOUBLE_EQ(median_of({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median_of({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(median_of({})));
}

}  // namespace
