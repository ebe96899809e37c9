#pragma once
/// \file ground_truth.hpp
/// The true body pose on GROUND_TRUTH (bot_core.pose_t, docs/lcm_interface.md): T_map_body, whose
/// camera is T_map_body · T_body_cam (platform.hpp).
#include <cstdint>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

/// Ground-truth messages for a whole trajectory: one per frame, utime = the frame's time, pos and
/// orientation (w, x, y, z) of the body, vel (map frame, m/s) and rotation_rate (body frame,
/// rad/s) by finite differences (backward; forward for the first frame), accel zero.
/// Preconditions: same sizes, strictly increasing times.
std::vector<bot_core::pose_t> ground_truth_messages(const std::vector<std::int64_t>& utimes,
                                                    const std::vector<Pose3d>& T_map_body);

}  // namespace raymcl::sim
