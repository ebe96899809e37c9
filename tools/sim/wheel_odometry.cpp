#include "wheel_odometry.hpp"

#include <cmath>
#include <stdexcept>

#include "raymcl/random.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "sim_streams.hpp"
#include "sim_trajectory.hpp"

namespace raymcl::sim {
namespace {

/// The body path the odometry measures, S(t) with S(t0) = identity: the body motion of each
/// frame step (as the VO sees it) spread over the step at constant velocity.
class SeenBodyPath {
 public:
  SeenBodyPath(const Trajectory& t, const Pose3d& T_body_cam) : utimes_(t.utimes) {
    const Pose3d T_cam_body = T_body_cam.inverse();
    steps_.push_back(Pose3d::Identity());
    at_frames_.push_back(Pose3d::Identity());
    for (std::size_t k = 1; k < t.utimes.size(); ++k) {
      steps_.push_back(T_body_cam * seen_camera_motion(t, k) * T_cam_body);
      at_frames_.push_back(at_frames_.back() * steps_.back());
    }
  }

  Pose3d at(std::int64_t utime) const {
    const std::size_t n = utimes_.size();
    if (n < 2 || utime <= utimes_.front()) return at_frames_.front();
    // The step k with utimes[k-1] < utime <= utimes[k]; past the last frame, the last step goes on.
    std::size_t k = 1;
    while (k + 1 < n && utimes_[k] < utime) ++k;
    const double s = static_cast<double>(utime - utimes_[k - 1]) /
                     static_cast<double>(utimes_[k] - utimes_[k - 1]);
    return at_frames_[k - 1] * service::interpolate_pose(Pose3d::Identity(), steps_[k], s);
  }

 private:
  const std::vector<std::int64_t>& utimes_;
  std::vector<Pose3d> steps_;      ///< Body motion of frame step k (k ≥ 1).
  std::vector<Pose3d> at_frames_;  ///< S at each frame.
};

bot_core::pose_t pose_message(std::int64_t utime, const Pose3d& T_odom_body,
                              const Pose3d& T_odom_prev, double dt) {
  bot_core::pose_t m{};
  m.utime = utime;
  const Eigen::Vector3d p = T_odom_body.translation();
  const Eigen::Quaterniond q(T_odom_body.linear());
  const Vector6d twist = log_twist(T_odom_prev.inverse() * T_odom_body);
  for (int i = 0; i < 3; ++i) {
    m.pos[i] = p[i];
    // Odom-frame velocity and body-frame turn rate over the last step.
    m.vel[i] = dt > 0.0 ? (p[i] - T_odom_prev.translation()[i]) / dt : 0.0;
    m.rotation_rate[i] = dt > 0.0 ? twist[3 + i] / dt : 0.0;
    m.accel[i] = 0.0;
  }
  m.orientation[0] = q.w();
  m.orientation[1] = q.x();
  m.orientation[2] = q.y();
  m.orientation[3] = q.z();
  return m;
}

}  // namespace

std::vector<WheelPose> simulate_wheel_odometry(const WheelOdometryOptions& o,
                                               const Trajectory& trajectory,
                                               const Pose3d& T_body_cam) {
  if (!(o.rate_hz > 0.0 && o.rate_hz <= 1e4))
    throw std::invalid_argument("wheel odometry: rate must be in (0, 10000] Hz");
  if (!(o.sigma_trans_per_metre >= 0.0) || !(o.sigma_yaw_per_metre >= 0.0) ||
      !(o.sigma_yaw_per_radian >= 0.0) || !(o.slip_rate_hz >= 0.0) || !(o.slip_m >= 0.0))
    throw std::invalid_argument("wheel odometry: noise and slip must be >= 0");
  std::vector<WheelPose> stream;
  if (trajectory.utimes.empty()) return stream;
  const SeenBodyPath path(trajectory, T_body_cam);
  const std::int64_t t0 = trajectory.utimes.front(), t_last = trajectory.utimes.back();
  const double period_us = 1e6 / o.rate_hz;
  const double slip_probability = std::min(1.0, o.slip_rate_hz / o.rate_hz);

  Pose3d T_odom_body = Pose3d::Identity();  // the odom frame starts where the body starts
  Pose3d seen_prev = path.at(t0);
  std::int64_t utime_prev = t0;
  stream.push_back({pose_message(t0, T_odom_body, T_odom_body, 0.0), false});
  for (std::uint64_t j = 1; utime_prev < t_last; ++j) {
    const std::int64_t utime = t0 + std::llround(static_cast<double>(j) * period_us);
    const Pose3d seen = path.at(utime);
    Pose3d step = seen_prev.inverse() * seen;
    const double metres = step.translation().norm();
    const double radians = Eigen::AngleAxisd(step.linear()).angle();
    step.translation() *= 1.0 + o.scale_error;
    RandomStream rng(o.seed, j, kWheelStream, StreamPurpose::kSimulator);
    const bool slipped = rng.uniform() < slip_probability;
    Vector6d xi = Vector6d::Zero();
    const double sigma_t = o.sigma_trans_per_metre * std::sqrt(metres);
    xi[0] = sigma_t * rng.normal();
    xi[1] = sigma_t * rng.normal();
    xi[5] = std::sqrt(o.sigma_yaw_per_metre * o.sigma_yaw_per_metre * metres +
                      o.sigma_yaw_per_radian * o.sigma_yaw_per_radian * radians) *
            rng.normal();
    if (slipped) xi[0] += o.slip_m;  // the wheels spin: read as distance driven
    const Pose3d T_odom_prev = T_odom_body;
    T_odom_body = T_odom_body * step * exp_twist(xi);
    const double dt = 1e-6 * static_cast<double>(utime - utime_prev);
    stream.push_back({pose_message(utime, T_odom_body, T_odom_prev, dt), slipped});
    seen_prev = seen;
    utime_prev = utime;
  }
  return stream;
}

}  // namespace raymcl::sim
