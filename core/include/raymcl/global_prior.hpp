#pragma once
/// \file global_prior.hpp
/// The global distribution of body poses (docs/filter.md §2): level bodies uniform over the
/// map's free space, the camera at a height range above the floor, heading uniform. What global
/// initialisation, the global search and relocalization draw from.
#include "raymcl/floor_observation.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/particle_cloud.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

struct GlobalPriorParams {
  double camera_height_min = 1.0;    ///< Lowest camera (optical centre) height above the floor (m).
  double camera_height_max = 1.8;    ///< Highest camera height above the floor (m).
  double floor_share = 0.75;         ///< When the frame shows the floor, this share of the samples
                                     ///< takes the camera height and tilt from it...
  double floor_height_sigma = 0.05;  ///< ... with this σ on the height (m)...
  double floor_tilt_sigma_deg = 1.0;  ///< ... and this σ on roll and pitch (deg).
};

class GlobalPrior {
 public:
  /// A level body puts the camera `T_body_cam.translation().z()` above the body origin, so the
  /// body heights are the camera heights minus that. Preconditions (std::invalid_argument):
  /// finite heights with min ≤ max; the free space must outlive the prior and not be empty
  /// (std::logic_error).
  GlobalPrior(const FreeSpace& free_space, const GlobalPriorParams& params,
              const Pose3d& T_body_cam);

  /// A level body (roll = pitch = 0) at a random free cell, camera height uniform in the range,
  /// heading uniform; velocity zero. Draws 5 numbers: cell and jitter (3), height, heading.
  Particle sample(RandomStream& rng) const;
  /// With an observed floor: the body tilted by floor.R_level_body (jittered by
  /// floor_tilt_sigma_deg) and the camera floor.camera_height (± floor_height_sigma) above the
  /// floor of a random free cell, heading uniform. Draws 8 numbers.
  Particle sample(RandomStream& rng, const FloorObservation& floor) const;
  /// Particle i of a global cloud of n: from the floor for the first floor_share × n when a floor
  /// was observed, from sample(rng) otherwise.
  Particle sample(RandomStream& rng, std::size_t i, std::size_t n,
                  const std::optional<FloorObservation>& floor) const;

  const GlobalPriorParams& params() const { return params_; }

 private:
  const FreeSpace& free_space_;
  GlobalPriorParams params_;
  Eigen::Vector3d camera_in_body_ = Eigen::Vector3d::Zero();
};

}  // namespace raymcl
