#include "raymcl/service/bus_messages.hpp"

#include <algorithm>
#include <type_traits>

#include "bot_core/images_t.hpp"
#include "kinect/frame_msg_t.hpp"

namespace raymcl::service {

BusDecoder::BusDecoder(const ChannelConfig& channels, const DecodeLimits& decode_limits,
                       const WireLimits& wire_limits)
    : channels_(channels), decode_limits_(decode_limits), wire_limits_(wire_limits) {}

bool BusDecoder::subscribed(const std::string& channel) const {
  return channel == channels_.kinect_frame || channel == channels_.openni_frame ||
         channel == channels_.odometry || channel == channels_.init;
}

namespace {
Rejection named(const std::string& channel, Rejection why) {
  why.message = channel + ": " + (why.message.empty() ? why.reason : why.message);
  return why;
}

/// Wire check and LCM decode of a T; frames are then decoded to a DepthImage.
template <class T>
BusInput decode_as(const std::string& channel, const void* data, std::size_t size,
                   const WireLimits& wire_limits, const DecodeLimits& decode_limits) {
  Rejection why;
  T msg;
  if (!safe_decode(data, size, msg, why, wire_limits)) return named(channel, why);
  if constexpr (std::is_same_v<T, kinect::frame_msg_t> || std::is_same_v<T, bot_core::images_t>) {
    DepthImage image;
    if (!decode_depth(msg, image, why, decode_limits, channel)) return why;
    return image;
  } else {
    return msg;
  }
}
}  // namespace

BusInput BusDecoder::decode(const std::string& channel, const void* data,
                            std::size_t size) const noexcept {
  try {
    if (channel == channels_.kinect_frame)
      return decode_as<kinect::frame_msg_t>(channel, data, size, wire_limits_, decode_limits_);
    if (channel == channels_.openni_frame)
      return decode_as<bot_core::images_t>(channel, data, size, wire_limits_, decode_limits_);
    if (channel == channels_.odometry)
      return decode_as<fovis::update_t>(channel, data, size, wire_limits_, decode_limits_);
    if (channel == channels_.init)
      return decode_as<raymcl::init_t>(channel, data, size, wire_limits_, decode_limits_);
    return Ignored{};
  } catch (...) {
    return Rejection{"internal", channel + ": unexpected failure while decoding"};
  }
}

std::optional<DepthImage> route_input(BusInput&& input, const std::string& channel,
                                      const ChannelConfig& channels, Localizer& localizer) {
  ServiceStats& stats = localizer.stats();
  if (auto* image = std::get_if<DepthImage>(&input)) {
    ++stats.frames_received;
    if (auto problem = localizer.frame_problem(*image)) {
      ++stats.frames_rejected;
      stats.reject(*problem);
      return std::nullopt;
    }
    return std::move(*image);
  }
  if (auto* vo = std::get_if<fovis::update_t>(&input)) {
    localizer.add_odometry(*vo);
  } else if (auto* init = std::get_if<raymcl::init_t>(&input)) {
    localizer.handle_init(*init);
  } else if (auto* why = std::get_if<Rejection>(&input)) {
    // Wire-level failures make a message undecodable; decoded frames that fail validation
    // (sizes, formats, zlib) are rejected frames.
    const bool wire = why->reason == "truncated" || why->reason == "bad_hash" ||
                      why->reason == "claimed_size" || why->reason == "decode" ||
                      why->reason == "too_large";
    if (wire) {
      ++stats.messages_undecodable;
    } else if (channel == channels.kinect_frame || channel == channels.openni_frame) {
      ++stats.frames_received;  // Decoded, then refused: received = processed + dropped + rejected.
      ++stats.frames_rejected;
    }
    if (channel == channels.odometry && wire) ++stats.odometry_rejected;
    if (channel == channels.init && wire) ++stats.init_rejected;
    stats.reject(*why);
  }
  return std::nullopt;
}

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
  const std::size_t n = std::min<std::size_t>(total, static_cast<std::size_t>(std::max(max_particles, 0)));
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
    msg.reason.push_back(reason);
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
