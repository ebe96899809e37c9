#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "raymcl/estimate.hpp"
#include "raymcl/random.hpp"

using namespace raymcl;

namespace {

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

/// A level body at (x, y, z) heading along map yaw `yaw_deg`.
Pose3d body_at(double x, double y, double z, double yaw_deg) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(0.0, 0.0, yaw_deg * M_PI / 180.0);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace

TEST(AverageQuaternions, SymmetricSpreadGivesTheCentre) {
  const Eigen::Quaterniond centre(rpy_to_rotation(0.3, -0.2, 2.0));
  std::vector<Eigen::Quaterniond> qs;
  std::vector<double> w;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                      Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, -1)}) {
    for (double sign : {1.0, -1.0}) {
      qs.push_back(centre * about(axis, sign * 0.4));
      w.push_back(1.0 + axis.norm());  // pairs share a weight
    }
  }
  EXPECT_LT(angle_between(average_quaternions(qs, w), centre), 1e-12);

  // Sign flips (q and −q are one rotation) change nothing.
  for (std::size_t i = 0; i < qs.size(); i += 3) qs[i].coeffs() = -qs[i].coeffs();
  const Eigen::Quaterniond mean = average_quaternions(qs, w);
  EXPECT_LT(angle_between(mean, centre), 1e-12);
  EXPECT_GE(mean.w(), 0.0);
  EXPECT_NEAR(mean.norm(), 1.0, 1e-15);
}

