#include "path_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planar_walk.hpp"
#include "raymcl/random.hpp"
#include "sim_streams.hpp"
#include "text_format.hpp"
#include "usage_error.hpp"
#include "walk_space.hpp"

namespace raymcl::sim {

namespace {

constexpr int kGoalAttempts = 40;
// A tour spreads one waypoint per this much free area (m²), between kTourMin and kTourMax.
constexpr double kTourAreaPerWaypoint = 8.0;
constexpr int kTourMin = 3;
constexpr int kTourMax = 30;

int pick(const std::vector<int>& cells, RandomStream& rng) {
  return cells[std::min(cells.size() - 1, static_cast<std::size_t>(
                                              rng.uniform() * static_cast<double>(cells.size())))];
}

/// Tour waypoints: farthest-point sampling over roomy cells, visited in nearest-neighbour order.
std::vector<int> tour_waypoints(const FreeSpacePlanner& planner, const std::vector<int>& component,
                                int start, double cell_area) {
  double roomiest = 0.0;
  for (const int c : component) roomiest = std::max(roomiest, planner.wall_distance(c));
  const double roomy = std::min(0.75, 0.5 * roomiest);
  std::vector<int> candidates;
  for (const int c : component)
    if (planner.wall_distance(c) >= roomy) candidates.push_back(c);
  const int count =
      std::clamp(static_cast<int>(std::lround(component.size() * cell_area / kTourAreaPerWaypoint)),
                 kTourMin, kTourMax);
  std::vector<int> chosen{start};
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t best = 0;
    double best_distance = -1.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      nearest[i] = std::min(nearest[i],
                            (planner.centre(candidates[i]) - planner.centre(chosen.back())).norm());
      if (nearest[i] > best_distance) best_distance = nearest[i], best = i;
    }
    if (best_distance <= 1.0 && chosen.size() >= 2) break;  // The space is covered.
    if (best_distance <= 0.0) break;                        // Nothing left to choose.
    chosen.push_back(candidates[best]);
  }
  std::vector<int> order{start};
  std::vector<char> used(chosen.size(), 0);
  used[0] = 1;
  for (std::size_t n = 1; n < chosen.size(); ++n) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const double d = (planner.centre(chosen[i]) - planner.centre(order.back())).norm();
      if (!used[i] && d < best) best = d, next = i;
    }
    used[next] = 1;
    order.push_back(chosen[next]);
  }
  return order;
}

WalkLimits walk_limits(const PathOptions& options, const PlatformOptions& platform) {
  WalkLimits limits;
  limits.speed_mps = options.speed_mps;
  limits.turn_rate_rad = options.turn_rate_rad;
  if (platform.kind == PlatformKind::kRobot) {
    limits.accel_mps2 = platform.accel_mps2;
    limits.angular_accel_rad = platform.angular_accel_rad;
  }
  return limits;
}

/// Heading of a body's X axis projected on the map plane (rad).
double body_heading(const Pose3d& T_map_body) {
  return std::atan2(T_map_body.linear()(1, 0), T_map_body.linear()(0, 0));
}

/// Poses of the sampled walk: the hand-held camera with its wobble and the body behind it, or the
/// level robot body with the camera on its mount.
void place_platform(const std::vector<WalkPoint>& points, const PathOptions& options,
                    const PlatformOptions& platform, double rate_hz, GeneratedPath& path) {
  WobbleOptions wobble_options = options.wobble;
  wobble_options.seed = options.seed;
  const HandheldWobble wobble(wobble_options);
  const Pose3d T_cam_body = platform.T_body_cam.inverse();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const WalkPoint& p = points[k];
    Pose3d T_map_cam = Pose3d::Identity(), T_map_body = Pose3d::Identity();
    if (platform.kind == PlatformKind::kHandheld) {
      const Wobble w = wobble.at(static_cast<double>(k) / rate_hz);
      T_map_cam.linear() =
          rpy_to_rotation(w.roll, w.pitch, wrap_angle(p.heading + w.yaw)) * R_body_optical();
      T_map_cam.translation() =
          Eigen::Vector3d(p.position.x(), p.position.y(), p.floor_z + w.height_m);
      T_map_body = T_map_cam * T_cam_body;
    } else {
      // A rotation about Z alone, written out so that roll and pitch are exactly zero.
      const double c = std::cos(p.heading), s = std::sin(p.heading);
      T_map_body.linear() << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
      // The floor to the millimetre: the scan's float round-off (~1e-7 m) would otherwise make a
      // level floor look uneven, and the robot's height constant only nearly.
      const double floor_z = std::round(p.floor_z * 1000.0) / 1000.0;
      T_map_body.translation() =
          Eigen::Vector3d(p.position.x(), p.position.y(), floor_z + platform.body_height_m);
      T_map_cam = T_map_body * platform.T_body_cam;
    }
    path.T_map_cam.push_back(T_map_cam);
    path.T_map_body.push_back(T_map_body);
  }
}

}  // namespace

