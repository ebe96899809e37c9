#pragma once
/// \file estimate_sample.hpp
/// The part of one RAYMCL_ESTIMATE the page draws and plots: body pose and heading, the x-y
/// covariance (the ellipse) and the yaw variance (the heading wedge), status and counts, the
/// likelihood, particle count and latency of the time plot.
#include <cstdint>
#include <optional>

#include "raymcl/estimate_t.hpp"
#include "raymcl/pose.hpp"
#include "refusal.hpp"

namespace raymcl::web {

struct EstimateSample {
  std::int64_t utime = 0;                  ///< The depth frame's time (µs).
  std::int64_t frame_index = 0;            ///< Frames the filter processed before it.
  Pose3d T_map_body = Pose3d::Identity();  ///< Body pose in the map.
  double heading = 0.0;                    ///< Yaw of body X (rad).
  double cov_xx = 0.0;                     ///< Position covariance in the map x-y plane (m²).
  double cov_xy = 0.0;
  double cov_yy = 0.0;
  double var_yaw = 0.0;         ///< Yaw variance (rad²).
  int status = 0;               ///< raymcl.estimate_t status constant.
  int particles = 0;            ///< Particles in the filter.
  double ess = 0.0;             ///< Effective sample size before resampling.
  double cluster_mass = 0.0;    ///< Weight share of the heaviest cluster.
  int clusters = 0;             ///< Clusters in the cloud.
  double log_likelihood = 0.0;  ///< Best particle's mean log-likelihood per valid pixel (nats).
  int valid_pixels = 0;         ///< Measured pixels that counted.
  double step_ms = 0.0;         ///< Whole filter step.
  double latency_ms = 0.0;      ///< Frame received -> estimate published.
};

/// The sample of an estimate message; nothing (and `why`, reason "bad_estimate") when its pose
/// or covariance is not finite or its quaternion is zero: a message from the bus is input.
std::optional<EstimateSample> estimate_sample(const raymcl::estimate_t& msg, Refusal& why);

}  // namespace raymcl::web
