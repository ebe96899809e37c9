// MotionProfile: constant speed without acceleration; with it, a trapezoid (or a triangle for a
// short move) that starts and ends at rest, never exceeds the speed or the acceleration, and
// covers exactly the distance.
#include <gtest/gtest.h>

#include <cmath>

#include "motion_profile.hpp"

using raymcl::sim::MotionProfile;

TEST(MotionProfile, WithoutAccelerationMovesAtConstantSpeedFromTheStart) {
  const MotionProfile p(3.0, 0.6, 0.0);
  EXPECT_DOUBLE_EQ(p.duration(), 5.0);
  EXPECT_DOUBLE_EQ(p.at(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.at(2.5), 1.5);
  EXPECT_DOUBLE_EQ(p.at(9.0), 3.0);
  EXPECT_DOUBLE_EQ(p.speed_at(0.0), 0.6);
}

TEST(MotionProfile, TrapezoidReachesSpeedAndStopsAtRest) {
  // 0.6 m/s at 0.5 m/s²: 1.2 s and 0.36 m per ramp, 2.28 m at cruise.
  const MotionProfile p(3.0, 0.6, 0.5);
  EXPECT_NEAR(p.duration(), 2 * 1.2 + 2.28 / 0.6, 1e-12);
  EXPECT_NEAR(p.at(1.2), 0.36, 1e-12);
  EXPECT_NEAR(p.at(p.duration() - 1.2), 3.0 - 0.36, 1e-12);
  EXPECT_DOUBLE_EQ(p.at(p.duration()), 3.0);
  EXPECT_DOUBLE_EQ(p.speed_at(0.0), 0.0);
  EXPECT_NEAR(p.speed_at(p.duration()), 0.0, 1e-12);
  // Position is continuous and its finite-difference speed and acceleration stay in bounds.
  const double dt = 1e-3;
  double previous_speed = 0.0;
  for (double t = dt; t <= p.duration(); t += dt) {
    const double speed = (p.at(t) - p.at(t - dt)) / dt;
    EXPECT_LE(speed, 0.6 + 1e-9) << t;
    EXPECT_NEAR(speed, p.speed_at(t - 0.5 * dt), 1e-3) << t;
    EXPECT_LE(std::abs(speed - previous_speed), 0.5 * dt + 1e-6) << t;
    previous_speed = speed;
  }
}

TEST(MotionProfile, ShortMoveIsATriangleBelowFullSpeed) {
  const MotionProfile p(0.2, 0.6, 0.5);  // 2 × 0.36 m of ramps do not fit in 0.2 m
  EXPECT_NEAR(p.duration(), 2.0 * std::sqrt(0.2 / 0.5), 1e-12);
  EXPECT_NEAR(p.at(0.5 * p.duration()), 0.1, 1e-12);
  EXPECT_NEAR(p.speed_at(0.5 * p.duration()), std::sqrt(0.5 * 0.2), 1e-12);
  EXPECT_LT(p.speed_at(0.5 * p.duration()), 0.6);
}

TEST(MotionProfile, RejectsBadArguments) {
  EXPECT_THROW(MotionProfile(-1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(MotionProfile(1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(MotionProfile(1.0, 1.0, -0.1), std::invalid_argument);
  EXPECT_DOUBLE_EQ(MotionProfile(0.0, 1.0, 1.0).duration(), 0.0);
}
