#include "estimate_sample.hpp"

#include <cmath>

#include "wire_pose.hpp"

namespace raymcl::web {

std::optional<EstimateSample> estimate_sample(const raymcl::estimate_t& msg, Refusal& why) {
  const Eigen::Vector4d q(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                          msg.orientation[3]);
  const Eigen::Vector3d p(msg.pos[0], msg.pos[1], msg.pos[2]);
  // Bounded, so that a hostile estimate cannot put inf or 1e300 into the page's geometry.
  if (!p.allFinite() || !(p.cwiseAbs().maxCoeff() < 1e6) || !q.allFinite() ||
      !(q.norm() > 1e-6 && q.norm() < 1e6)) {
    why = {"bad_estimate", "estimate pos/orientation not finite, beyond 1e6 m, or zero quaternion"};
    return std::nullopt;
  }
  EstimateSample s;
  s.utime = msg.utime;
  s.frame_index = msg.frame_index;
  s.T_map_body = estimate_body_pose(msg);
  s.heading = body_heading(s.T_map_body);
  s.cov_xx = msg.covariance[0][0];
  s.cov_xy = msg.covariance[0][1];
  s.cov_yy = msg.covariance[1][1];
  s.var_yaw = msg.covariance[5][5];
  s.status = msg.status;
  s.particles = msg.particle_count;
  s.ess = msg.effective_sample_size;
  s.cluster_mass = msg.cluster_mass;
  s.clusters = msg.cluster_count;
  s.log_likelihood = msg.mean_pixel_log_likelihood;
  s.valid_pixels = msg.valid_pixels;
  s.step_ms = msg.total_ms;
  s.latency_ms = msg.latency_ms;
  return s;
}

}  // namespace raymcl::web
