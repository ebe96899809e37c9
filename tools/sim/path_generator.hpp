#pragma once
/// \file path_generator.hpp
/// Generated camera paths through a map's free space (SPEC §5 raymcl-sim): walk at constant
/// speed along straight clear segments between waypoints, turn in place at each waypoint, and
/// carry the camera by hand (HandheldWobble). Waypoints are random goals or a tour.
#include <cstdint>
#include <vector>

#include "free_space_planner.hpp"
#include "handheld_wobble.hpp"
#include "raymcl/pose.hpp"
#include "sim_options.hpp"

namespace raymcl::sim {

struct PathOptions {
  PathKind kind = PathKind::kRandom;  ///< Random goals or a tour.
  double length_m = 20.0;         ///< Path length when frames == 0 (m).
  int frames = 0;                 ///< Frames to produce; 0 = as many as length_m takes.
  double rate_hz = 10.0;          ///< Frame rate (Hz).
  double speed_mps = 0.6;         ///< Walking speed (m/s).
  double turn_rate_rad = 1.0;     ///< Turning rate at waypoints (rad/s).
  double min_goal_distance_m = 2.0;  ///< Random goals at least this far away, where possible (m).
  WobbleOptions wobble;           ///< Hand-held wobble (its heights bound the camera height; its
                                  ///< seed is replaced by `seed`).
  std::uint64_t seed = 1;         ///< Chooses the start, the goals and the wobble phases.
};

struct GeneratedPath {
  std::vector<Pose3d> T_map_cam;            ///< Camera optical frame in the map, one per frame.
  std::vector<Eigen::Vector2d> waypoints;   ///< The walk's corners (map x, y), in order.
  double length_m = 0.0;                    ///< Length of the planned walk (m); with frames > 0 it
                                            ///< may run on past the last frame.
};

/// Plans a path with `planner` and samples it at rate_hz. Throws std::runtime_error when the
/// free space offers no clear walk.
GeneratedPath generate_path(const FreeSpacePlanner& planner, const FreeSpace& free_space,
                            const PathOptions& options);

}  // namespace raymcl::sim
