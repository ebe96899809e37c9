#include "raymcl/global_prior.hpp"

#include <cmath>
#include <stdexcept>

namespace raymcl {

GlobalPrior::GlobalPrior(const FreeSpace& free_space, const GlobalPriorParams& params,
                         const Pose3d& T_body_cam)
    : free_space_(free_space), params_(params), camera_in_body_(T_body_cam.translation()) {
  if (!std::isfinite(params.camera_height_min) || !std::isfinite(params.camera_height_max) ||
      !(params.camera_height_min <= params.camera_height_max))
    throw std::invalid_argument("global prior: camera height range must be finite, min <= max");
  if (!(params.floor_share >= 0.0 && params.floor_share <= 1.0) ||
      !(params.floor_height_sigma >= 0.0) || !(params.floor_tilt_sigma_deg >= 0.0))
    throw std::invalid_argument("global prior: floor_share in [0, 1], floor sigmas >= 0");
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
      Eigen::Vector3d(cell.x, cell.y, cell.floor_z + camera_height - camera_in_body_.z());
  return p;
}

Particle GlobalPrior::sample(RandomStream& rng, const FloorObservation& floor) const {
  const FreeCell cell = free_space_.sample(rng);
  const double camera_height = floor.camera_height + rng.normal(0.0, params_.floor_height_sigma);
  const double heading = rng.uniform(-M_PI, M_PI);
  const double tilt_sigma = params_.floor_tilt_sigma_deg * M_PI / 180.0;
  const double droll = rng.normal(0.0, tilt_sigma);
  const double dpitch = rng.normal(0.0, tilt_sigma);
  Particle p;
  p.T_map_body.linear() = rpy_to_rotation(droll, dpitch, heading) * floor.R_level_body;
  // The camera's optical centre is the mount's offset, turned with the tilted body, above the
  // body origin.
  const double camera_above_body = (p.T_map_body.linear() * camera_in_body_).z();
  p.T_map_body.translation() =
      Eigen::Vector3d(cell.x, cell.y, cell.floor_z + camera_height - camera_above_body);
  return p;
}

Particle GlobalPrior::sample(RandomStream& rng, std::size_t i, std::size_t n,
                             const std::optional<FloorObservation>& floor) const {
  if (floor && static_cast<double>(i) < params_.floor_share * static_cast<double>(n))
    return sample(rng, *floor);
  return sample(rng);
}

}  // namespace raymcl
