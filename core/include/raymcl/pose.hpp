#pragma once
/// \file pose.hpp
/// Rigid-body types and the few SE(3) helpers every module shares.
/// Frames follow docs/frames.md: map Z up; camera optical X right, Y down, Z forward.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace raymcl {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Pose3d =
    Eigen::Isometry3d;  ///< A rigid transform T_a_b (maps points of frame b into frame a).

/// Pose from a translation and a (w, x, y, z) quaternion (normalised here).
Pose3d make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

/// Pose from translation and roll, pitch, yaw (radians, extrinsic X then Y then Z: R = Rz·Ry·Rx).
Pose3d make_pose_rpy(double x, double y, double z, double roll, double pitch, double yaw);

/// Roll, pitch, yaw (radians) of a rotation, R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Vector3d rotation_to_rpy(const Eigen::Matrix3d& R);

/// Rotation from roll, pitch, yaw (radians), R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rpy_to_rotation(double roll, double pitch, double yaw);

/// The fixed rotation from the camera optical frame (X right, Y down, Z forward) to a body-style
/// frame (X forward, Y left, Z up): R_body_optical.
Eigen::Matrix3d R_body_optical();

/// The default camera mount (docs/frames.md): the optical frame at the body origin, looking along
/// body +X (rotation R_body_optical, no translation).
Pose3d default_T_body_cam();

/// Heading in the map of the direction `axis_frame` of a frame posed at T_map_frame: the yaw of
/// that direction projected on the map's XY plane, radians in (-pi, pi].
double heading_of_axis(const Pose3d& T_map_frame, const Eigen::Vector3d& axis_frame);

/// Heading of a camera optical frame in the map: the yaw of its viewing direction (optical +Z)
/// projected on the map's XY plane, radians in (-pi, pi].
double camera_yaw(const Pose3d& T_map_cam);

/// Heading of a body frame (X forward, Y left, Z up) in the map: the yaw of its X axis
/// projected on the map's XY plane, radians in (-pi, pi].
double body_heading(const Pose3d& T_map_body);

/// The adjoint of T for twists ordered (v, w): Ad_T = [R, [t]×R; 0, R]. A perturbation ξ on the
/// right of a pose expressed in frame b, T_a_b · exp(ξ), is Ad_{T_a_b} ξ in frame a; so a
/// covariance Σ_b of such a perturbation becomes Ad Σ_b Adᵀ (docs/frames.md).
Matrix6d adjoint(const Pose3d& T);

/// Exponential map of se(3) with the twist ordered (vx, vy, vz, wx, wy, wz); first-order coupling
/// is ignored (translation and rotation applied independently), which is what the noise model
/// needs.
Pose3d exp_twist(const Vector6d& twist);

/// Inverse of exp_twist: (translation, rotation vector) of a rigid transform.
Vector6d log_twist(const Pose3d& T);

/// Wraps an angle to (-pi, pi].
double wrap_angle(double angle);

}  // namespace raymcl
