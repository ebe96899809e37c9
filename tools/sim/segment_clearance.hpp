#pragma once
/// \file segment_clearance.hpp
/// Whether a camera can move straight between two points of the floor plan: both the free-space
/// grid and ray casting must agree that it keeps its margin from every surface.
#include <Eigen/Core>
#include <vector>

#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"

namespace raymcl::sim {

struct ClearanceOptions {
  double margin_m = 0.4;  ///< Minimum horizontal distance from any surface (m).
  std::vector<double> heights_m{1.0, 1.4, 1.8};  ///< Heights above the floor tested (m): the
                                                 ///< camera's lowest, middle and highest.
  double max_floor_step_m = 0.1;  ///< Largest floor height change along one segment (m).
};

class SegmentClearance {
 public:
  /// Both references must outlive this object.
  SegmentClearance(const Map& map, const FreeSpace& free_space, const ClearanceOptions& options);

  /// True when the straight move from a to b (map x, y) stays in free cells over one floor
  /// (grid samples every quarter cell), rays swept along it at every height of heights_m, at
  /// lateral offsets 0, ±margin/2 and ±margin, hit nothing, and stations every
  /// half margin along it have nothing within the margin in 32 horizontal directions.
  bool clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  /// Distance (m) from p (map frame) to the nearest surface along `rays` horizontal directions,
  /// up to `range` (+infinity when nothing is that close).
  double horizontal_clearance(const Eigen::Vector3d& p, int rays, double range) const;

 private:
  const Map& map_;
  const FreeSpace& free_space_;
  ClearanceOptions options_;
};

}  // namespace raymcl::sim
