#include "raymcl/camera_sensor.hpp"

#include <stdexcept>

namespace raymcl {
namespace {

const Pose3d& checked_mount(const Pose3d& T_body_cam) {
  const Eigen::Matrix3d R = T_body_cam.linear();
  if (!T_body_cam.matrix().allFinite() ||
      !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() <= 0.0)
    throw std::invalid_argument("camera sensor: T_body_cam must be a finite rigid transform");
  return T_body_cam;
}

}  // namespace

CameraSensor::CameraSensor(const Map& map, const CameraSensorParams& params, float max_range)
    : camera_(params.intrinsics, params.decimation),
      T_body_cam_(checked_mount(params.T_body_cam)),
      ray_caster_(map, camera_.rays(), RayCasterOptions{max_range, 0.0f, 0}) {}

}  // namespace raymcl