std::vector<int> kidnap_frames(const KidnapOptions& kidnap, double rate_hz) {
  std::vector<int> frames;
  for (const double t : kidnap.times_s) {
    const int k = static_cast<int>(std::ceil(t * rate_hz - 1e-9));
    if (!(t > 0.0) || k < 1)
      throw tools::UsageError(tools::format("--kidnap %g: must come after the first frame", t));
    if (!frames.empty() && k <= frames.back())
      throw tools::UsageError(
          tools::format("--kidnap %g: kidnap times must increase by at least one frame", t));
    frames.push_back(k);
  }
  return frames;
}

GeneratedPath generate_path(const WalkSpace& space, const PathOptions& options,
                            const PlatformOptions& platform, const FrameTiming& timing) {
  const FreeSpacePlanner& planner = space.planner();
  RandomStream rng(options.seed, 0, kPathStream, StreamPurpose::kSimulator);
  RandomStream kidnap_rng(options.seed, 0, kKidnapStream, StreamPurpose::kSimulator);
  const std::vector<int>& component = space.reachable_cells();
  if (component.size() < 2) throw std::runtime_error("the free space is too small for a walk");
  const std::vector<int> jump_frames = kidnap_frames(options.kidnap, timing.rate_hz);
  std::vector<double> jump_times;
  for (const int k : jump_frames) jump_times.push_back((k - 0.5) / timing.rate_hz);

  const int start = pick(component, rng);
  PlanarWalk walk(space.free_space(), walk_limits(options, platform), timing, options.length_m,
                  jump_times, planner.centre(start));
  // Landings far enough that the frames on either side of the jump (each up to half a frame of
  // walking away from it, and the body up to the mount's reach off the camera) are still at
  // least min_distance_m apart.
  const double landing_distance = options.kidnap.min_distance_m +
                                  options.speed_mps / timing.rate_hz +
                                  2.0 * platform.T_body_cam.translation().norm();
  int current = start;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> jumps;
  const auto land_if_kidnapped = [&] {
    if (!walk.interrupted()) return false;
    const KidnapTarget target =
        choose_kidnap_target(planner, component, walk.position(), landing_distance, kidnap_rng);
    jumps.push_back({walk.position(), planner.centre(target.cell)});
    walk.jump_to(planner.centre(target.cell), target.heading);
    current = target.cell;
    return true;
  };

  if (options.kind == PathKind::kRandom) {
    while (!walk.done()) {
      if (land_if_kidnapped()) continue;
      bool moved = false;
      for (int attempt = 0; attempt < kGoalAttempts && !moved; ++attempt) {
        const int goal = pick(component, rng);
        const double distance = (planner.centre(goal) - planner.centre(current)).norm();
        if (goal == current ||
            (distance < options.min_goal_distance_m && attempt < kGoalAttempts / 2))
          continue;
        const std::vector<Eigen::Vector2d> route = planner.plan(current, goal);
        if (route.size() < 2) continue;
        walk.go_along(route);
        current = goal;
        moved = true;
      }
      if (!moved)
        throw std::runtime_error("no clear walk through the free space (try a smaller --margin)");
    }
  } else {
    const double cell_area =
        space.free_space().options().cell_size * space.free_space().options().cell_size;
    const std::vector<int> stops = tour_waypoints(planner, component, start, cell_area);
    while (!walk.done()) {
      bool moved = false;
      for (std::size_t i = 1; i <= stops.size() && !walk.done(); ++i) {
        moved = land_if_kidnapped() || moved;
        const int goal = stops[i % stops.size()];  // ... and back to the start: a loop.
        const std::vector<Eigen::Vector2d> route = planner.plan(current, goal);
        if (route.size() < 2) continue;
        walk.go_along(route);
        current = goal;
        moved = true;
      }
      if (!moved)
        throw std::runtime_error("no clear tour through the free space (try a smaller --margin)");
    }
  }
  if (walk.jumps() < static_cast<int>(jump_frames.size()))
    throw tools::UsageError(tools::format(
        "--kidnap %g: the walk ends before it (%.1f s; use more --frames or a longer --length)",
        options.kidnap.times_s[static_cast<std::size_t>(walk.jumps())],
        walk.sample().size() / timing.rate_hz));

  GeneratedPath path;
  path.waypoints = walk.waypoints();
  path.length_m = walk.length();
  place_platform(walk.sample(), options, platform, timing.rate_hz, path);
  for (std::size_t j = 0; j < jump_frames.size(); ++j) {
    const int k = jump_frames[j];
    if (k >= static_cast<int>(path.T_map_body.size())) break;  // Jumped after the last frame.
    KidnapEvent event;
    event.frame = k;
    event.time_s = jump_times[j];
    event.from = jumps[j].first;
    event.to = jumps[j].second;
    const Pose3d& before = path.T_map_body[static_cast<std::size_t>(k - 1)];
    const Pose3d& after = path.T_map_body[static_cast<std::size_t>(k)];
    event.distance_m = (after.translation() - before.translation()).head<2>().norm();
    event.heading_change_rad = wrap_angle(body_heading(after) - body_heading(before));
    path.kidnaps.push_back(event);
  }
  return path;
}

}  // namespace raymcl::sim
