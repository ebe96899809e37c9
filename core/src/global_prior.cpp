#include "raymcl/global_prior.hpp"

#include <cmath>
#include <stdexcept>

namespace raymcl {

GlobalPrior::GlobalPrior(const FreeSpace& free_space, const GlobalPriorParams& params,
                         const Pose3d& T_body_cam)
    : free_space_(free_space), params_(params), camera_above_body_(T_body_cam.translation().z()) {
  if (!std::isfinite(params.camera_height_min) || !std::isfinite(params.camera_height_max) ||
      !(params.camera_height_min <= params.camera_height_max))
    throw std::invalid_argument("global prior: camera height range must be finite, min <= max");
  if (free_space.empty())
    throw std::logic_error("global prior: the map has no free space to sample");
}

Particle GlobalPrior::sample(RandomStream& rng) const {
  const FreeCell cell = free_space_.sample(rng);
  const double camera_height = rng.uniform(params_.camera_height_min, params_.camera_height_max);
  const double heading = rng.uniform(-M_PI, M_PI);
  Particle p;
  p.T_map_body.linear() = rpy_to_rotation(0.0, 0.0, heading);
  p.T_map_body.translation() =
      Eigen::Vector3d(cell.x, cell.y, cell.floor_z + camera_height - camera_above_body_);
  return p;
}

}  // namespace raymcl
