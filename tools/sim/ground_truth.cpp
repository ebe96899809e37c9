#include "ground_truth.hpp"

#include <stdexcept>

namespace raymcl::sim {

std::vector<bot_core::pose_t> ground_truth_messages(const std::vector<std::int64_t>& utimes,
                                                    const std::vector<Pose3d>& T_map_body) {
  if (utimes.size() != T_map_body.size())
    throw std::invalid_argument("ground_truth_messages: size mismatch");

  std::vector<bot_core::pose_t> messages;
  for (std::size_t k = 0; k < T_map_body.size(); ++k) {
    bot_core::pose_t msg{};
    msg.utime = utimes[k];
    const Pose3d& T = T_map_body[k];
    const Eigen::Quaterniond q(T.linear());
    for (int i = 0; i < 3; ++i) msg.pos[i] = T.translation()[i];
    msg.orientation[0] = q.w();
    msg.orientation[1] = q.x();
    msg.orientation[2] = q.y();
    msg.orientation[3] = q.z();
    if (T_map_body.size() > 1) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k == 0 ? 1 : k;
      const double dt = 1e-6 * static_cast<double>(utimes[b] - utimes[a]);
      if (!(dt > 0.0)) throw std::invalid_argument("ground_truth_messages: times must increase");
      const Eigen::Vector3d vel = (T_map_body[b].translation() - T_map_body[a].translation()) / dt;
      const Vector6d twist = log_twist(T_map_body[a].inverse() * T_map_body[b]);
      const Eigen::Vector3d rate = twist.tail<3>() / dt;
      for (int i = 0; i < 3; ++i) {
        msg.vel[i] = vel[i];
        msg.rotation_rate[i] = rate[i];
      }
    }
    messages.push_back(msg);
  }
  return messages;
}

}  // namespace raymcl::sim
