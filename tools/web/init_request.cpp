#include "init_request.hpp"

#include "wire_pose.hpp"

namespace raymcl::web {

raymcl::init_t pose_init_request(const Pose3d& T_map_body, const Pose3d& T_body_cam,
                                 std::int64_t utime) {
  raymcl::init_t msg{};
  msg.utime = utime;
  msg.mode = raymcl::init_t::POSE;
  const Pose3d T = init_wire_pose(T_map_body, T_body_cam);
  const Eigen::Quaterniond q(T.linear());
  for (int k = 0; k < 3; ++k) msg.pos[k] = T.translation()[k];
  msg.orientation[0] = q.w();
  msg.orientation[1] = q.x();
  msg.orientation[2] = q.y();
  msg.orientation[3] = q.z();
  return msg;
}

raymcl::init_t global_init_request(std::int64_t utime) {
  raymcl::init_t msg{};
  msg.utime = utime;
  msg.mode = raymcl::init_t::GLOBAL;
  return msg;
}

}  // namespace raymcl::web
