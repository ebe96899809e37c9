#pragma once
/// \file path_generator.hpp
/// Generated camera paths through a map's free space (SPEC §5 raymcl-sim): walk at constant
/// speed along straight clear segments between waypoints, turn in place at each waypoint, and
/// carry the camera by hand (HandheldWobble). Waypoints are random goals or a tour.
#include <cmath>
#include <cstdint>
#include <vector>

#include "frame_timing.hpp"
#include "free_space_planner.hpp"
#include "handheld_wobble.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

/// How a generated path chooses where to go.
enum class PathKind {
  kRandom,  ///< Random goals anywhere in the reachable free space.
  kTour,    ///< A loop through waypoints spread evenly over the reachable free space.
};

struct PathOptions {
  PathKind kind = PathKind::kRandom;  ///< --path random|tour (random).
  double length_m = 20.0;             ///< --length: walk length when no frame count is given (m).
  double speed_mps = 0.6;             ///< --speed: walking speed (m/s).
  double turn_rate_rad = M_PI / 3.0;  ///< --turn-rate: turning in place at waypoints (60 deg/s).
  double margin_m = 0.4;             ///< --margin: least horizontal clearance from any surface (m).
  double min_goal_distance_m = 2.0;  ///< Random goals at least this far away, where possible (m).
  WobbleOptions wobble;    ///< --wobble (scale 1) and --camera-height H1,H2 (1.0,1.8 m): the
                           ///< hand-held motion; its heights bound the camera and are the heights
                           ///< the free space is tested at. Its seed is replaced by `seed`.
  std::uint64_t seed = 1;  ///< Chooses the start, the goals and the wobble phases (--seed).
};

struct GeneratedPath {
  std::vector<Pose3d> T_map_cam;           ///< Camera optical frame in the map, one per frame.
  std::vector<Eigen::Vector2d> waypoints;  ///< The walk's corners (map x, y), in order.
  double length_m = 0.0;                   ///< Length of the planned walk (m); with frames > 0 it
                                           ///< may run on past the last frame.
};

/// Plans a path with `planner` and samples it at timing.rate_hz (timing.frames frames, or as many
/// as options.length_m takes). Throws std::runtime_error when the free space offers no clear walk.
GeneratedPath generate_path(const FreeSpacePlanner& planner, const FreeSpace& free_space,
                            const PathOptions& options, const FrameTiming& timing);

}  // namespace raymcl::sim