TEST(AverageQuaternions, WeightsAreRespected) {
  // Two rotations 0 and θ about Z with weights w1, w2: the dominant eigenvector of
  // w1 q1q1ᵀ + w2 q2q2ᵀ is a rotation about Z by atan2(w2 sin θ, w1 + w2 cos θ).
  const double theta = 1.0;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const std::vector<Eigen::Quaterniond> qs = {Eigen::Quaterniond::Identity(), about(z, theta)};
  for (double w2 : {0.0, 0.25, 1.0, 3.0}) {
    const double expected = std::atan2(w2 * std::sin(theta), 1.0 + w2 * std::cos(theta));
    EXPECT_LT(angle_between(average_quaternions(qs, {1.0, w2}), about(z, expected)), 1e-12) << w2;
  }
  EXPECT_LT(angle_between(average_quaternions(qs, {0.0, 2.0}), qs[1]), 1e-12);
  EXPECT_THROW(average_quaternions(qs, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(average_quaternions(qs, {1.0}), std::invalid_argument);
  EXPECT_THROW(average_quaternions(qs, {1.0, -1.0}), std::invalid_argument);
}

TEST(WeightedMean, PositionCovarianceOfKnownSets) {
  const double a = 0.3;
  const Pose3d centre = make_pose_rpy(1.0, 2.0, 1.5, 0.1, 0.0, -1.0);
  std::vector<Pose3d> poses;
  for (double s : {1.0, -1.0}) {
    Pose3d p = centre;
    p.translation().x() += s * a;
    poses.push_back(p);
  }
  const PoseEstimate e = weighted_mean(poses, {0.5, 0.5});
  EXPECT_NEAR((e.T_map_body.translation() - centre.translation()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(e.covariance(0, 0), a * a, 1e-15);
  EXPECT_NEAR(e.covariance.norm() - e.covariance(0, 0), 0.0, 1e-15);  // everything else 0
  EXPECT_NEAR(e.weight, 1.0, 1e-15);

  // Unequal weights: points 0 and 1 on y with weights 1/4, 3/4 → mean 0.75, variance 3/16.
  const PoseEstimate f =
      weighted_mean({make_pose_rpy(0, 0, 0, 0, 0, 0), make_pose_rpy(0, 1, 0, 0, 0, 0)},
                    {0.5, 1.5});  // unnormalised is fine
  EXPECT_NEAR(f.T_map_body.translation().y(), 0.75, 1e-15);
  EXPECT_NEAR(f.covariance(1, 1), 3.0 / 16.0, 1e-15);
  EXPECT_NEAR(f.weight, 2.0, 1e-15);
}

TEST(WeightedMean, RotationCovarianceOfKnownSets) {
  const double theta = 0.2;
  const Eigen::Matrix3d R0 = rpy_to_rotation(0.0, 0.0, 0.7) * R_body_optical();
  std::vector<Pose3d> poses;
  for (double s : {1.0, -1.0}) {
    Pose3d p = Pose3d::Identity();
    p.linear() = Eigen::AngleAxisd(s * theta, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R0;
    poses.push_back(p);
  }
  const PoseEstimate e = weighted_mean(poses, {1.0, 1.0});
  EXPECT_NEAR((e.T_map_body.linear() - R0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(e.covariance(5, 5), theta * theta, 1e-12);  // yaw about map Z
  EXPECT_NEAR(e.covariance.norm() - e.covariance(5, 5), 0.0, 1e-12);

  // Rotations about map X (roll-like) land in slot 3; correlation with position in 0/3.
  poses.clear();
  for (double s : {1.0, -1.0}) {
    Pose3d p = Pose3d::Identity();
    p.linear() = Eigen::AngleAxisd(s * theta, Eigen::Vector3d::UnitX()).toRotationMatrix() * R0;
    p.translation() = Eigen::Vector3d(s * 0.5, 0, 0);
    poses.push_back(p);
  }
  const PoseEstimate g = weighted_mean(poses, {1.0, 1.0});
  EXPECT_NEAR(g.covariance(3, 3), theta * theta, 1e-12);
  EXPECT_NEAR(g.covariance(0, 3), 0.5 * theta, 1e-12);
  EXPECT_NEAR(g.covariance(3, 0), 0.5 * theta, 1e-12);
}

TEST(WeightedMean, GaussianCloudMatchesItsSpread) {
  RandomStream rng(17);
  const Pose3d centre = body_at(3.0, -2.0, 1.2, 40.0);
  std::vector<Pose3d> poses;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Vector6d twist;
    for (int k = 0; k < 3; ++k) twist(k) = rng.normal(0.0, 0.2);
    for (int k = 3; k < 6; ++k) twist(k) = rng.normal(0.0, 0.05);
    // Map-frame perturbation: rotation about map axes, translation in map coordinates.
    Pose3d p = centre;
    p.translation() += twist.head<3>();
    p.linear() = exp_twist(twist).linear() * centre.linear();
    poses.push_back(p);
  }
  const PoseEstimate e = weighted_mean(poses, std::vector<double>(n, 1.0));
  EXPECT_LT((e.T_map_body.translation() - centre.translation()).norm(), 0.01);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(e.covariance(k, k)), 0.2, 0.006) << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(std::sqrt(e.covariance(k, k)), 0.05, 0.0015) << k;
}

TEST(Clustering, TwoBlobsPickTheHeavier) {
  RandomStream rng(5);
  std::vector<Pose3d> poses;
  std::vector<double> weights;
  for (int i = 0; i < 200; ++i) {
    const bool second = i % 2 == 1;  // interleaved, so numbering follows the first particle
    const double cx = second ? 10.0 : 0.0;
    poses.push_back(body_at(cx + rng.uniform(-0.3, 0.3), 5.0 + rng.uniform(-0.3, 0.3), 1.2,
                            90.0 + rng.uniform(-5.0, 5.0)));
    weights.push_back(second ? 0.7 / 100 : 0.3 / 100);
  }
  std::vector<int> cluster_of;
  EXPECT_EQ(cluster_particles(poses, ClusterParams{}, cluster_of), 2);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(cluster_of[i], i % 2);  // deterministic numbering

  double mass = 0.0;
  int count = 0;
  const PoseEstimate e = heaviest_cluster_estimate(poses, weights, ClusterParams{}, &mass, &count);
  EXPECT_EQ(count, 2);
  EXPECT_NEAR(mass, 0.7, 1e-12);
  EXPECT_NEAR(e.weight, 0.7, 1e-12);
  EXPECT_NEAR(e.T_map_body.translation().x(), 10.0, 0.1);
  EXPECT_NEAR(e.T_map_body.translation().y(), 5.0, 0.1);
  EXPECT_NEAR(body_heading(e.T_map_body), M_PI / 2, 0.05);
  EXPECT_LT(e.covariance(0, 0), 0.05);
}

TEST(Clustering, NeighbourhoodAndYawWrap) {
  const ClusterParams params;  // 0.5 m, 30°
  std::vector<int> c;
  // Headings 359° and 1° sit in the last and first yaw cells: neighbours through the wrap.
  EXPECT_EQ(cluster_particles({body_at(0.1, 0.1, 0, 359.0), body_at(0.1, 0.1, 0, 1.0)}, params, c),
            1);
  // Opposite headings at one place: separate clusters.
  EXPECT_EQ(cluster_particles({body_at(0.1, 0.1, 0, 0.0), body_at(0.1, 0.1, 0, 180.0)}, params, c),
            2);
  // Diagonal cell neighbours (26-neighbourhood) join; a gap of one empty cell separates.
  EXPECT_EQ(cluster_particles({body_at(0.1, 0.1, 0, 10.0), body_at(0.6, 0.6, 0, 40.0)}, params, c),
            1);
  EXPECT_EQ(cluster_particles({body_at(0.1, 0.1, 0, 10.0), body_at(1.1, 0.1, 0, 10.0)}, params, c),
            2);
  // Negative coordinates: cells −1 and 0 touch.
  EXPECT_EQ(
      cluster_particles({body_at(-0.1, -0.1, 0, 10.0), body_at(0.1, 0.1, 0, 10.0)}, params, c), 1);
  // A chain of touching cells is one cluster however long.
  std::vector<Pose3d> chain;
  for (int i = 0; i < 40; ++i) chain.push_back(body_at(0.45 * i, 0.0, 0.0, 7.0 * i));
  EXPECT_EQ(cluster_particles(chain, params, c), 1);
  EXPECT_EQ(cluster_particles({}, params, c), 0);
  ClusterParams bad;
  bad.cell_xy = 0.0;
  EXPECT_THROW(cluster_particles(chain, bad, c), std::invalid_argument);
}

TEST(Clustering, SingleClusterEqualsWeightedMean) {
  const std::vector<Pose3d> poses = {body_at(0.1, 0.1, 1, 10), body_at(0.3, 0.2, 1, 20),
                                     body_at(0.2, 0.4, 1.1, 15)};
  const std::vector<double> w = {0.2, 0.5, 0.3};
  double mass = 0.0;
  const PoseEstimate a = heaviest_cluster_estimate(poses, w, ClusterParams{}, &mass);
  const PoseEstimate b = weighted_mean(poses, w);
  EXPECT_NEAR(mass, 1.0, 1e-15);
  EXPECT_NEAR((a.T_map_body.matrix() - b.T_map_body.matrix()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.covariance - b.covariance).norm(), 0.0, 1e-15);
}

TEST(Clustering, EqualsBruteForceComponentsOnRandomClouds) {
  // The hash-grid union-find against the definition: cells touch when every index differs by at
  // most 1 (yaw modulo its cell count); clusters are numbered by their first particle.
  for (const double cell_yaw : {30.0, 120.0, 180.0, 360.0}) {
    ClusterParams params;
    params.cell_yaw_deg = cell_yaw;
    const int yaw_cells = static_cast<int>(std::ceil(360.0 / cell_yaw));
    RandomStream rng(static_cast<std::uint64_t>(cell_yaw));
    std::vector<Pose3d> poses;
    for (int i = 0; i < 400; ++i)
      poses.push_back(
          body_at(rng.uniform(-8.0, 8.0), rng.uniform(-6.0, 6.0), 1.0, rng.uniform(0.0, 360.0)));
    std::vector<int> got;
    const int clusters = cluster_particles(poses, params, got);

    struct Cell {
      long x, y, yaw;
    };
    std::vector<Cell> cell(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      double yaw_deg = body_heading(poses[i]) * 180.0 / M_PI;
      if (yaw_deg < 0.0) yaw_deg += 360.0;
      if (yaw_deg >= 360.0) yaw_deg -= 360.0;
      cell[i] = {static_cast<long>(std::floor(poses[i].translation().x() / params.cell_xy)),
                 static_cast<long>(std::floor(poses[i].translation().y() / params.cell_xy)),
                 std::min<long>(static_cast<long>(yaw_deg / cell_yaw), yaw_cells - 1)};
    }
    const auto touch = [&](const Cell& a, const Cell& b) {
      const long dyaw = ((a.yaw - b.yaw) % yaw_cells + yaw_cells) % yaw_cells;
      return std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1 &&
             (dyaw <= 1 || dyaw == yaw_cells - 1);
    };
    std::vector<int> want(poses.size(), -1);
    int labels = 0;
    for (std::size_t seed = 0; seed < poses.size(); ++seed) {
      if (want[seed] >= 0) continue;
      want[seed] = labels;
      std::vector<std::size_t> stack = {seed};
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t j = 0; j < poses.size(); ++j)
          if (want[j] < 0 && touch(cell[i], cell[j])) {
            want[j] = labels;
            stack.push_back(j);
          }
      }
      ++labels;
    }
    EXPECT_EQ(clusters, labels) << cell_yaw;
    EXPECT_EQ(got, want) << cell_yaw;
    EXPECT_GT(labels, 1) << cell_yaw;  // the test means something
  }
}

TEST(Estimate, AttachedFrameCarriesTheCovarianceThroughItsOffset) {
  // A body with yaw uncertainty only: a camera 1 m ahead of it swings sideways by 1 m per
  // radian, so its y variance is the yaw variance, and its rotation covariance is the body's.
  PoseEstimate body;
  body.T_map_body = body_at(2.0, 3.0, 1.0, 0.0);
  body.covariance(5, 5) = 0.01;
  Pose3d T_body_x = Pose3d::Identity();
  T_body_x.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  const PoseEstimate camera = attached_estimate(body, T_body_x);
  EXPECT_NEAR((camera.T_map_body.translation() - Eigen::Vector3d(3.0, 3.0, 1.0)).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(camera.covariance(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(camera.covariance(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(camera.covariance(5, 5), 0.01, 1e-12);
  EXPECT_NEAR(camera.covariance(1, 5), 0.01, 1e-12);  // sideways and yaw move together
  // Without an offset nothing changes.
  const PoseEstimate same = attached_estimate(body, Pose3d::Identity());
  EXPECT_NEAR((same.covariance - body.covariance).norm(), 0.0, 1e-15);
}
