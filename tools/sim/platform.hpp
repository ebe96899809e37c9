#pragma once
/// \file platform.hpp
/// What carries the camera (docs/frames.md, §3: the filter's particles are body poses; a camera is
/// mounted on the body with T_body_cam). Hand-held: the camera moves as a person carries it and
/// the body follows it, T_map_body = T_map_cam · T_body_cam⁻¹. Robot: the body is level at a
/// constant height and moves smoothly in the plane; the camera rides on it,
/// T_map_cam = T_map_body · T_body_cam.
#include <array>

#include "raymcl/pose.hpp"

namespace raymcl::sim {

enum class PlatformKind {
  kHandheld,  ///< A walking person holds the camera (with HandheldWobble).
  kRobot,     ///< A wheeled robot: level body, constant height, no wobble.
};

/// T_body_cam from `xyz` (m) and `rpy_deg` (deg) exactly as the localizer config's
/// camera.T_body_cam {xyz, rpy_deg} composes it: translation xyz, rotation
/// rpy_to_rotation(roll, pitch, yaw) = Rz(yaw)·Ry(pitch)·Rx(roll), the whole rotation from the
/// camera optical frame to the body (so (-90, 0, -90) is the default mount, not (0, 0, 0)).
Pose3d mount_from_xyz_rpy_deg(const std::array<double, 6>& xyz_rpy_deg);

/// The inverse of mount_from_xyz_rpy_deg: xyz and rpy_deg of a mount (for reports; rpy_deg as
/// rotation_to_rpy gives it, so the same rotation but not always the same three numbers).
std::array<double, 6> mount_to_xyz_rpy_deg(const Pose3d& T_body_cam);

struct PlatformOptions {
  PlatformKind kind = PlatformKind::kHandheld;  ///< --platform handheld|robot (handheld).
  Pose3d T_body_cam = default_T_body_cam();     ///< --mount X,Y,Z,ROLL,PITCH,YAW (m, deg; the
                                                ///< config's convention; default 0,0,0,-90,0,-90).
  double body_height_m = 0.0;  ///< --body-height: robot body origin above the floor (m); default
                               ///< 0, the body on the floor like ROS base_footprint, so the camera
                               ///< height is the mount's Z.
  double accel_mps2 = 0.5;     ///< --accel A,W: robot acceleration and braking (m/s²; 0.5) ...
  double angular_accel_rad = 120.0 * M_PI / 180.0;  ///< ... and angular (rad/s²; 120 deg/s²).
  double clearance_bottom_m = 0.2;    ///< Robot: the free space is clear from this height above the
                                      ///< floor (m; 0.2: the robot's base, no driving under tables)
  double clearance_headroom_m = 0.1;  ///< ... to this much above the camera (m; 0.1).
};

/// Height of a robot's camera above the floor: body height plus the mount's Z (the body is level).
double robot_camera_height(const PlatformOptions& platform);

/// Horizontal distance of the camera from the body origin (m): the robot's walk keeps this much
/// more clearance from walls so that the camera keeps the margin.
double mount_reach(const PlatformOptions& platform);

}  // namespace raymcl::sim
