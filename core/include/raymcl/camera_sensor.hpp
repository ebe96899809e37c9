#pragma once
/// \file camera_sensor.hpp
/// One depth camera on the body: its decimated rays, where it is mounted (T_body_cam) and a ray
/// caster over the map. Particles are body poses; the mount is applied when rays are cast
/// (docs/frames.md).
#include "raymcl/camera_model.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/ray_caster.hpp"

namespace raymcl {

/// How a camera is attached and sampled.
struct CameraSensorParams {
  Intrinsics intrinsics;                   ///< Full-resolution pinhole intrinsics.
  DecimationOptions decimation;            ///< Likelihood image W×H and median window.
  Pose3d T_body_cam = Pose3d::Identity();  ///< Camera optical frame in the body frame.
};

class CameraSensor {
 public:
  /// Rays are traced to max_range (m). Preconditions as DecimatedCamera and RayCaster; T_body_cam
  /// finite and rigid (std::invalid_argument). The map must outlive the sensor.
  CameraSensor(const Map& map, const CameraSensorParams& params, float max_range);

  const DecimatedCamera& camera() const { return camera_; }
  const Pose3d& T_body_cam() const { return T_body_cam_; }
  const RayCaster& ray_caster() const { return ray_caster_; }
  int pixel_count() const { return camera_.pixel_count(); }

  /// The camera's optical frame for a body pose.
  Pose3d T_map_cam(const Pose3d& T_map_body) const { return T_map_body * T_body_cam_; }
  /// Optical depths of the decimated rays seen from body pose T_map_body (+inf for a miss).
  void render(const Pose3d& T_map_body, float* depth) const {
    ray_caster_.render(T_map_cam(T_map_body), depth);
  }

 private:
  DecimatedCamera camera_;
  Pose3d T_body_cam_;
  RayCaster ray_caster_;
};

}  // namespace raymcl
