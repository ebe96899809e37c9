// raymcl-sim's wheel odometry: the body pose in an odom frame that starts at the first body
// pose, exact at the frame times without noise, drifting as a random walk per metre driven with
// noise, and jumping ahead at slip events; --wheel-* flags checked.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim_options.hpp"
#include "sim_trajectory.hpp"
#include "wheel_odometry.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

/// A robot driving at `speed` m/s along its x axis and turning at `turn` rad/s, frames at 10 Hz.
Trajectory drive(int frames, double speed, double turn) {
  Trajectory t;
  const Pose3d T_body_cam = default_T_body_cam();
  Pose3d T_map_body = make_pose_rpy(3.0, 2.0, 0.0, 0.0, 0.0, 0.4);
  for (int k = 0; k < frames; ++k) {
    t.utimes.push_back(5'000'000 + 100'000 * k);
    t.T_map_body.push_back(T_map_body);
    t.T_map_cam.push_back(T_map_body * T_body_cam);
    T_map_body = T_map_body * make_pose_rpy(0.1 * speed, 0.0, 0.0, 0.0, 0.0, 0.1 * turn);
  }
  return t;
}

Pose3d pose_of(const bot_core::pose_t& m) {
  return make_pose(
      {m.pos[0], m.pos[1], m.pos[2]},
      Eigen::Quaterniond(m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3]));
}

WheelOdometryOptions noise_free() {
  WheelOdometryOptions o;
  o.channel = "POSE_BODY";
  o.sigma_trans_per_metre = o.sigma_yaw_per_metre = o.sigma_yaw_per_radian = 0.0;
  return o;
}

TEST(WheelOdometry, WithoutNoiseItIsTheBodyPathFromItsStart) {
  const Trajectory t = drive(10, 0.5, 0.3);
  const auto stream = simulate_wheel_odometry(noise_free(), t, default_T_body_cam());
  // 100 Hz from the first frame to the last (0.9 s): 91 poses, each 10 ms apart.
  ASSERT_EQ(stream.size(), 91u);
  for (std::size_t j = 0; j < stream.size(); ++j) {
    EXPECT_EQ(stream[j].msg.utime, t.utimes.front() + 10'000 * static_cast<std::int64_t>(j));
    EXPECT_FALSE(stream[j].slipped);
  }
  // At every frame time (every 10th pose): exactly T_map_body(0)⁻¹·T_map_body(k).
  for (std::size_t k = 0; k < t.utimes.size(); ++k) {
    const Pose3d expected = t.T_map_body.front().inverse() * t.T_map_body[k];
    const Pose3d got = pose_of(stream[10 * k].msg);
    EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-9) << k;
    EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * expected.linear()).angle(), 1e-9);
  }
  // Between frames the body moves at constant velocity: its speed and turn rate are reported.
  EXPECT_NEAR(std::hypot(stream[15].msg.vel[0], stream[15].msg.vel[1]), 0.5, 1e-9);
  EXPECT_NEAR(stream[15].msg.rotation_rate[2], 0.3, 1e-9);
  EXPECT_THROW(simulate_wheel_odometry(
                   [] {
                     WheelOdometryOptions o;
                     o.rate_hz = 0.0;
                     return o;
                   }(),
                   t, default_T_body_cam()),
               std::invalid_argument);
}

TEST(WheelOdometry, NoiseIsARandomWalkPerMetre) {
  // 10 m straight at 1 m/s: the along-track error after the drive has σ = T·√10 (no heading
  // noise here, so nothing else adds to it).
  const Trajectory t = drive(101, 1.0, 0.0);
  WheelOdometryOptions o = noise_free();
  o.sigma_trans_per_metre = 0.02;
  double sum2_x = 0.0;
  const int seeds = 300;
  for (int seed = 1; seed <= seeds; ++seed) {
    o.seed = static_cast<std::uint64_t>(seed);
    const auto stream = simulate_wheel_odometry(o, t, default_T_body_cam());
    const double x = stream.back().msg.pos[0];
    sum2_x += (x - 10.0) * (x - 10.0);
  }
  const double sigma_x = std::sqrt(sum2_x / seeds);
  EXPECT_NEAR(sigma_x, 0.02 * std::sqrt(10.0), 0.2 * 0.02 * std::sqrt(10.0));
  // A given seed is one fixed stream.
  o.seed = 7;
  const auto a = simulate_wheel_odometry(o, t, default_T_body_cam());
  const auto b = simulate_wheel_odometry(o, t, default_T_body_cam());
  EXPECT_EQ(a.back().msg.pos[1], b.back().msg.pos[1]);
}

TEST(WheelOdometry, SlipsJumpAheadAndStay) {
  const Trajectory t = drive(101, 0.5, 0.0);  // 10 s at 0.5 m/s
  WheelOdometryOptions o = noise_free();
  o.slip_rate_hz = 1.0;
  o.slip_m = 0.3;
  const auto stream = simulate_wheel_odometry(o, t, default_T_body_cam());
  int slips = 0;
  for (std::size_t j = 1; j < stream.size(); ++j) {
    const double step =
        (pose_of(stream[j - 1].msg).inverse() * pose_of(stream[j].msg)).translation().x();
    if (stream[j].slipped) {
      ++slips;
      EXPECT_NEAR(step, 0.005 + 0.3, 1e-9);
    } else {
      EXPECT_NEAR(step, 0.005, 1e-9);
    }
  }
  // About one per second (Poisson over 10 s: 10 ± 3.2; this seed's count is fixed).
  EXPECT_GE(slips, 4);
  EXPECT_LE(slips, 18);
  EXPECT_NEAR(stream.back().msg.pos[0], 5.0 + 0.3 * slips, 1e-9);
}

TEST(WheelOdometry, FlagsAreChecked) {
  const auto parse = [](std::vector<const char*> args) {
    args.insert(args.begin(), "raymcl-sim");
    args.push_back("--map");
    args.push_back("x.ply");
    std::string help;
    return parse_sim_options(static_cast<int>(args.size()), args.data(), help);
  };
  const auto options = parse({"--wheel-odometry", "POSE_BODY", "--wheel-rate-hz", "50",
                              "--wheel-noise", "0.01,1,0.05", "--wheel-slip", "0.5,0.2"});
  ASSERT_TRUE(options);
  EXPECT_EQ(options->wheel.channel, "POSE_BODY");
  EXPECT_EQ(options->wheel.rate_hz, 50.0);
  EXPECT_EQ(options->wheel.sigma_trans_per_metre, 0.01);
  EXPECT_NEAR(options->wheel.sigma_yaw_per_metre, M_PI / 180.0, 1e-15);
  EXPECT_EQ(options->wheel.slip_rate_hz, 0.5);
  EXPECT_EQ(options->wheel.slip_m, 0.2);
  EXPECT_TRUE(parse({})->wheel.channel.empty());  // off by default
  const auto error_of = [&](std::vector<const char*> args) -> std::string {
    try {
      parse(std::move(args));
    } catch (const tools::UsageError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of({"--wheel-slip", "1"}), "--wheel-* flags need --wheel-odometry CHANNEL");
  EXPECT_EQ(error_of({"--wheel-odometry", "GROUND_TRUTH"}),
            "--wheel-odometry: channel GROUND_TRUTH is already the frames', VO's or truth's");
  EXPECT_EQ(error_of({"--wheel-odometry", "P", "--wheel-rate-hz", "0"}),
            "--wheel-rate-hz must be in (0, 1000]");
  EXPECT_EQ(error_of({"--wheel-odometry", "P", "--wheel-noise", "1,2"}).rfind("--wheel-noise", 0),
            0u);
}

}  // namespace
