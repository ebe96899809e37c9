#pragma once
/// \file sim_trajectory.hpp
/// The poses raymcl-sim renders, one per frame: read from a TUM file (resampled at --rate when
/// given) or generated through the map's free space.
#include <cstdint>
#include <vector>

#include "kidnap.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"
#include "sim_options.hpp"

namespace raymcl::sim {

struct Trajectory {
  std::vector<std::int64_t> utimes;  ///< Frame times (µs), strictly increasing.
  std::vector<Pose3d> T_map_cam;     ///< Camera optical frame in the map, one per frame.
  std::vector<Pose3d> T_map_body;    ///< Body in the map (GROUND_TRUTH), one per frame.
  std::vector<KidnapEvent> kidnaps;  ///< Jumps the VO does not see (generated walks only).
  double length_m = 0.0;             ///< Distance the camera travelled (m), jumps excluded.
};

/// The camera motion T_prev_curr from frame k − 1 to frame k (k ≥ 1) as a VO would see it: the
/// true motion, except across a kidnap, where the VO sees the camera go on as it moved in the
/// step before (identity when that is the first step) and not the jump.
Pose3d seen_camera_motion(const Trajectory& trajectory, std::size_t k);

/// The poses of options.trajectory_path: the file's own poses and times (at most
/// options.timing.frames), or with timing.rate_given resampled at that rate (slerp); bodies
/// behind the cameras by options.platform.T_body_cam. Throws
/// std::runtime_error naming the file when it cannot be read or its times do not increase.
Trajectory trajectory_from_tum(const SimOptions& options);

/// A walk generated through the free space of `map` (options.path, options.timing). Throws
/// std::runtime_error naming options.map.path when the map has no room for it.
Trajectory generated_trajectory(const SimOptions& options, const Map& map);

}  // namespace raymcl::sim
