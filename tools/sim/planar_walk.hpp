#pragma once
/// \file planar_walk.hpp
/// A walk over the floor plan, built leg by leg: straight moves at a fixed heading and turns in
/// place, each timed by a MotionProfile, interrupted at given instants for a jump (a kidnap),
/// and sampled at the frame rate as position, floor height and heading.
#include <Eigen/Core>
#include <vector>

#include "frame_timing.hpp"
#include "motion_profile.hpp"
#include "raymcl/free_space.hpp"

namespace raymcl::sim {

struct WalkLimits {
  double speed_mps = 0.6;             ///< Speed along straight legs (m/s).
  double turn_rate_rad = M_PI / 3.0;  ///< Turning rate in place (rad/s).
  double accel_mps2 = 0.0;            ///< Acceleration and braking (m/s²); 0 = start and stop at
                                      ///< once (a person's walk).
  double angular_accel_rad = 0.0;     ///< Angular acceleration of turns (rad/s²); 0 = at once.
};

/// The walk at one instant.
struct WalkPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< Map x, y.
  double floor_z = 0.0;                                ///< Floor height under it (map z).
  double heading = 0.0;  ///< Walking direction (rad, not wrapped: turns accumulate).
};

class PlanarWalk {
 public:
  /// The walk ends once it lasts (timing.frames − 1) / rate_hz seconds, or, with timing.frames
  /// 0, once it is length_m long. It stops at each of jump_times_s (increasing, seconds after
  /// the start) until jump_to is called. `free_space` must outlive the walk.
  PlanarWalk(const FreeSpace& free_space, const WalkLimits& limits, const FrameTiming& timing,
             double length_m, std::vector<double> jump_times_s, const Eigen::Vector2d& start);

  bool done() const;
  /// A jump time has been reached: the walk waits for jump_to.
  bool interrupted() const { return interrupted_; }
  /// Jumps made so far.
  int jumps() const { return next_jump_; }

  /// Turns towards `target` (a clear straight line away) and walks there; stops early when the
  /// walk is done or a jump time comes.
  void go_to(const Eigen::Vector2d& target);
  /// go_to along route[1..], while not done or interrupted.
  void go_along(const std::vector<Eigen::Vector2d>& route);
  /// At an interruption: lands at `position` facing `heading` (rad) and goes on from there.
  void jump_to(const Eigen::Vector2d& position, double heading);

  const Eigen::Vector2d& position() const { return position_; }
  double heading() const { return heading_; }
  /// Corners of the walk (and landing places), in order.
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }
  /// Distance walked (m), jumps excluded.
  double length() const { return length_; }

  /// The walk at frame times k / rate_hz: timing.frames of them, or as many as the walk lasts.
  std::vector<WalkPoint> sample() const;

 private:
  struct Leg {
    double t0 = 0.0;      ///< Start (s).
    double t1 = 0.0;      ///< End as walked: earlier than t_full when a jump cut it short.
    double t_full = 0.0;  ///< End of the whole move.
    bool uniform = true;  ///< Constant speed (no acceleration).
    MotionProfile profile{0.0, 1.0, 0.0};
    Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), p1 = Eigen::Vector2d::Zero();
    double floor0 = 0.0, floor1 = 0.0;
    double yaw0 = 0.0, yaw1 = 0.0;
    /// Share of the whole move done at time t, 0..1.
    double fraction(double t) const;
  };

  /// Appends a leg, cut at the next jump time if it comes first.
  void add_leg(Leg leg, double distance);

  const FreeSpace& free_space_;
  WalkLimits limits_;
  FrameTiming timing_;
  double length_goal_m_ = 0.0;
  std::vector<double> jump_times_;
  Eigen::Vector2d position_;
  double heading_ = 0.0;
  double time_ = 0.0;
  double length_ = 0.0;
  double needed_time_ = 0.0;
  bool interrupted_ = false;
  int next_jump_ = 0;
  std::vector<Leg> legs_;
  std::vector<Eigen::Vector2d> waypoints_;
};

}  // namespace raymcl::sim
