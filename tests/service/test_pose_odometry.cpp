// PoseOdometry: a wheel/IMU estimator's body poses (bot_core.pose_t) interpolated to the frame
// times, turned into body deltas with a per-metre covariance; malformed, out-of-order and
// jumping poses refused under their reasons; a stream that stops gives no delta.
#include <gtest/gtest.h>

#include <cmath>

#include "bot_core/pose_t.hpp"
#include "raymcl/service/pose_odometry.hpp"

using namespace raymcl;
using namespace raymcl::service;

namespace {

/// A level body pose at (x, y) with heading yaw, at utime.
bot_core::pose_t pose(std::int64_t utime, double x, double y, double yaw) {
  bot_core::pose_t m{};
  m.utime = utime;
  m.pos[0] = x;
  m.pos[1] = y;
  m.pos[2] = 0.0;
  m.orientation[0] = std::cos(yaw / 2);
  m.orientation[3] = std::sin(yaw / 2);
  return m;
}

double yaw_of(const Pose3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

TEST(PoseOdometry, InterpolatesThePoseAtFrameTimesExactly) {
  PoseOdometry odo;  // 10 Hz here to keep the numbers round; real streams run at 50-200 Hz
  ASSERT_EQ(odo.add(pose(0, 0.0, 0.0, 0.0)), PoseAddResult::kAccepted);
  ASSERT_EQ(odo.add(pose(100000, 0.1, 0.0, 0.1)), PoseAddResult::kAccepted);
  ASSERT_EQ(odo.add(pose(200000, 0.3, 0.02, 0.1)), PoseAddResult::kAccepted);
  // At a pose's own time: that pose.
  const auto at_100 = odo.pose_at(100000);
  ASSERT_TRUE(at_100);
  EXPECT_NEAR(at_100->translation().x(), 0.1, 1e-15);
  // Between: linear position, SLERP orientation (half of a 0.1 rad turn is 0.05 rad).
  const auto at_50 = odo.pose_at(50000);
  ASSERT_TRUE(at_50);
  EXPECT_NEAR(at_50->translation().x(), 0.05, 1e-12);
  EXPECT_NEAR(yaw_of(*at_50), 0.05, 1e-12);
  const auto at_175 = odo.pose_at(175000);  // 3/4 of the way from 100 ms to 200 ms
  ASSERT_TRUE(at_175);
  EXPECT_NEAR(at_175->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(at_175->translation().y(), 0.015, 1e-12);
  EXPECT_NEAR(yaw_of(*at_175), 0.1, 1e-12);

  // The body delta between frames at 50 ms and 175 ms: T(50)⁻¹·T(175), in the body at 50 ms.
  const auto d = odo.delta(50000, 175000);
  ASSERT_TRUE(d);
  const double c = std::cos(0.05), s = std::sin(0.05);
  const double dx = 0.25 - 0.05, dy = 0.015;
  EXPECT_NEAR(d->T_prev_curr.translation().x(), c * dx + s * dy, 1e-12);
  EXPECT_NEAR(d->T_prev_curr.translation().y(), -s * dx + c * dy, 1e-12);
  EXPECT_NEAR(d->T_prev_curr.translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(yaw_of(d->T_prev_curr), 0.05, 1e-12);
  // Before the first pose, or going backwards: nothing.
  EXPECT_FALSE(odo.pose_at(-1));
  EXPECT_FALSE(odo.delta(175000, 50000));
}

TEST(PoseOdometry, CovarianceGrowsPerMetreAndPerRadian) {
  PoseOdometryConfig config;
  config.noise = {0.05, 0.02, 0.04, 0.01};
  PoseOdometry odo(config);
  odo.add(pose(0, 0.0, 0.0, 0.0));
  odo.add(pose(1000000, 1.0, 0.0, 0.5));  // 1 m and 0.5 rad in 1 s
  const auto d = odo.delta(0, 1000000);
  ASSERT_TRUE(d && d->covariance);
  const double var_t = 0.05 * 0.05 * 1.0 + 0.02 * 0.02 * 0.5;
  const double var_r = 0.04 * 0.04 * 0.5 + 0.01 * 0.01 * 1.0;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR((*d->covariance)(k, k), k < 3 ? var_t : var_r, 1e-15);
  EXPECT_EQ((*d->covariance - Matrix6d(d->covariance->diagonal().asDiagonal())).norm(), 0.0);
  // Standing still: no odometry noise.
  EXPECT_EQ(pose_delta_covariance(Pose3d::Identity(), config.noise).norm(), 0.0);
}

TEST(PoseOdometry, RejectsMalformedAndOutOfOrderPosesByReason) {
  PoseOdometry odo;
  Rejection why;
  bot_core::pose_t nan = pose(0, 0.0, 0.0, 0.0);
  nan.pos[1] = NAN;
  EXPECT_EQ(odo.add(nan, &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kNonFinite);
  EXPECT_EQ(why.message, "bot_core.pose_t at 0 us pos is not finite");
  bot_core::pose_t inf_q = pose(0, 0.0, 0.0, 0.0);
  inf_q.orientation[2] = INFINITY;
  EXPECT_EQ(odo.add(inf_q, &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kNonFinite);
  bot_core::pose_t long_q = pose(0, 0.0, 0.0, 0.0);
  long_q.orientation[0] = 2.0;
  EXPECT_EQ(odo.add(long_q, &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBadQuaternion);
  EXPECT_EQ(odo.add(pose(0, 2e6, 0.0, 0.0), &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBadPose);
  // A slightly unnormalised quaternion is renormalised.
  bot_core::pose_t near_q = pose(0, 0.0, 0.0, 0.0);
  near_q.orientation[0] = 1.005;
  EXPECT_EQ(odo.add(near_q, &why), PoseAddResult::kAccepted);
  EXPECT_EQ(why.reason, Reason::kNone);
  EXPECT_NEAR(Eigen::Quaterniond(odo.pose_at(0)->linear()).norm(), 1.0, 1e-12);
  ASSERT_EQ(odo.add(pose(10000, 0.01, 0.0, 0.0), &why), PoseAddResult::kAccepted);
  EXPECT_EQ(odo.add(pose(10000, 0.01, 0.0, 0.0), &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kDuplicate);
  EXPECT_EQ(odo.add(pose(5000, 0.005, 0.0, 0.0), &why), PoseAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kOutOfOrder);
  EXPECT_EQ(why.message, "bot_core.pose_t at 5000 us is older than the newest pose at 10000");

  EXPECT_EQ(odo.accepted(), 2);
  EXPECT_EQ(odo.size(), 2u);
  const ReasonCounter& r = odo.rejections();
  EXPECT_EQ(r.count(Reason::kNonFinite), 2);
  EXPECT_EQ(r.count(Reason::kBadQuaternion), 1);
  EXPECT_EQ(r.count(Reason::kBadPose), 1);
  EXPECT_EQ(r.count(Reason::kDuplicate), 1);
  EXPECT_EQ(r.count(Reason::kOutOfOrder), 1);
  EXPECT_EQ(odo.rejected(), 6);
}

TEST(PoseOdometry, AStreamThatStopsGivesNoDeltaBeyondItsNewestPose) {
  PoseOdometry odo;
  for (int i = 0; i <= 10; ++i) odo.add(pose(i * 10000, 0.01 * i, 0.0, 0.0));  // 100 Hz, 1 m/s
  EXPECT_EQ(odo.newest(), 100000);
  ASSERT_TRUE(odo.delta(0, 100000));
  EXPECT_NEAR(odo.delta(0, 100000)->T_prev_curr.translation().x(), 0.1, 1e-12);
  // The frame at 130 ms comes after the last pose: no delta (yet).
  EXPECT_FALSE(odo.delta(100000, 130000));
  EXPECT_FALSE(odo.take(100000, 130000));
  // The stream resumes after a pause shorter than max_gap_s: the bracket spans the pause.
  odo.add(pose(500000, 0.5, 0.0, 0.0));
  const auto resumed = odo.delta(100000, 300000);
  ASSERT_TRUE(resumed);
  EXPECT_NEAR(resumed->T_prev_curr.translation().x(), 0.2, 1e-12);
  // A pause longer than max_gap_s brackets nothing: no motion is invented across it.
  odo.add(pose(2000000, 0.5, 0.0, 0.0));
  EXPECT_FALSE(odo.pose_at(1000000));
  EXPECT_FALSE(odo.delta(500000, 1000000));
  // At the poses' own times the estimator's motion between them is the delta, pause or not.
  EXPECT_TRUE(odo.delta(500000, 2000000));
}

TEST(PoseOdometry, JumpsAreRefusedAndNoDeltaSpansThem) {
  PoseOdometry odo;  // max_speed 5 m/s, max_turn_rate 2π rad/s
  Rejection why;
  odo.add(pose(0, 0.0, 0.0, 0.0));
  odo.add(pose(10000, 0.01, 0.0, 0.0));
  // Wheel slip: 0.5 m in 10 ms (50 m/s).
  EXPECT_EQ(odo.add(pose(20000, 0.51, 0.0, 0.0), &why), PoseAddResult::kJump);
  EXPECT_EQ(why.reason, Reason::kOdometryJump);
  EXPECT_EQ(why.message.rfind("bot_core.pose_t at 20000 us jumps 0.500 m, 0.000 rad in 0.010 s", 0),
            0u)
      << why.message;
  odo.add(pose(30000, 0.52, 0.0, 0.0));
  EXPECT_EQ(odo.jumps(), 1);
  EXPECT_TRUE(odo.delta(0, 10000));            // before the jump
  EXPECT_FALSE(odo.delta(5000, 25000));        // across it: the frame falls back
  EXPECT_FALSE(odo.delta(15000, 25000));       // not bracketed across segments
  const auto after = odo.delta(20000, 30000);  // from the new origin on
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->T_prev_curr.translation().x(), 0.01, 1e-12);
  // A turn of 90° in 10 ms is a jump too (an estimator reset).
  EXPECT_EQ(odo.add(pose(40000, 0.53, 0.0, M_PI / 2), &why), PoseAddResult::kJump);
  EXPECT_EQ(odo.jumps(), 2);
  // A fast but plausible step is not: 4 m/s and 3 rad/s.
  EXPECT_EQ(odo.add(pose(50000, 0.53, 0.04, M_PI / 2 + 0.03), &why), PoseAddResult::kAccepted);
}

TEST(PoseOdometry, TheBufferIsBoundedAndConsumeKeepsTheBracket) {
  PoseOdometryConfig config;
  config.max_poses = 4;
  PoseOdometry odo(config);
  for (int i = 0; i < 10; ++i) odo.add(pose(i * 10000, 0.01 * i, 0.0, 0.0));
  EXPECT_EQ(odo.size(), 4u);
  EXPECT_EQ(odo.evicted(), 6);
  EXPECT_FALSE(odo.pose_at(50000));  // evicted
  EXPECT_TRUE(odo.pose_at(65000));
  // After the frame at 75 ms, the pose at 70 ms stays: it brackets 75 ms for the next delta.
  odo.consume(75000);
  EXPECT_EQ(odo.size(), 3u);
  const auto d = odo.delta(75000, 90000);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->T_prev_curr.translation().x(), 0.015, 1e-12);
  odo.reset();
  EXPECT_EQ(odo.size(), 0u);
  EXPECT_FALSE(odo.newest());
}

}  // namespace
