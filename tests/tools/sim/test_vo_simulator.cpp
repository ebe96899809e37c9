// The simulated VO's noise is rate-independent (per second, not per step): the error of the VO
// chain over one second of walking has the same spread at 10 Hz and at 30 Hz, σ per axis, and
// each message's covariance says so. Bursts drop every update inside them; --no-vo sends none.
#include <gtest/gtest.h>

#include <cmath>

#include "vo_simulator.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

/// Per-axis standard deviation of the error of one second of composed VO against the truth, over
/// `windows` one-second windows of a walk at 0.6 m/s turning 20 deg/s.
Vector6d one_second_spread(const VoNoiseOptions& options, int rate_hz, int windows) {
  const VoSimulator vo(options);
  const std::int64_t step_us = 1'000'000 / rate_hz;
  Pose3d T_step = Pose3d::Identity();
  T_step.translation() = Eigen::Vector3d(0.0, 0.0, 0.6 / rate_hz);  // optical Z forward
  T_step.linear() = Eigen::AngleAxisd(0.35 / rate_hz, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Vector6d sum2 = Vector6d::Zero();
  std::uint64_t frame = 1;
  for (int w = 0; w < windows; ++w) {
    Pose3d truth = Pose3d::Identity(), chain = Pose3d::Identity();
    for (int k = 0; k < rate_hz; ++k, ++frame) {
      const std::int64_t utime = static_cast<std::int64_t>(frame) * step_us;
      const auto msg = vo.update(frame, utime - step_us, utime, T_step);
      EXPECT_TRUE(msg.has_value());
      const Pose3d delta =
          make_pose(Eigen::Vector3d(msg->translation[0], msg->translation[1], msg->translation[2]),
                    Eigen::Quaterniond(msg->rotation[0], msg->rotation[1], msg->rotation[2],
                                       msg->rotation[3]));
      chain = chain * delta;
      truth = truth * T_step;
    }
    const Vector6d error = log_twist(truth.inverse() * chain);
    sum2 += error.cwiseProduct(error);
  }
  return (sum2 / windows).cwiseSqrt();
}

}  // namespace

TEST(VoSimulator, NoiseIsPerSecondWhateverTheRate) {
  VoNoiseOptions translation_only;
  translation_only.sigma_trans_m = 0.02;
  translation_only.sigma_rot_rad = 0.0;
  VoNoiseOptions rotation_only;
  rotation_only.sigma_trans_m = 0.0;
  rotation_only.sigma_rot_rad = 0.01;
  for (const int rate : {10, 30}) {
    const Vector6d t = one_second_spread(translation_only, rate, 400);
    const Vector6d r = one_second_spread(rotation_only, rate, 400);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(t[a], 0.02, 0.1 * 0.02) << rate << " Hz, translation axis " << a;
      EXPECT_NEAR(r[3 + a], 0.01, 0.1 * 0.01) << rate << " Hz, rotation axis " << a;
    }
  }
}

TEST(VoSimulator, CovarianceIsTheVarianceOfTheStep) {
  VoNoiseOptions options;  // defaults: 0.016 m/√s, 0.63 deg/√s
  const VoSimulator vo(options);
  for (const std::int64_t dt_us : {100'000, 33'333}) {
    const auto msg = vo.update(5, 1'000'000, 1'000'000 + dt_us, Pose3d::Identity());
    ASSERT_TRUE(msg);
    const double dt = dt_us * 1e-6;
    EXPECT_NEAR(msg->covariance[0][0], 0.016 * 0.016 * dt, 1e-15);
    EXPECT_NEAR(msg->covariance[4][4], std::pow(0.63 * M_PI / 180, 2) * dt, 1e-15);
    EXPECT_EQ(msg->covariance[0][1], 0.0);
    EXPECT_EQ(msg->estimate_status, fovis::update_t::ESTIMATE_VALID);
  }
  // At 10 Hz the defaults are the former per-step values: 5 mm and 0.2 degrees.
  EXPECT_NEAR(std::sqrt(0.016 * 0.016 * 0.1), 0.005, 1e-4);
  EXPECT_NEAR(0.63 * std::sqrt(0.1), 0.2, 1e-3);
}

TEST(VoSimulator, BurstsDropEveryUpdateInsideThem) {
  VoNoiseOptions options;
  options.dropout_style = DropoutStyle::kMissing;
  const std::vector<VoBurst> bursts{{2'000'000, 4'000'000}};
  const VoSimulator vo(options, bursts);
  int missing = 0;
  for (std::int64_t k = 1; k <= 60; ++k) {
    const std::int64_t utime = k * 100'000;
    const bool inside = utime >= 2'000'000 && utime < 4'000'000;
    const auto msg =
        vo.update(static_cast<std::uint64_t>(k), utime - 100'000, utime, Pose3d::Identity());
    EXPECT_EQ(msg.has_value(), !inside) << k;
    missing += !msg;
  }
  EXPECT_EQ(missing, 20);
  // Published as invalid instead: status and an identity delta.
  options.dropout_style = DropoutStyle::kInvalid;
  const VoSimulator invalid(options, bursts);
  const auto msg = invalid.update(25, 2'400'000, 2'500'000, Pose3d::Identity());
  ASSERT_TRUE(msg);
  EXPECT_EQ(msg->estimate_status, fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES);
  EXPECT_EQ(msg->translation[2], 0.0);
  EXPECT_EQ(msg->covariance[0][0], 0.0);
}

TEST(VoSimulator, DisabledSendsNothing) {
  VoNoiseOptions options;
  options.enabled = false;
  const VoSimulator vo(options);
  EXPECT_FALSE(vo.update(1, 0, 100'000, Pose3d::Identity()).has_value());
}
