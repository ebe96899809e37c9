#include "wire_pose.hpp"

#include <cmath>

namespace raymcl::web {

Pose3d estimate_body_pose(const raymcl::estimate_t& msg) {
  return make_pose({msg.pos[0], msg.pos[1], msg.pos[2]},
                   Eigen::Quaterniond(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                                      msg.orientation[3]));
}

Pose3d level_body_pose(double x, double y, double z, double yaw) {
  return make_pose_rpy(x, y, z, 0.0, 0.0, yaw);
}

Pose3d camera_pose(const Pose3d& T_map_body, const Pose3d& T_body_cam) {
  return T_map_body * T_body_cam;
}

Pose3d init_wire_pose(const Pose3d& T_map_body, const Pose3d& T_body_cam) {
  return camera_pose(T_map_body, T_body_cam);
}

}  // namespace raymcl::web
