#pragma once
/// \file init_request.hpp
/// The RAYMCL_INIT messages the page's tools publish: a pose set by click-and-drag (rviz's
/// "2D Pose Estimate") and a global initialisation.
#include <cstdint>

#include "raymcl/init_t.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::web {

/// A POSE request around the body pose T_map_body (converted by init_wire_pose), with the
/// configured spread (sigma all 0) and particle count (0).
raymcl::init_t pose_init_request(const Pose3d& T_map_body, const Pose3d& T_body_cam,
                                 std::int64_t utime);

/// A GLOBAL request at the configured heights and particle count (all 0).
raymcl::init_t global_init_request(std::int64_t utime);

}  // namespace raymcl::web
