// VO accumulation between processed depth frames (docs/filter.md "Prediction", §4 fovis.update_t).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fovis/update_t.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/service/odometry_accumulator.hpp"

namespace {

using raymcl::Matrix6d;
using raymcl::Pose3d;
using raymcl::service::OdometryAccumulator;
using raymcl::service::OdometryAddResult;
using raymcl::service::Reason;
using raymcl::service::Rejection;

fovis::update_t update(std::int64_t prev, std::int64_t curr, const Pose3d& T,
                       double cov_diag = 1e-4) {
  fovis::update_t u{};
  u.prev_timestamp = prev;
  u.timestamp = curr;
  const Eigen::Quaterniond q(T.rotation());
  u.translation[0] = T.translation().x();
  u.translation[1] = T.translation().y();
  u.translation[2] = T.translation().z();
  u.rotation[0] = q.w();
  u.rotation[1] = q.x();
  u.rotation[2] = q.y();
  u.rotation[3] = q.z();
  for (int i = 0; i < 6; ++i) u.covariance[i][i] = cov_diag;
  u.estimate_status = fovis::update_t::ESTIMATE_VALID;
  return u;
}

/// T·exp(ξ) to first order: translation v and rotation vector ω applied independently.
Pose3d perturb(const raymcl::Vector6d& xi) {
  Pose3d P = Pose3d::Identity();
  P.translation() = xi.head<3>();
  const double angle = xi.tail<3>().norm();
  if (angle > 0) P.linear() = Eigen::AngleAxisd(angle, xi.tail<3>() / angle).toRotationMatrix();
  return P;
}

/// ξ with T' = T·exp(ξ), to first order: (Rᵀ(t' − t), log(Rᵀ R')).
raymcl::Vector6d local_error(const Pose3d& T, const Pose3d& T2) {
  raymcl::Vector6d e;
  e.head<3>() = T.rotation().transpose() * (T2.translation() - T.translation());
  const Eigen::AngleAxisd aa(T.rotation().transpose() * T2.rotation());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

const Pose3d kA = raymcl::make_pose_rpy(0.10, 0.00, 0.02, 0.01, 0.00, 0.05);
const Pose3d kB = raymcl::make_pose_rpy(0.05, -0.02, 0.10, 0.00, 0.03, -0.02);
const Pose3d kC = raymcl::make_pose_rpy(-0.03, 0.01, 0.08, -0.02, 0.01, 0.10);

TEST(OdometryAccumulator, ComposesThreeDeltas) {
  OdometryAccumulator acc;
  EXPECT_EQ(acc.add(update(100, 200, kA)), OdometryAddResult::kAccepted);
  EXPECT_EQ(acc.add(update(200, 300, kB)), OdometryAddResult::kAccepted);
  EXPECT_EQ(acc.add(update(300, 400, kC)), OdometryAddResult::kAccepted);
  const auto odo = acc.take(100, 400);
  ASSERT_TRUE(odo.has_value());
  const Pose3d expected = kA * kB * kC;
  EXPECT_TRUE(odo->T_prev_curr.isApprox(expected, 1e-12));
  ASSERT_TRUE(odo->covariance.has_value());
  // First-order propagation checked against a numeric Jacobian of the product with respect to
  // a right perturbation of each factor (the convention of motion_model.hpp).
  Matrix6d expected_cov = Matrix6d::Zero();
  const Pose3d factors[3] = {kA, kB, kC};
  for (int k = 0; k < 3; ++k) {
    Matrix6d J;
    for (int j = 0; j < 6; ++j) {
      const double eps = 1e-6;
      raymcl::Vector6d xi = raymcl::Vector6d::Zero();
      xi(j) = eps;
      const auto product = [&](const raymcl::Vector6d& x) {
        Pose3d P = Pose3d::Identity();
        for (int i = 0; i < 3; ++i) P = P * factors[i] * (i == k ? perturb(x) : Pose3d::Identity());
        return P;
      };
      J.col(j) =
          (local_error(expected, product(xi)) - local_error(expected, product(-xi))) / (2 * eps);
    }
    expected_cov += J * (Matrix6d::Identity() * 1e-4) * J.transpose();
  }
  EXPECT_TRUE(odo->covariance->isApprox(expected_cov, 1e-6)) << *odo->covariance;
  EXPECT_EQ(acc.size(), 0u);  // consumed
}

TEST(OdometryAccumulator, SingleStepAndSubIntervals) {
  OdometryAccumulator acc;
  acc.add(update(100, 200, kA));
  acc.add(update(200, 300, kB));
  const auto second = acc.compose(200, 300);  // compose() does not consume
  ASSERT_TRUE(second.has_value());
  EXPECT_TRUE(second->T_prev_curr.isApprox(kB, 1e-12));
  EXPECT_FALSE(acc.compose(100, 250).has_value());  // no update ends at 250
  EXPECT_FALSE(acc.compose(150, 300).has_value());  // none starts at 150
  EXPECT_FALSE(acc.compose(100, 400).has_value());  // chain ends at 300
  EXPECT_FALSE(acc.compose(300, 100).has_value());
  const auto first = acc.take(100, 200);
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->T_prev_curr.isApprox(kA, 1e-12));
  EXPECT_EQ(acc.size(), 1u);
}

TEST(OdometryAccumulator, NonFiniteRejected) {
  OdometryAccumulator acc;
  auto u = update(100, 200, kA);
  u.translation[1] = std::numeric_limits<double>::quiet_NaN();
  Rejection why;
  EXPECT_EQ(acc.add(u, &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kNonFinite);
  u = update(100, 200, kA);
  u.rotation[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(acc.add(u, &why), OdometryAddResult::kRejected);
  EXPECT_EQ(acc.rejections().count(Reason::kNonFinite), 2);
  EXPECT_FALSE(acc.take(100, 200).has_value());
}

TEST(OdometryAccumulator, QuaternionNormalisedOrRejected) {
  OdometryAccumulator acc;
  auto u = update(100, 200, kA);
  for (double& c : u.rotation) c *= 1.004;  // slightly off: renormalised
  EXPECT_EQ(acc.add(u), OdometryAddResult::kAccepted);
  const auto odo = acc.compose(100, 200);
  ASSERT_TRUE(odo.has_value());
  EXPECT_TRUE(odo->T_prev_curr.isApprox(kA, 1e-12));
  u = update(200, 300, kB);
  for (double& c : u.rotation) c *= 2.0;
  Rejection why;
  EXPECT_EQ(acc.add(u, &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBadQuaternion);
  u = update(200, 300, kB);
  for (double& c : u.rotation) c = 0.0;
  EXPECT_EQ(acc.add(u, &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBadQuaternion);
}

TEST(OdometryAccumulator, OrderingRules) {
  OdometryAccumulator acc;
  Rejection why;
  ASSERT_EQ(acc.add(update(200, 300, kB)), OdometryAddResult::kAccepted);
  EXPECT_EQ(acc.add(update(200, 300, kB), &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kDuplicate);
  EXPECT_EQ(acc.add(update(100, 200, kA), &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kOutOfOrder);
  EXPECT_EQ(acc.add(update(250, 350, kA), &why), OdometryAddResult::kRejected);  // overlaps
  EXPECT_EQ(why.reason, Reason::kOutOfOrder);
  EXPECT_EQ(acc.add(update(400, 400, kA), &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBackwards);
  EXPECT_EQ(acc.add(update(500, 450, kA), &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kBackwards);
  // A gap is allowed (VO restarted); it just breaks chains across it.
  EXPECT_EQ(acc.add(update(400, 500, kC)), OdometryAddResult::kAccepted);
  EXPECT_FALSE(acc.compose(200, 500).has_value());
  EXPECT_TRUE(acc.take(200, 300).has_value());
  // Ends at or before the consumed frame: stale.
  EXPECT_EQ(acc.add(update(250, 300, kA), &why), OdometryAddResult::kRejected);
  EXPECT_EQ(why.reason, Reason::kStale);
  EXPECT_EQ(acc.rejected(), 6);
  EXPECT_EQ(acc.rejections().count(Reason::kOutOfOrder), 2);
  EXPECT_EQ(acc.accepted(), 2);
}

TEST(OdometryAccumulator, InvalidStatusGivesNothing) {
  OdometryAccumulator acc;
  auto u = update(100, 200, kA);
  u.estimate_status = fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES;
  Rejection why;
  EXPECT_EQ(acc.add(u, &why), OdometryAddResult::kNotValid);
  EXPECT_EQ(acc.not_valid(), 1);
  EXPECT_EQ(acc.rejected(), 0);  // not an error
  EXPECT_FALSE(acc.take(100, 200).has_value());
  // An invalid link in the middle breaks the chain.
  acc.add(update(200, 300, kA));
  u = update(300, 400, kB);
  u.estimate_status = fovis::update_t::NO_DATA;
  acc.add(u);
  acc.add(update(400, 500, kC));
  EXPECT_FALSE(acc.compose(200, 500).has_value());
  EXPECT_TRUE(acc.compose(400, 500).has_value());
}

TEST(OdometryAccumulator, BadCovarianceTreatedAsAbsent) {
  OdometryAccumulator acc;
  auto nan_cov = update(100, 200, kA);
  nan_cov.covariance[2][3] = std::numeric_limits<double>::quiet_NaN();
  auto asym = update(200, 300, kB);
  asym.covariance[0][1] = 1e-3;
  auto neg = update(300, 400, kC);
  neg.covariance[4][4] = -1e-3;
  for (const auto& u : {nan_cov, asym, neg}) EXPECT_EQ(acc.add(u), OdometryAddResult::kAccepted);
  EXPECT_EQ(acc.covariance_dropped(), 3);
  for (std::int64_t t : {100, 200, 300}) {
    const auto odo = acc.compose(t, t + 100);
    ASSERT_TRUE(odo.has_value());
    EXPECT_FALSE(odo->covariance.has_value());
  }
  // One link without covariance makes the composition's covariance absent too.
  acc.add(update(400, 500, kA));
  EXPECT_TRUE(acc.compose(400, 500)->covariance.has_value());
  EXPECT_FALSE(acc.compose(300, 500)->covariance.has_value());
}

TEST(OdometryAccumulator, BoundedMemory) {
  raymcl::service::OdometryAccumulatorConfig cfg;
  cfg.max_updates = 8;
  OdometryAccumulator acc(cfg);
  for (int i = 0; i < 100; ++i) acc.add(update(i * 10, i * 10 + 10, kA));
  EXPECT_EQ(acc.size(), 8u);
  EXPECT_EQ(acc.evicted(), 92);
  EXPECT_FALSE(acc.compose(0, 1000).has_value());
  EXPECT_TRUE(acc.compose(920, 1000).has_value());
  acc.reset();
  EXPECT_EQ(acc.size(), 0u);
}

TEST(ValidCovariance, Cases) {
  Matrix6d c = Matrix6d::Identity() * 1e-3;
  EXPECT_TRUE(raymcl::service::valid_covariance(c));
  EXPECT_TRUE(raymcl::service::valid_covariance(Matrix6d::Zero()));
  c(0, 1) = c(1, 0) = 2e-3;  // symmetric but indefinite
  EXPECT_FALSE(raymcl::service::valid_covariance(c));
}

}  // namespace

TEST(OdometryAccumulator, InterpolatesInsideUpdatesForARigsOtherCameras) {
  // VO at camera 0's frames (0, 100] (100, 200]; camera 1's frames at 50 and 150 fall inside.
  raymcl::service::OdometryAccumulatorConfig config;
  config.interpolate_within_updates = true;
  OdometryAccumulator acc(config);
  const Pose3d step = raymcl::make_pose_rpy(0.10, 0.02, 0.0, 0.0, 0.0, 0.2);  // 10 cm, 0.2 rad
  ASSERT_EQ(acc.add(update(0, 100, step)), OdometryAddResult::kAccepted);
  ASSERT_EQ(acc.add(update(100, 200, step)), OdometryAddResult::kAccepted);
  // Whole updates compose exactly as without interpolation.
  const auto whole = acc.compose(0, 200);
  ASSERT_TRUE(whole);
  EXPECT_TRUE(whole->T_prev_curr.isApprox(step * step, 1e-12));
  // Half of one update: half the rotation angle and half the translation.
  const auto half = acc.compose(0, 50);
  ASSERT_TRUE(half);
  EXPECT_NEAR(Eigen::AngleAxisd(half->T_prev_curr.rotation()).angle(), 0.1, 1e-9);
  EXPECT_TRUE(half->T_prev_curr.translation().isApprox(0.5 * step.translation(), 1e-12));
  ASSERT_TRUE(half->covariance);
  EXPECT_NEAR((*half->covariance)(0, 0), 0.5e-4, 1e-12);
  // Across the boundary: (50, 150] is the second half of one and the first of the next, and
  // the pieces chain back to the whole: (0, 50] · (50, 150] · (150, 200] = (0, 200].
  const auto middle = acc.compose(50, 150);
  const auto tail = acc.compose(150, 200);
  ASSERT_TRUE(middle && tail);
  EXPECT_TRUE(
      (half->T_prev_curr * middle->T_prev_curr * tail->T_prev_curr).isApprox(step * step, 1e-9));
  EXPECT_NEAR(Eigen::AngleAxisd(middle->T_prev_curr.rotation()).angle(), 0.2, 1e-9);
  // Inside one update, and after consuming camera 1's frame at 50 the rest is still there.
  ASSERT_TRUE(acc.compose(20, 70));
  acc.consume(50);
  ASSERT_TRUE(acc.compose(50, 100));
  // Not covered: beyond the newest update, or a gap.
  EXPECT_FALSE(acc.compose(150, 250));
  ASSERT_EQ(acc.add(update(300, 400, step)), OdometryAddResult::kAccepted);
  EXPECT_FALSE(acc.compose(150, 350));
  // Off (the default), ends must be update stamps.
  OdometryAccumulator exact;
  ASSERT_EQ(exact.add(update(0, 100, step)), OdometryAddResult::kAccepted);
  EXPECT_FALSE(exact.compose(0, 50));
  EXPECT_TRUE(exact.compose(0, 100));
}
