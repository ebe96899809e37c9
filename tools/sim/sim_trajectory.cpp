#include "sim_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "free_space_planner.hpp"
#include "path_generator.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "segment_clearance.hpp"

namespace raymcl::sim {

namespace {

void add_length(Trajectory& t) {
  for (std::size_t k = 1; k < t.T_map_cam.size(); ++k)
    t.length_m += (t.T_map_cam[k].translation() - t.T_map_cam[k - 1].translation()).norm();
}

}  // namespace

Trajectory trajectory_from_tum(const SimOptions& o) {
  const std::vector<service::StampedPose> poses = service::read_tum(o.trajectory_path);
  for (std::size_t i = 1; i < poses.size(); ++i)
    if (poses[i].utime <= poses[i - 1].utime)
      throw std::runtime_error(
          o.trajectory_path + ": timestamps must increase (line of t = " +
          service::format_tum_line(poses[i].utime, poses[i].T_map_cam).substr(0, 17) + ")");
  Trajectory t;
  const std::size_t cap =
      o.timing.frames > 0 ? static_cast<std::size_t>(o.timing.frames) : SIZE_MAX;
  if (o.timing.rate_given && !poses.empty()) {
    // Resampled at the sensor rate by interpolation (slerp) between the file's poses.
    const double step_us = 1e6 / o.timing.rate_hz;
    const std::int64_t first = poses.front().utime, last = poses.back().utime;
    for (std::size_t k = 0; t.utimes.size() < cap; ++k) {
      const std::int64_t utime = first + static_cast<std::int64_t>(std::llround(k * step_us));
      if (utime > last) break;
      Pose3d T = Pose3d::Identity();
      service::interpolate_pose(poses, utime, INT64_MAX, T);
      t.utimes.push_back(utime);
      t.T_map_cam.push_back(T);
    }
  } else {
    for (std::size_t k = 0; k < poses.size() && k < cap; ++k) {
      t.utimes.push_back(poses[k].utime);
      t.T_map_cam.push_back(poses[k].T_map_cam);
    }
  }
  add_length(t);
  return t;
}

Trajectory generated_trajectory(const SimOptions& o, const Map& map) {
  const WobbleOptions& heights = o.path.wobble;
  FreeSpaceOptions fs_options;
  fs_options.min_height = heights.height_min_m;
  fs_options.max_height = heights.height_max_m;
  fs_options.wall_margin = o.path.margin_m;
  fs_options.max_floor_drop = std::max(fs_options.max_floor_drop, heights.height_min_m);
  const FreeSpace free_space(map, fs_options);
  if (free_space.empty())
    throw std::runtime_error(
        o.map.path + ": no free space for a camera " + std::to_string(heights.height_min_m) + ".." +
        std::to_string(heights.height_max_m) + " m above a floor with " +
        std::to_string(o.path.margin_m) + " m clearance (--camera-height, --margin)");
  ClearanceOptions clearance_options;
  clearance_options.margin_m = o.path.margin_m;
  clearance_options.height_min_m = heights.height_min_m;
  clearance_options.height_max_m = heights.height_max_m;
  const SegmentClearance clearance(map, free_space, clearance_options);
  const FreeSpacePlanner planner(free_space, clearance);

  GeneratedPath path;
  try {
    path = generate_path(planner, free_space, o.path, o.timing);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(o.map.path + ": " + e.what());
  }
  Trajectory t;
  t.T_map_cam = std::move(path.T_map_cam);
  for (std::size_t k = 0; k < t.T_map_cam.size(); ++k)
    t.utimes.push_back(o.timing.start_utime +
                       static_cast<std::int64_t>(std::llround(k * 1e6 / o.timing.rate_hz)));
  add_length(t);
  return t;
}

}  // namespace raymcl::sim
