#include "raymcl/service/bus_messages.hpp"

#include <algorithm>

namespace raymcl::service {

raymcl::estimate_t make_estimate_msg(const LocalizerOutput& out, double latency_ms) {
  raymcl::estimate_t msg;
  const FilterEstimate& e = out.estimate;
  msg.utime = out.utime;
  msg.frame_index = out.frame_index;
  const auto put_pose = [](const Pose3d& T, double* pos, double* orientation) {
    const Eigen::Vector3d p = T.translation();
    const Eigen::Quaterniond q(T.linear());
    for (int i = 0; i < 3; ++i) pos[i] = p[i];
    orientation[0] = q.w();
    orientation[1] = q.x();
    orientation[2] = q.y();
    orientation[3] = q.z();
  };
  put_pose(out.T_map_body, msg.pos, msg.orientation);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) msg.covariance[r][c] = e.pose.covariance(r, c);
  msg.camera_index = static_cast<int8_t>(e.camera);
  put_pose(out.T_map_cam, msg.camera_pos, msg.camera_orientation);
  msg.status = static_cast<int8_t>(e.status);
  msg.particle_count = e.particle_count;
  msg.particle_ceiling = out.particle_ceiling;
  msg.fit = e.recovery.fit;
  msg.fit_fast = e.recovery.fit_fast;
  msg.relocalizing = e.relocalizing ? 1 : 0;
  msg.relocalized = e.relocalized ? 1 : 0;
  msg.searches = e.searches;
  msg.odometry_used = e.odometry_used ? 1 : 0;
  msg.effective_sample_size = e.effective_sample_size;
  msg.cluster_mass = e.cluster_mass;
  msg.cluster_count = e.cluster_count;
  msg.mean_pixel_log_likelihood = e.mean_pixel_log_likelihood;
  msg.valid_pixels = e.valid_pixels;
  msg.predict_ms = out.timings.predict_ms;
  msg.raycast_ms = out.timings.raycast_ms;
  msg.score_ms = out.timings.score_ms;
  msg.relocalize_ms = out.timings.relocalize_ms;
  msg.resample_ms = out.timings.resample_ms;
  msg.estimate_ms = out.timings.estimate_ms;
  msg.total_ms = out.timings.total_ms();
  msg.latency_ms = latency_ms;
  return msg;
}

bot_core::pose_t make_pose_msg(const LocalizerOutput& out) {
  bot_core::pose_t msg{};
  msg.utime = out.utime;
  const Eigen::Vector3d p = out.T_map_body.translation();
  const Eigen::Quaterniond q(out.T_map_body.linear());
  for (int i = 0; i < 3; ++i) {
    msg.pos[i] = p[i];
    msg.vel[i] = 0.0;
    msg.rotation_rate[i] = 0.0;
    msg.accel[i] = 0.0;
  }
  msg.orientation[0] = q.w();
  msg.orientation[1] = q.x();
  msg.orientation[2] = q.y();
  msg.orientation[3] = q.z();
  return msg;
}

raymcl::particles_t make_particles_msg(std::int64_t utime, const ParticleFilter& filter,
                                       int max_particles) {
  raymcl::particles_t msg;
  msg.utime = utime;
  const auto& particles = filter.particles();
  const auto& weights = filter.weights();
  const std::size_t total = particles.size();
  msg.total_particles = static_cast<int32_t>(total);
  const std::size_t n =
      std::min<std::size_t>(total, static_cast<std::size_t>(std::max(max_particles, 0)));
  msg.n = static_cast<int32_t>(n);
  msg.x.resize(n);
  msg.y.resize(n);
  msg.z.resize(n);
  msg.yaw.resize(n);
  msg.weight.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = j * total / n;  // Even subsample.
    const Eigen::Vector3d p = particles[i].T_map_body.translation();
    msg.x[j] = static_cast<float>(p.x());
    msg.y[j] = static_cast<float>(p.y());
    msg.z[j] = static_cast<float>(p.z());
    msg.yaw[j] = static_cast<float>(body_heading(particles[i].T_map_body));
    msg.weight[j] = static_cast<float>(i < weights.size() ? weights[i] : 0.0);
  }
  return msg;
}

raymcl::status_t make_status_msg(const ServiceStats& stats, std::int64_t utime, double uptime_s,
                                 const ParticleFilter& filter) {
  raymcl::status_t msg;
  msg.utime = utime;
  msg.uptime_s = uptime_s;
  msg.frames_received = stats.frames_received;
  msg.frames_processed = stats.frames_processed;
  msg.frames_dropped = stats.frames_dropped;
  msg.frames_rejected = stats.frames_rejected;
  msg.odometry_received = stats.odometry_received;
  msg.odometry_rejected = stats.odometry_rejected;
  msg.init_received = stats.init_received;
  msg.init_rejected = stats.init_rejected;
  msg.messages_undecodable = stats.messages_undecodable;
  for (const auto& [reason, count] : stats.reasons.counts()) {
    msg.reason.emplace_back(name(reason));
    msg.reason_count.push_back(count);
  }
  msg.n_reasons = static_cast<int32_t>(msg.reason.size());
  msg.last_error = stats.last_error;
  msg.filter_status = static_cast<int8_t>(filter.initialized() ? filter.estimate().status
                                                               : FilterStatus::kInitializing);
  msg.particle_count = static_cast<int32_t>(filter.particles().size());
  msg.particle_ceiling = filter.particle_ceiling();
  msg.step_ms_median = stats.step_ms.median();
  msg.step_ms_max = stats.step_ms.max();
  msg.frame_period_ms = stats.frame_period_ms.median();
  return msg;
}

}  // namespace raymcl::service
