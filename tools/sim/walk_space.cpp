#include "walk_space.hpp"

#include <algorithm>
#include <stdexcept>

#include "text_format.hpp"

namespace raymcl::sim {

namespace {

/// Lowest and highest height above the floor that must be clear.
std::pair<double, double> clear_heights(const PathOptions& path, const PlatformOptions& platform) {
  if (platform.kind == PlatformKind::kHandheld)
    return {path.wobble.height_min_m, path.wobble.height_max_m};
  const double camera = robot_camera_height(platform);
  return {std::min(platform.clearance_bottom_m, camera), camera + platform.clearance_headroom_m};
}

double walk_margin(const PathOptions& path, const PlatformOptions& platform) {
  return platform.kind == PlatformKind::kRobot ? path.margin_m + mount_reach(platform)
                                               : path.margin_m;
}

FreeSpace scan(const Map& map, const PathOptions& path, const PlatformOptions& platform) {
  FreeSpace free_space(map, walk_free_space_options(path, platform));
  if (!free_space.empty()) return free_space;
  const auto [low, high] = clear_heights(path, platform);
  if (platform.kind == PlatformKind::kHandheld)
    throw std::runtime_error(
        tools::format("no free space for a camera %.2f..%.2f m above a floor with %.2f m clearance "
                      "(--camera-height, --margin)",
                      low, high, walk_margin(path, platform)));
  throw std::runtime_error(tools::format(
      "no free space for a robot with its camera %.2f m above the floor (clear from %.2f to "
      "%.2f m) and %.2f m clearance (--mount, --body-height, --margin)",
      robot_camera_height(platform), low, high, walk_margin(path, platform)));
}

}  // namespace

FreeSpaceOptions walk_free_space_options(const PathOptions& path, const PlatformOptions& platform) {
  const auto [low, high] = clear_heights(path, platform);
  FreeSpaceOptions options;
  options.min_height = low;
  options.max_height = high;
  options.wall_margin = walk_margin(path, platform);
  options.max_floor_drop = std::max(options.max_floor_drop, low);
  return options;
}

ClearanceOptions walk_clearance_options(const PathOptions& path, const PlatformOptions& platform) {
  const auto [low, high] = clear_heights(path, platform);
  ClearanceOptions options;
  options.margin_m = walk_margin(path, platform);
  const double middle =
      platform.kind == PlatformKind::kRobot ? robot_camera_height(platform) : 0.5 * (low + high);
  options.heights_m = {low, middle, high};
  return options;
}

WalkSpace::WalkSpace(const Map& map, const PathOptions& path, const PlatformOptions& platform)
    : free_space_(scan(map, path, platform)),
      clearance_(map, free_space_, walk_clearance_options(path, platform)),
      planner_(free_space_, clearance_) {
  int best = 0;
  for (std::size_t i = 0; i < planner_.cells().size(); ++i)
    if (planner_.component_size(static_cast<int>(i)) > planner_.component_size(best))
      best = static_cast<int>(i);
  for (std::size_t i = 0; i < planner_.cells().size(); ++i)
    if (planner_.component(static_cast<int>(i)) == planner_.component(best))
      reachable_.push_back(static_cast<int>(i));
}

}  // namespace raymcl::sim
