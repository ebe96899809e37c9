// Generated walks: a hand-held camera keeps to its free space and heights with the body behind it
// on the mount; a robot's body is level (roll and pitch exactly 0) at a constant height, moves
// with bounded acceleration and carries the camera on its mount with the margin kept; 30 Hz is
// the 10 Hz walk sampled three times as often; kidnaps jump far, face any way, and leave the walk
// before them as it was.
#include <gtest/gtest.h>

#include <cmath>

#include "path_generator.hpp"
#include "sim_test_maps.hpp"
#include "usage_error.hpp"
#include "walk_space.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

FrameTiming frames_at(int frames, double rate_hz) {
  FrameTiming t;
  t.frames = frames;
  t.rate_hz = rate_hz;
  return t;
}

double heading_of(const Pose3d& T_map_body) {
  return std::atan2(T_map_body.linear()(1, 0), T_map_body.linear()(0, 0));
}

/// Where the walk itself is at frame k: the hand-held camera, or the robot's body.
Eigen::Vector2d walkpoint_xy(const GeneratedPath& p, const PlatformOptions& platform, int k) {
  const auto i = static_cast<std::size_t>(k);
  return (platform.kind == PlatformKind::kRobot ? p.T_map_body[i] : p.T_map_cam[i])
      .translation()
      .head<2>();
}

PlatformOptions tilted_robot() {
  PlatformOptions p;
  p.kind = PlatformKind::kRobot;
  p.body_height_m = 0.1;
  p.T_body_cam = mount_from_xyz_rpy_deg({0.2, 0.0, 0.5, -110, 5, -90});
  return p;
}

}  // namespace

