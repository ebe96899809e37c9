#pragma once
/// \file wire_pose.hpp
/// Which frame the poses on the bus are in, in one place. RAYMCL_ESTIMATE and RAYMCL_PARTICLES
/// carry the BODY pose T_map_body (body X forward, Y left, Z up; heading = yaw of body X), and
/// raymcl.init_t carries the camera optical pose (lcmtypes/raymcl_init_t.lcm). The page draws
/// what the messages carry; the camera is placed by the config's T_body_cam.
#include "raymcl/estimate_t.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::web {

/// The body pose of an estimate message (pos, orientation w x y z).
Pose3d estimate_body_pose(const raymcl::estimate_t& msg);

/// A level body (roll = pitch = 0) at (x, y, z) with heading yaw.
Pose3d level_body_pose(double x, double y, double z, double yaw);

/// The camera optical frame of a body pose: T_map_cam = T_map_body · T_body_cam.
Pose3d camera_pose(const Pose3d& T_map_body, const Pose3d& T_body_cam);

/// The pose a RAYMCL_INIT message carries for the body pose T_map_body: raymcl.init_t holds the
/// camera optical frame, so T_map_body · T_body_cam. The one place to change when init_t says
/// which frame its pose is in.
Pose3d init_wire_pose(const Pose3d& T_map_body, const Pose3d& T_body_cam);

}  // namespace raymcl::web
