#pragma once
/// \file wheel_odometry.hpp
/// Simulated wheel odometry (bot_core.pose_t, docs/lcm_interface.md "Odometry inputs"): the body
/// pose T_odom_body a robot's wheel/IMU estimator publishes at its own rate (50-200 Hz), in an
/// odom frame that starts at the first body pose and drifts: each step's true body motion gets
/// noise whose variance grows per metre driven and per radian turned (integrated, so the error
/// grows as a random walk along the path), an optional scale error, and slip events — a wheel
/// spins and the odometry jumps ahead by a slip distance within one step, never to come back.
///
/// The motion between two frames is the one raymcl-sim's VO sees (seen_camera_motion, so a
/// kidnap is not seen either), carried to the body by the mount and spread over the steps
/// between the frames at constant velocity.
#include <cstdint>
#include <string>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

struct Trajectory;

struct WheelOdometryOptions {
  std::string channel;     ///< --wheel-odometry CHANNEL: publish on it ("" = no wheel odometry).
  double rate_hz = 100.0;  ///< --wheel-rate-hz: poses per second (100).
  double sigma_trans_per_metre = 0.02;  ///< --wheel-noise T,R,W: σ (m) of x and y over 1 m driven
                                        ///< (0.02) ...
  double sigma_yaw_per_metre = 0.5 * M_PI / 180.0;  ///< ... σ (rad) of heading over 1 m driven
                                                    ///< (R deg; 0.5) ...
  double sigma_yaw_per_radian = 0.02;               ///< ... and over 1 rad turned (W rad; 0.02).
  double scale_error = 0.0;   ///< --wheel-drift S: distances read (1 + S) long (0).
  double slip_rate_hz = 0.0;  ///< --wheel-slip E[,D]: slip events per second (0) ...
  double slip_m = 0.3;        ///< ... each D metres ahead along the body's x axis within one step
                              ///< (0.3).
  std::uint64_t seed = 1;     ///< Keys the per-step streams (--seed).
};

/// One published pose and whether its step slipped.
struct WheelPose {
  bot_core::pose_t msg;
  bool slipped = false;
};

/// The whole stream of a run: poses at t0 + j/rate from the first frame's time until one step
/// past the last frame (so that every frame is bracketed). Throws std::invalid_argument for a
/// rate outside (0, 10000] Hz or negative noise.
std::vector<WheelPose> simulate_wheel_odometry(const WheelOdometryOptions& options,
                                               const Trajectory& trajectory,
                                               const Pose3d& T_body_cam);

}  // namespace raymcl::sim
