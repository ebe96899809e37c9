#pragma once
/// \file map_view.hpp
/// The top-down picture of a run: the mesh cut at camera height, the free space a camera can be
/// in, the estimated and true trajectories, and the particle cloud of one frame, with a scale
/// bar and a legend (used by `make demo`).
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "particles_log.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::view {

struct MapViewOptions {
  int size = 1000;      ///< Larger image dimension (pixels).
  double height = NAN;  ///< Slice z in the map frame (m); NaN = the median camera z of the
                        ///< trajectories, or 1.4 m above the map's lowest point without any.
  std::string title;    ///< First line of the header.
};

struct MapViewData {
  const TriangleMesh* mesh = nullptr;          ///< Required.
  const FreeSpace* free_space = nullptr;       ///< Optional: shaded when given.
  std::vector<service::StampedPose> estimate;  ///< Estimated trajectory (may be empty).
  std::string estimate_label = "estimate";
  std::vector<service::StampedPose> truth;  ///< Ground truth (may be empty).
  std::string truth_label = "ground truth";
  std::optional<LoggedCloud> cloud;  ///< Particle cloud to draw.
  std::int64_t frame = -1;  ///< Frame to mark on the trajectories (-1: the cloud's, else the ends).
};

/// Slice height used for `data` under `options` (see MapViewOptions::height).
double slice_height(const MapViewData& data, const MapViewOptions& options);

/// Draws the picture; its larger dimension is options.size.
cv::Mat render_map_view(const MapViewData& data, const MapViewOptions& options);

}  // namespace raymcl::view
