#include "platform.hpp"

#include <cmath>

namespace raymcl::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

Pose3d mount_from_xyz_rpy_deg(const std::array<double, 6>& v) {
  Pose3d T = Pose3d::Identity();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  T.linear() = rpy_to_rotation(v[3] * kDeg, v[4] * kDeg, v[5] * kDeg);
  return T;
}

std::array<double, 6> mount_to_xyz_rpy_deg(const Pose3d& T) {
  const Eigen::Vector3d rpy = rotation_to_rpy(T.linear()) / kDeg;
  const Eigen::Vector3d t = T.translation();
  return {t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z()};
}

double robot_camera_height(const PlatformOptions& platform) {
  return platform.body_height_m + platform.T_body_cam.translation().z();
}

double mount_reach(const PlatformOptions& platform) {
  return platform.T_body_cam.translation().head<2>().norm();
}

}  // namespace raymcl::sim
