#include "sim_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "path_generator.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "walk_space.hpp"

namespace raymcl::sim {

namespace {

bool is_kidnap_frame(const Trajectory& t, std::size_t k) {
  return std::any_of(t.kidnaps.begin(), t.kidnaps.end(),
                     [&](const KidnapEvent& e) { return static_cast<std::size_t>(e.frame) == k; });
}

void add_length(Trajectory& t) {
  for (std::size_t k = 1; k < t.T_map_cam.size(); ++k)
    if (!is_kidnap_frame(t, k))
      t.length_m += (t.T_map_cam[k].translation() - t.T_map_cam[k - 1].translation()).norm();
}

}  // namespace

Pose3d seen_camera_motion(const Trajectory& t, std::size_t k) {
  if (!is_kidnap_frame(t, k)) return t.T_map_cam[k - 1].inverse() * t.T_map_cam[k];
  if (k < 2) return Pose3d::Identity();
  return t.T_map_cam[k - 2].inverse() * t.T_map_cam[k - 1];
}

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
  const Pose3d T_cam_body = o.platform.T_body_cam.inverse();
  for (const Pose3d& T : t.T_map_cam) t.T_map_body.push_back(T * T_cam_body);
  add_length(t);
  return t;
}

Trajectory generated_trajectory(const SimOptions& o, const Map& map) {
  GeneratedPath path;
  try {
    const WalkSpace space(map, o.path, o.platform);
    path = generate_path(space, o.path, o.platform, o.timing);
  } catch (const UsageError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(o.map.path + ": " + e.what());
  }
  Trajectory t;
  t.T_map_cam = std::move(path.T_map_cam);
  t.T_map_body = std::move(path.T_map_body);
  t.kidnaps = std::move(path.kidnaps);
  for (std::size_t k = 0; k < t.T_map_cam.size(); ++k)
    t.utimes.push_back(o.timing.start_utime +
                       static_cast<std::int64_t>(std::llround(k * 1e6 / o.timing.rate_hz)));
  add_length(t);
  return t;
}

}  // namespace raymcl::sim
