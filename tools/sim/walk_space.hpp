#pragma once
/// \file walk_space.hpp
/// Where a generated walk may go: the map's free space at the heights the platform occupies, the
/// straight-segment test and the planner over them, and the cells a walk can reach. A hand-held
/// camera is tested over its whole height range (--camera-height); a robot from the floor-level
/// clearance bottom to a little above its camera, with the margin widened by the mount's
/// horizontal offset so that the camera itself keeps the margin.
#include <vector>

#include "free_space_planner.hpp"
#include "path_generator.hpp"
#include "platform.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "segment_clearance.hpp"

namespace raymcl::sim {

/// The free-space scan of a walk (heights, margin; cell size and rays as FreeSpaceOptions').
FreeSpaceOptions walk_free_space_options(const PathOptions& path, const PlatformOptions& platform);
/// The segment test of a walk: the same margin, at the lowest, the camera's (robot) or middle
/// (hand-held), and the highest height of the scan.
ClearanceOptions walk_clearance_options(const PathOptions& path, const PlatformOptions& platform);

class WalkSpace {
 public:
  /// Scans `map` (which must outlive this object). Throws std::runtime_error (naming the flags to
  /// change) when no cell is free.
  WalkSpace(const Map& map, const PathOptions& path, const PlatformOptions& platform);
  WalkSpace(const WalkSpace&) = delete;
  WalkSpace& operator=(const WalkSpace&) = delete;

  const FreeSpace& free_space() const { return free_space_; }
  const SegmentClearance& clearance() const { return clearance_; }
  const FreeSpacePlanner& planner() const { return planner_; }
  /// The cells of the largest connected component: a walk reaches every one of them.
  const std::vector<int>& reachable_cells() const { return reachable_; }

 private:
  FreeSpace free_space_;
  SegmentClearance clearance_;
  FreeSpacePlanner planner_;
  std::vector<int> reachable_;
};

}  // namespace raymcl::sim
