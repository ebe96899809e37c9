#pragma once
/// \file path_generator.hpp
/// Generated walks through a map's free space (README.md "Programs" raymcl-sim): along straight
/// clear segments between waypoints (random goals or a tour), turning in place at each, kidnapped
/// at given times. A hand-held camera is carried with HandheldWobble and the body follows it; a
/// robot's body is level at a constant height, accelerates and brakes smoothly, and carries the
/// camera on its mount.
#include <cmath>
#include <cstdint>
#include <vector>

#include "frame_timing.hpp"
#include "handheld_wobble.hpp"
#include "kidnap.hpp"
#include "platform.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

class WalkSpace;

/// How a generated path chooses where to go.
enum class PathKind {
  kRandom,  ///< Random goals anywhere in the reachable free space.
  kTour,    ///< A loop through waypoints spread evenly over the reachable free space.
};

struct PathOptions {
  PathKind kind = PathKind::kRandom;  ///< --path random|tour (random).
  double length_m = 20.0;             ///< --length: walk length when no frame count is given (m).
  double speed_mps = 0.6;             ///< --speed: walking or driving speed (m/s).
  double turn_rate_rad = M_PI / 3.0;  ///< --turn-rate: turning in place at waypoints (60 deg/s).
  double margin_m = 0.4;  ///< --margin: least horizontal clearance of the camera from any
                          ///< surface (m).
  double min_goal_distance_m = 2.0;  ///< Random goals at least this far away, where possible (m).
  WobbleOptions wobble;    ///< --wobble (scale 1) and --camera-height H1,H2 (1.0,1.8 m): the
                           ///< hand-held motion; its heights bound the hand-held camera and are
                           ///< the heights its free space is tested at. Its seed is `seed`.
  KidnapOptions kidnap;    ///< --kidnap, --kidnap-distance (no kidnapping).
  std::uint64_t seed = 1;  ///< Chooses the start, the goals, the wobble phases and the kidnap
                           ///< landings (--seed).
};

struct GeneratedPath {
  std::vector<Pose3d> T_map_cam;           ///< Camera optical frame in the map, one per frame.
  std::vector<Pose3d> T_map_body;          ///< Body in the map, one per frame.
  std::vector<Eigen::Vector2d> waypoints;  ///< The walk's corners and landings (map x, y).
  std::vector<KidnapEvent> kidnaps;        ///< The jumps, in order.
  double length_m = 0.0;  ///< Length of the planned walk (m), jumps excluded; with frames > 0
                          ///< it may run on past the last frame.
};

/// Frame k = ceil(T · rate) is the first one after a kidnap at T seconds; the jump is placed
/// half a frame before it. Throws UsageError (naming --kidnap) for times before the second frame
/// or two kidnaps within one frame.
std::vector<int> kidnap_frames(const KidnapOptions& kidnap, double rate_hz);

/// Plans a walk in `space` and samples it at timing.rate_hz (timing.frames frames, or as many as
/// options.length_m takes). Throws std::runtime_error when the free space offers no clear walk
/// or no kidnap landing far enough, UsageError when the walk ends before a kidnap time.
GeneratedPath generate_path(const WalkSpace& space, const PathOptions& options,
                            const PlatformOptions& platform, const FrameTiming& timing);

}  // namespace raymcl::sim
