#include "depth_comparison.hpp"

#include <string>

#include "wire_pose.hpp"

namespace raymcl::web {

namespace {
RayCasterOptions cast_options(double d_max) {
  RayCasterOptions o;
  o.max_range = static_cast<float>(d_max);
  return o;
}
}  // namespace

DepthComparison::DepthComparison(const Map& map, const Intrinsics& intrinsics,
                                 const DecimationOptions& decimation, double d_min, double d_max,
                                 const Pose3d& T_body_cam)
    : camera_(intrinsics, decimation),
      caster_(map, camera_.rays(), cast_options(d_max)),
      d_min_(d_min),
      d_max_(d_max),
      T_body_cam_(T_body_cam) {}

std::optional<std::vector<float>> DepthComparison::measure(const service::DepthImage& frame,
                                                           Refusal& why) const {
  const Intrinsics& full = camera_.full();
  if (frame.width != full.width || frame.height != full.height ||
      frame.depth_mm.size() != static_cast<std::size_t>(full.width) * full.height) {
    why = {"wrong_size", "depth frame is " + std::to_string(frame.width) + "x" +
                             std::to_string(frame.height) + ", the config's camera is " +
                             std::to_string(full.width) + "x" + std::to_string(full.height)};
    return std::nullopt;
  }
  std::vector<float> depth_m;
  camera_.decimate(frame.depth_mm.data(), d_min_, d_max_, depth_m);
  return depth_m;
}

std::vector<float> DepthComparison::simulate(const Pose3d& T_map_body) const {
  std::vector<float> depth_m(static_cast<std::size_t>(camera_.pixel_count()));
  caster_.render(camera_pose(T_map_body, T_body_cam_), depth_m.data());
  return depth_m;
}

}  // namespace raymcl::web
