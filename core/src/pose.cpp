#include "raymcl/pose.hpp"

#include <algorithm>
#include <cmath>

namespace raymcl {

Pose3d make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = translation;
  return T;
}

Eigen::Matrix3d rpy_to_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Pose3d make_pose_rpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Eigen::Vector3d rotation_to_rpy(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d R_body_optical() {
  // Columns: optical X (right) = body -Y, optical Y (down) = body -Z, optical Z (fwd) = body +X.
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

Pose3d default_T_body_cam() {
  Pose3d T = Pose3d::Identity();
  T.linear() = R_body_optical();
  return T;
}

double heading_of_axis(const Pose3d& T_map_frame, const Eigen::Vector3d& axis_frame) {
  const Eigen::Vector3d axis_map = T_map_frame.linear() * axis_frame;
  return std::atan2(axis_map.y(), axis_map.x());
}

double camera_yaw(const Pose3d& T_map_cam) {
  return heading_of_axis(T_map_cam, Eigen::Vector3d::UnitZ());
}

double body_heading(const Pose3d& T_map_body) {
  return heading_of_axis(T_map_body, Eigen::Vector3d::UnitX());
}

Matrix6d adjoint(const Pose3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  Eigen::Matrix3d t_cross;
  t_cross << 0, -t.z(), t.y(),  //
      t.z(), 0, -t.x(),         //
      -t.y(), t.x(), 0;
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = t_cross * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

Pose3d exp_twist(const Vector6d& twist) {
  Pose3d T = Pose3d::Identity();
  const Eigen::Vector3d w = twist.tail<3>();
  const double angle = w.norm();
  if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  T.translation() = twist.head<3>();
  return T;
}

Vector6d log_twist(const Pose3d& T) {
  Vector6d twist;
  const Eigen::AngleAxisd aa(T.linear());
  twist.head<3>() = T.translation();
  twist.tail<3>() = aa.angle() * aa.axis();
  return twist;
}

double wrap_angle(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (angle <= -M_PI) angle += 2.0 * M_PI;
  return angle;
}

}  // namespace raymcl