TEST(PathGenerator, HandheldCameraKeepsToItsSpaceAndTheBodyFollowsOnTheMount) {
  PathOptions path;
  path.seed = 3;
  PlatformOptions platform;
  platform.T_body_cam = mount_from_xyz_rpy_deg({0.05, -0.1, 0.2, -100, 3, -85});
  const WalkSpace space(test::office_map(), path, platform);
  const GeneratedPath walk = generate_path(space, path, platform, frames_at(400, 30.0));
  ASSERT_EQ(walk.T_map_cam.size(), 400u);
  ASSERT_EQ(walk.T_map_body.size(), 400u);
  for (std::size_t k = 0; k < walk.T_map_cam.size(); ++k) {
    const Eigen::Vector3d p = walk.T_map_cam[k].translation();
    ASSERT_TRUE(space.free_space().contains(p.x(), p.y())) << k;
    const double height = p.z() - space.free_space().floor_at(p.x(), p.y());
    EXPECT_GE(height, 1.0 - 1e-9);
    EXPECT_LE(height, 1.8 + 1e-9);
    const Pose3d camera = walk.T_map_body[k] * platform.T_body_cam;
    EXPECT_LT((camera.matrix() - walk.T_map_cam[k].matrix()).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(PathGenerator, RobotBodyIsLevelAtAConstantHeightAndMovesSmoothly) {
  PathOptions path;
  path.seed = 5;
  path.speed_mps = 0.8;
  const PlatformOptions platform = tilted_robot();
  const double rate = 30.0;
  const WalkSpace space(test::office_map(), path, platform);
  const GeneratedPath walk = generate_path(space, path, platform, frames_at(900, rate));
  ASSERT_EQ(walk.T_map_body.size(), 900u);
  const double z0 = walk.T_map_body.front().translation().z();
  EXPECT_DOUBLE_EQ(z0, 0.1);  // the office floor is at z = 0
  double max_speed = 0.0;
  for (std::size_t k = 0; k < walk.T_map_body.size(); ++k) {
    const Pose3d& T = walk.T_map_body[k];
    // Level: the rotation is about Z alone, exactly.
    EXPECT_EQ(T.linear()(2, 0), 0.0) << k;
    EXPECT_EQ(T.linear()(2, 1), 0.0) << k;
    EXPECT_EQ(T.linear()(0, 2), 0.0) << k;
    EXPECT_EQ(T.linear()(1, 2), 0.0) << k;
    EXPECT_EQ(T.linear()(2, 2), 1.0) << k;
    EXPECT_EQ(T.translation().z(), z0) << k;
    const Pose3d camera = T * platform.T_body_cam;
    EXPECT_LT((camera.matrix() - walk.T_map_cam[k].matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(walk.T_map_cam[k].translation().z(), 0.6, 1e-12);
    // The camera itself keeps the margin from every surface, in 32 directions.
    const Eigen::Vector3f c = walk.T_map_cam[k].translation().cast<float>();
    for (int j = 0; j < 32; ++j) {
      const double a = 2 * M_PI * j / 32;
      const float d =
          test::office_map().cast_ray(c, Eigen::Vector3f(std::cos(a), std::sin(a), 0), 5.f);
      ASSERT_GE(d, 0.4f * 0.97f) << k << " direction " << j;
    }
    if (k >= 2) {
      const Eigen::Vector2d v1 =
          (T.translation() - walk.T_map_body[k - 1].translation()).head<2>() * rate;
      const Eigen::Vector2d v0 =
          (walk.T_map_body[k - 1].translation() - walk.T_map_body[k - 2].translation()).head<2>() *
          rate;
      max_speed = std::max(max_speed, v1.norm());
      EXPECT_LE(v1.norm(), 0.8 + 1e-9) << k;
      // Accelerates at 0.5 m/s² at most (a corner joins two ramps through rest).
      EXPECT_LE((v1 - v0).norm() * rate, 0.5 + 1e-6) << k;
      const double w1 = wrap_angle(heading_of(T) - heading_of(walk.T_map_body[k - 1])) * rate;
      const double w0 =
          wrap_angle(heading_of(walk.T_map_body[k - 1]) - heading_of(walk.T_map_body[k - 2])) *
          rate;
      EXPECT_LE(std::abs(w1), M_PI / 3 + 1e-9) << k;
      EXPECT_LE(std::abs(w1 - w0) * rate, 120 * M_PI / 180 + 1e-6) << k;
    }
  }
  EXPECT_GT(max_speed, 0.75) << "reaches its speed on long legs";
}

TEST(PathGenerator, ThirtyHertzIsTheTenHertzWalkSampledThriceAsOften) {
  PathOptions path;
  path.seed = 9;
  path.length_m = 25.0;
  FrameTiming ten, thirty;
  ten.rate_hz = 10.0;
  thirty.rate_hz = 30.0;
  const WalkSpace space(test::office_map(), path, PlatformOptions{});
  const GeneratedPath a = generate_path(space, path, PlatformOptions{}, ten);
  const GeneratedPath b = generate_path(space, path, PlatformOptions{}, thirty);
  ASSERT_GT(a.T_map_cam.size(), 300u);
  ASSERT_GE(b.T_map_cam.size(), 3 * a.T_map_cam.size() - 3);
  for (std::size_t k = 0; k < a.T_map_cam.size(); ++k)
    EXPECT_LT((a.T_map_cam[k].matrix() - b.T_map_cam[3 * k].matrix()).cwiseAbs().maxCoeff(), 1e-9)
        << k;
}

TEST(PathGenerator, KidnapsJumpFarFacingAnyWayAndLeaveTheWalkBeforeAsItWas) {
  const double rate = 30.0;
  double most_turn = 0.0, least_turn = M_PI;
  int positive = 0, negative = 0;
  for (const PlatformOptions& platform : {PlatformOptions{}, tilted_robot()}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      PathOptions path;
      path.seed = seed;
      const WalkSpace space(test::office_map(), path, platform);
      const GeneratedPath plain = generate_path(space, path, platform, frames_at(600, rate));
      path.kidnap.times_s = {4.0, 9.5, 15.0};
      path.kidnap.min_distance_m = 10.0;
      const GeneratedPath kidnapped = generate_path(space, path, platform, frames_at(600, rate));
      ASSERT_EQ(kidnapped.kidnaps.size(), 3u);
      EXPECT_EQ(kidnapped.kidnaps[0].frame, 120);
      EXPECT_EQ(kidnapped.kidnaps[1].frame, 285);
      EXPECT_EQ(kidnapped.kidnaps[2].frame, 450);
      for (int k = 0; k < 120; ++k)
        ASSERT_TRUE(kidnapped.T_map_cam[k].isApprox(plain.T_map_cam[k], 0.0)) << "frame " << k;
      for (const KidnapEvent& e : kidnapped.kidnaps) {
        const Pose3d& before = kidnapped.T_map_body[static_cast<std::size_t>(e.frame - 1)];
        const Pose3d& after = kidnapped.T_map_body[static_cast<std::size_t>(e.frame)];
        const double jump = (after.translation() - before.translation()).head<2>().norm();
        EXPECT_GE(jump, 10.0) << "seed " << seed << " frame " << e.frame;
        EXPECT_NEAR(e.distance_m, jump, 1e-12);
        EXPECT_NEAR(e.heading_change_rad, wrap_angle(heading_of(after) - heading_of(before)),
                    1e-12);
        EXPECT_NEAR(e.time_s, (e.frame - 0.5) / rate, 1e-12);
        // Landed in the free space, where the walk goes on.
        EXPECT_TRUE(space.free_space().contains(e.to.x(), e.to.y()));
        EXPECT_LT((walkpoint_xy(kidnapped, platform, e.frame) - e.to).norm(), 0.8 / rate + 1e-9);
        most_turn = std::max(most_turn, std::abs(e.heading_change_rad));
        least_turn = std::min(least_turn, std::abs(e.heading_change_rad));
        (e.heading_change_rad > 0 ? positive : negative)++;
        // The frames in between are ordinary walking.
        if (&e != &kidnapped.kidnaps.back()) {
          const auto next = static_cast<std::size_t>((&e + 1)->frame);
          for (std::size_t k = static_cast<std::size_t>(e.frame) + 1; k < next; ++k)
            ASSERT_LT(
                (kidnapped.T_map_body[k].translation() - kidnapped.T_map_body[k - 1].translation())
                    .head<2>()
                    .norm(),
                0.6 / rate + 1e-9);
        }
      }
    }
  }
  // 24 kidnaps, headings uniform: both ways, some nearly reversed, some nearly straight on.
  EXPECT_GT(most_turn, 2.0);
  EXPECT_LT(least_turn, 1.0);
  EXPECT_GE(positive, 5);
  EXPECT_GE(negative, 5);
}

TEST(PathGenerator, KidnapTimesMustFitTheWalk) {
  PathOptions path;
  path.kidnap.times_s = {30.0};
  const WalkSpace space(test::office_map(), path, PlatformOptions{});
  EXPECT_THROW(generate_path(space, path, PlatformOptions{}, frames_at(100, 10.0)),
               tools::UsageError);
  path.kidnap.times_s = {0.0};
  EXPECT_THROW(generate_path(space, path, PlatformOptions{}, frames_at(100, 10.0)),
               tools::UsageError);
  path.kidnap.times_s = {1.95, 2.0};  // both before frame 20
  EXPECT_THROW(generate_path(space, path, PlatformOptions{}, frames_at(100, 10.0)),
               tools::UsageError);
  path.kidnap.times_s = {2.0};
  path.kidnap.min_distance_m = 80.0;  // more than the office's diagonal
  EXPECT_THROW(generate_path(space, path, PlatformOptions{}, frames_at(100, 10.0)),
               std::runtime_error);
}
