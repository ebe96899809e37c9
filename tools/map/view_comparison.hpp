#pragma once
/// \file view_comparison.hpp
/// What simplifying a map changes for the localizer: the depth images ray-cast from sampled
/// camera poses (median and 95th percentile of the per-pixel difference) and the ray-casting
/// speed at the localizer's image size, on the original and the simplified mesh.
#include <cstdint>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::map_tool {

struct ViewSettings {
  std::size_t views = 60;   ///< Camera poses sampled.
  double distance_m = 2.0;  ///< A sampled camera looks at a surface point from this far.
  Intrinsics camera{160, 120, 131.25, 131.25, 79.5, 59.5};  ///< Depth images compared (a
                                                            ///< Kinect at a quarter size).
  float max_range_m = 8.0f;        ///< Rays end here (the localizer's d_max).
  int speed_width = 20;            ///< Likelihood image of the speed measurement (W×H rays per
  int speed_height = 15;           ///< particle, the localizer's default).
  std::size_t speed_casts = 2000;  ///< Particle images cast per round of the speed measurement
  double speed_seconds = 1.0;      ///< ... repeated until this much CPU time was spent (s).
  std::uint64_t seed = 1;          ///< Keys the sampling.
};

/// Camera poses that see the map: each looks at a random surface point from distance_m along
/// the point's normal tilted by up to about 30° (on whichever side the point is seen from,
/// nothing in between), its image level (x axis horizontal in the map's Z-up frame). Fewer than
/// settings.views when few such poses are found.
std::vector<Pose3d> sample_views(const Map& map, const ViewSettings& settings);

struct DepthDifference {
  double median_m = 0.0;   ///< Median |depth_a − depth_b| over pixels where both hit (m).
  double p95_m = 0.0;      ///< 95th percentile of the same.
  double one_sided = 0.0;  ///< Share of pixels hit in one mesh and missed in the other.
  std::size_t pixels = 0;  ///< Pixels where both hit.
};

/// Depth images of both maps from every pose, compared pixel by pixel.
DepthDifference compare_depth(const Map& a, const Map& b, const std::vector<Pose3d>& T_map_cams,
                              const ViewSettings& settings);

/// How fast a map ray-casts the localizer's image.
struct RayCastingSpeed {
  double mrays_per_s = 0.0;      ///< Millions of rays per second of wall time.
  double mrays_per_cpu_s = 0.0;  ///< ... per second of this process's CPU time: what the map
                                 ///< costs, steady on a machine other processes load too.
};

/// Casts the localizer's W×H image from the poses (cycled), in parallel over images as the
/// filter casts particles: rounds of speed_casts images until speed_seconds have passed (at
/// least one round, at most 100).
RayCastingSpeed ray_casting_speed(const Map& map, const std::vector<Pose3d>& T_map_cams,
                                  const ViewSettings& settings);

}  // namespace raymcl::map_tool
