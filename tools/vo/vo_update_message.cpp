#include "vo_update_message.hpp"

namespace raymcl::vo {

fovis::update_t to_update_message(const OdometryResult& r) {
  fovis::update_t msg{};
  msg.timestamp = r.utime;
  msg.prev_timestamp = r.prev_utime;
  const Eigen::Vector3d t = r.T_prev_curr.translation();
  Eigen::Quaterniond q(r.T_prev_curr.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  for (int i = 0; i < 3; ++i) msg.translation[i] = t[i];
  msg.rotation[0] = q.w();
  msg.rotation[1] = q.x();
  msg.rotation[2] = q.y();
  msg.rotation[3] = q.z();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) msg.covariance[i][j] = r.covariance(i, j);
  msg.estimate_status = r.status;
  return msg;
}

}  // namespace raymcl::vo
