#include "vo_simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "raymcl/random.hpp"
#include "sim_streams.hpp"

namespace raymcl::sim {

VoSimulator::VoSimulator(const VoNoiseOptions& options, std::vector<VoBurst> bursts)
    : options_(options), bursts_(std::move(bursts)) {
  if (!(options.sigma_trans_m >= 0.0) || !(options.sigma_rot_rad >= 0.0))
    throw std::invalid_argument("VoSimulator: noise sigmas must be >= 0");
  if (!(options.dropout >= 0.0 && options.dropout <= 1.0))
    throw std::invalid_argument("VoSimulator: dropout must be in [0, 1]");
}

Pose3d VoSimulator::noisy_delta(std::uint64_t frame, const Pose3d& T_prev_curr, double dt) const {
  RandomStream rng(options_.seed, frame, kVoStream, StreamPurpose::kSimulator);
  rng.uniform();  // The dropout draw comes first (see update()).
  const Eigen::Vector3d t = T_prev_curr.translation();
  Vector6d xi;
  // Bias: the translation reads (1 + s) as long (t expressed in the current frame), and the
  // heading turns by drift·|t| about the current camera's up axis.
  xi.head<3>() = options_.drift_scale * (T_prev_curr.linear().transpose() * t);
  xi.tail<3>() = Eigen::Vector3d(0.0, -options_.drift_yaw_rad_per_m * t.norm(), 0.0);
  // A random walk: variance grows with time, σ² per second.
  const double root_dt = std::sqrt(std::max(0.0, dt));
  for (int k = 0; k < 3; ++k) xi[k] += options_.sigma_trans_m * root_dt * rng.normal();
  for (int k = 3; k < 6; ++k) xi[k] += options_.sigma_rot_rad * root_dt * rng.normal();
  return T_prev_curr * exp_twist(xi);
}

std::optional<fovis::update_t> VoSimulator::update(std::uint64_t frame, std::int64_t prev_utime,
                                                   std::int64_t utime,
                                                   const Pose3d& T_prev_curr) const {
  if (!options_.enabled) return std::nullopt;
  RandomStream rng(options_.seed, frame, kVoStream, StreamPurpose::kSimulator);
  const bool dropped = rng.uniform() < options_.dropout || in_burst(bursts_, utime);
  if (dropped && options_.dropout_style == DropoutStyle::kMissing) return std::nullopt;

  fovis::update_t msg{};
  msg.timestamp = utime;
  msg.prev_timestamp = prev_utime;
  for (auto& row : msg.covariance)
    for (double& c : row) c = 0.0;
  Pose3d delta = Pose3d::Identity();
  if (dropped) {
    msg.estimate_status = options_.dropout_status;
  } else {
    const double dt = 1e-6 * static_cast<double>(utime - prev_utime);
    delta = noisy_delta(frame, T_prev_curr, dt);
    msg.estimate_status = fovis::update_t::ESTIMATE_VALID;
    const double vt = options_.sigma_trans_m * options_.sigma_trans_m * dt;
    const double vr = options_.sigma_rot_rad * options_.sigma_rot_rad * dt;
    for (int k = 0; k < 6; ++k) msg.covariance[k][k] = k < 3 ? vt : vr;
  }
  const Eigen::Quaterniond q(delta.linear());
  for (int k = 0; k < 3; ++k) msg.translation[k] = delta.translation()[k];
  msg.rotation[0] = q.w();
  msg.rotation[1] = q.x();
  msg.rotation[2] = q.y();
  msg.rotation[3] = q.z();
  return msg;
}

}  // namespace raymcl::sim
