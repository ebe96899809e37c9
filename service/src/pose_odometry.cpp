#include "raymcl/service/pose_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "bot_core/pose_t.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::service {
namespace {

/// "bot_core.pose_t at <utime>" for messages; built only when something is reported.
std::string label(const bot_core::pose_t& m) {
  return "bot_core.pose_t at " + std::to_string(m.utime) + " us";
}

/// Translation and rotation of a delta (m, rad).
std::pair<double, double> motion_of(const Pose3d& T) {
  return {T.translation().norm(), Eigen::AngleAxisd(T.linear()).angle()};
}

}  // namespace

Matrix6d pose_delta_covariance(const Pose3d& T_prev_curr, const PoseOdometryNoise& n) {
  const auto [metres, radians] = motion_of(T_prev_curr);
  const double var_t = n.trans_per_metre * n.trans_per_metre * metres +
                       n.trans_per_radian * n.trans_per_radian * radians;
  const double var_r =
      n.rot_per_radian * n.rot_per_radian * radians + n.rot_per_metre * n.rot_per_metre * metres;
  Matrix6d c = Matrix6d::Zero();
  for (int k = 0; k < 6; ++k) c(k, k) = k < 3 ? var_t : var_r;
  return c;
}

PoseOdometry::PoseOdometry(PoseOdometryConfig config) : config_(config) {
  if (config_.max_poses < 2) config_.max_poses = 2;
}

PoseAddResult PoseOdometry::reject(Reason reason, std::string message, Rejection* why) {
  rejections_.refuse(reason, std::move(message), why);
  return PoseAddResult::kRejected;
}

PoseAddResult PoseOdometry::add(const bot_core::pose_t& m, Rejection* why) {
  for (double v : m.pos)
    if (!std::isfinite(v)) return reject(Reason::kNonFinite, label(m) + " pos is not finite", why);
  for (double v : m.orientation)
    if (!std::isfinite(v))
      return reject(Reason::kNonFinite, label(m) + " orientation is not finite", why);
  const Eigen::Vector3d p(m.pos[0], m.pos[1], m.pos[2]);
  if (!(p.cwiseAbs().maxCoeff() <= config_.max_coordinate))
    return reject(Reason::kBadPose,
                  label(m) + " pos beyond " + std::to_string(config_.max_coordinate) + " m", why);
  Eigen::Quaterniond q(m.orientation[0], m.orientation[1], m.orientation[2],
                       m.orientation[3]);  // w, x, y, z
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= config_.quaternion_tolerance))
    return reject(Reason::kBadQuaternion,
                  label(m) + " orientation norm " + std::to_string(norm) + " is not 1", why);
  q.coeffs() /= norm;
  if (!poses_.empty() && m.utime == poses_.back().utime)
    return reject(Reason::kDuplicate, label(m) + " was already received", why);
  if (!poses_.empty() && m.utime < poses_.back().utime)
    return reject(
        Reason::kOutOfOrder,
        label(m) + " is older than the newest pose at " + std::to_string(poses_.back().utime), why);

  const Pose3d T_odom_body = make_pose(p, q);
  PoseAddResult result = PoseAddResult::kAccepted;
  if (!poses_.empty()) {
    const Stamped& last = poses_.back();
    // Both utimes are bounded here only by int64: the difference as a double is exact enough.
    const double dt = 1e-6 * (static_cast<double>(m.utime) - static_cast<double>(last.utime));
    const auto [metres, radians] = motion_of(last.T_odom_body.inverse() * T_odom_body);
    if (metres > config_.max_speed * dt || radians > config_.max_turn_rate * dt) {
      // Kept as the origin of a new segment: later steps are measured from here.
      ++segment_;
      rejections_.add(Reason::kOdometryJump);
      result = PoseAddResult::kJump;
      if (why) {
        char text[160];
        std::snprintf(text, sizeof text,
                      " jumps %.3f m, %.3f rad in %.3f s (beyond max_speed %g m/s, "
                      "max_turn_rate %g rad/s)",
                      metres, radians, dt, config_.max_speed, config_.max_turn_rate);
        why->reason = Reason::kOdometryJump;
        why->message = label(m) + text;
      }
    }
  }
  poses_.push_back({m.utime, segment_, T_odom_body});
  while (poses_.size() > config_.max_poses) {
    poses_.pop_front();
    ++evicted_;
  }
  ++accepted_;
  if (why && result == PoseAddResult::kAccepted) *why = {};
  return result;
}

std::optional<Pose3d> PoseOdometry::pose_at(std::int64_t utime) const {
  // The first pose at or after utime.
  const auto after = std::lower_bound(poses_.begin(), poses_.end(), utime,
                                      [](const Stamped& s, std::int64_t t) { return s.utime < t; });
  if (after == poses_.end()) return std::nullopt;  // beyond the newest pose
  if (after->utime == utime) return after->T_odom_body;
  if (after == poses_.begin()) return std::nullopt;  // before the oldest pose
  const Stamped& a = *(after - 1);
  const Stamped& b = *after;
  if (a.segment != b.segment) return std::nullopt;
  const double span = static_cast<double>(b.utime - a.utime);
  if (span * 1e-6 > config_.max_gap_s) return std::nullopt;
  return interpolate_pose(a.T_odom_body, b.T_odom_body,
                          static_cast<double>(utime - a.utime) / span);
}

std::optional<Odometry> PoseOdometry::delta(std::int64_t t_prev, std::int64_t t_curr) const {
  if (t_curr <= t_prev) return std::nullopt;
  const auto segment_at = [&](std::int64_t t) -> std::optional<std::uint64_t> {
    const auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                                     [](const Stamped& s, std::int64_t u) { return s.utime < u; });
    if (it == poses_.end()) return std::nullopt;
    return it->segment;
  };
  const std::optional<Pose3d> T_odom_prev = pose_at(t_prev);
  const std::optional<Pose3d> T_odom_curr = pose_at(t_curr);
  if (!T_odom_prev || !T_odom_curr) return std::nullopt;
  // A jump between the two frames: the poses at either side are in different odom origins.
  // (pose_at(t) at a pose's exact time takes that pose's segment.)
  if (segment_at(t_prev) != segment_at(t_curr)) return std::nullopt;
  Odometry odometry;
  odometry.T_prev_curr = T_odom_prev->inverse() * *T_odom_curr;
  odometry.covariance = pose_delta_covariance(odometry.T_prev_curr, config_.noise);
  return odometry;
}

void PoseOdometry::consume(std::int64_t t_curr) {
  // Keep the last pose at or before t_curr: it brackets t_curr for the next delta.
  while (poses_.size() >= 2 && poses_[1].utime <= t_curr) poses_.pop_front();
}

std::optional<Odometry> PoseOdometry::take(std::int64_t t_prev, std::int64_t t_curr) {
  std::optional<Odometry> result = delta(t_prev, t_curr);
  consume(t_curr);
  return result;
}

void PoseOdometry::reset() { poses_.clear(); }

std::optional<std::int64_t> PoseOdometry::newest() const {
  if (poses_.empty()) return std::nullopt;
  return poses_.back().utime;
}

}  // namespace raymcl::service
