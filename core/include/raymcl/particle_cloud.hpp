#pragma once
/// \file particle_cloud.hpp
/// The filter's state: weighted body poses (docs/filter.md §1).
#include <cstddef>
#include <vector>

#include "raymcl/pose.hpp"

namespace raymcl {

struct Particle {
  Pose3d T_map_body = Pose3d::Identity();  ///< Body frame (X forward, Y left, Z up) in the map.
  Vector6d velocity = Vector6d::Zero();    ///< Body-frame twist per second (vx vy vz wx wy wz),
                                           ///< for prediction without odometry.
};

/// A weighted particle set. Invariant: all vectors have particles.size() entries and `weights`
/// sums to 1 (uniform after reset).
struct ParticleCloud {
  std::vector<Particle> particles;
  std::vector<double> log_weights;     ///< Unnormalised, accumulated since the last resampling.
  std::vector<double> weights;         ///< Normalised.
  std::vector<double> log_likelihood;  ///< Of the last weighing, per particle.

  std::size_t size() const { return particles.size(); }
  bool empty() const { return particles.empty(); }
  /// Equal weights for the particles now held (after a resampling or a restart).
  void reset_weights();
  /// The body poses, in particle order.
  std::vector<Pose3d> poses() const;
};

}  // namespace raymcl
