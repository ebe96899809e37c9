#pragma once
/// \file pose_odometry.hpp
/// Odometry from a state estimator's pose stream (bot_core.pose_t on e.g. POSE_BODY or ODOMETRY,
/// docs/lcm_interface.md "Odometry inputs"): the body pose T_odom_body of a wheel or wheel+IMU
/// estimator in its own drifting odom frame, at 50-200 Hz, not at the camera's frame times.
///
/// The filter wants the body delta between two depth frames t_prev < t_curr. The pose at each
/// frame time is interpolated between the two stored poses that bracket it (linear in position,
/// SLERP in orientation, docs/filter.md §3 eq. 3.3), and the delta is
///   T_prev_curr = T_odom_body(t_prev)⁻¹ · T_odom_body(t_curr)   (a body-frame delta).
/// A frame after the newest pose (the stream stopped or lags) has no delta yet: the pipeline
/// waits for it or falls back (to another odometry input, else constant velocity).
///
/// A pose_t has no covariance: the delta gets a diagonal one from per-metre / per-radian
/// parameters (PoseOdometryNoise), which the motion model adds to its own noise.
///
/// A step between consecutive poses faster than max_speed / max_turn_rate (wheel slip, an
/// estimator reset, a teleport) is rejected ("odometry_jump") and starts a new segment: no delta
/// is ever taken across it, so the frame interval that holds it falls back, and later intervals
/// use the stream again from its new origin.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "raymcl/motion_model.hpp"
#include "raymcl/service/reason_counter.hpp"
#include "raymcl/service/rejection.hpp"

namespace bot_core {
class pose_t;
}

namespace raymcl::service {

/// Noise of a pose-stream delta, per axis (docs/filter.md eq. 3.1 form):
///   σ_t² = trans_per_metre²·|Δp| + trans_per_radian²·|Δθ|
///   σ_r² = rot_per_radian²·|Δθ| + rot_per_metre²·|Δp|
struct PoseOdometryNoise {
  double trans_per_metre = 0.05;   ///< σ (m) a position accumulates over 1 m driven.
  double trans_per_radian = 0.02;  ///< σ (m) a position accumulates over 1 rad turned.
  double rot_per_radian = 0.05;    ///< σ (rad) a rotation accumulates over 1 rad turned.
  double rot_per_metre = 0.02;     ///< σ (rad) a rotation accumulates over 1 m driven.
};

struct PoseOdometryConfig {
  std::size_t max_poses = 4096;  ///< Stored poses; the oldest is dropped beyond this (≈20 s of a
                                 ///< 200 Hz stream). A fixed cap: never what a message claims.
  double quaternion_tolerance = 1e-2;  ///< | ‖q‖ − 1 | up to this is renormalised; beyond it the
                                       ///< pose is rejected ("bad_quaternion").
  double max_coordinate = 1e6;        ///< |pos| (m) beyond this is rejected ("bad_pose").
  double max_speed = 5.0;             ///< m/s between consecutive poses; faster is a jump.
  double max_turn_rate = 2.0 * M_PI;  ///< rad/s between consecutive poses; faster is a jump.
  double max_gap_s = 1.0;   ///< Consecutive poses further apart than this (s) do not bracket a
                            ///< frame: the estimator paused, interpolation would invent motion.
  PoseOdometryNoise noise;  ///< Covariance of the deltas.
};

/// Outcome of add().
enum class PoseAddResult {
  kAccepted,  ///< Stored.
  kJump,      ///< Stored as the start of a new segment; the step to it was rejected (counted).
  kRejected,  ///< Malformed or out of sequence: counted by reason, not stored.
};

/// Not thread-safe: the daemon calls it from its filter thread.
class PoseOdometry {
 public:
  explicit PoseOdometry(PoseOdometryConfig config = {});

  /// Stores one pose. Rejection reasons (counted in rejections()): "non_finite" (NaN/inf
  /// position or orientation), "bad_quaternion" (far from unit norm), "bad_pose" (beyond
  /// max_coordinate), "duplicate" (the utime of the newest pose), "out_of_order" (older than
  /// the newest pose), "odometry_jump" (the step from the newest pose is beyond max_speed /
  /// max_turn_rate: the pose is kept, as the start of a new segment). A pose older than a frame
  /// already processed is still useful (it brackets that frame for the next delta): not stale.
  PoseAddResult add(const bot_core::pose_t& msg, Rejection* why = nullptr);

  /// T_odom_body at `utime`, interpolated between the stored poses of one segment that bracket
  /// it (exact at a pose's own time), or nothing when none do.
  std::optional<Pose3d> pose_at(std::int64_t utime) const;

  /// The body delta T_prev_curr over [t_prev, t_curr] with its covariance (PoseOdometryNoise),
  /// or nothing when t_curr ≤ t_prev, either time is not bracketed, or a jump lies between.
  std::optional<Odometry> delta(std::int64_t t_prev, std::int64_t t_curr) const;

  /// Marks frame t_curr as processed: drops poses no longer needed to bracket t_curr or later.
  void consume(std::int64_t t_curr);

  /// delta() then consume(t_curr): what the pipeline calls once per processed frame.
  std::optional<Odometry> take(std::int64_t t_prev, std::int64_t t_curr);

  /// Forgets stored poses; counters are kept.
  void reset();

  /// Time of the newest stored pose.
  std::optional<std::int64_t> newest() const;
  std::size_t size() const { return poses_.size(); }
  std::int64_t accepted() const { return accepted_; }
  std::int64_t jumps() const { return rejections_.count(Reason::kOdometryJump); }
  std::int64_t rejected() const { return rejections_.total(); }
  std::int64_t evicted() const { return evicted_; }  ///< Dropped by the max_poses cap.
  const ReasonCounter& rejections() const { return rejections_; }
  const PoseOdometryConfig& config() const { return config_; }

 private:
  struct Stamped {
    std::int64_t utime;
    std::uint64_t segment;  ///< Poses of different segments are never combined.
    Pose3d T_odom_body;
  };

  PoseAddResult reject(Reason reason, std::string message, Rejection* why);

  PoseOdometryConfig config_;
  std::deque<Stamped> poses_;  ///< Strictly increasing utime.
  std::uint64_t segment_ = 0;
  ReasonCounter rejections_;
  std::int64_t accepted_ = 0;
  std::int64_t evicted_ = 0;
};

/// The covariance PoseOdometryNoise gives a body delta (diagonal, (v, ω) order).
Matrix6d pose_delta_covariance(const Pose3d& T_prev_curr, const PoseOdometryNoise& noise);

}  // namespace raymcl::service
