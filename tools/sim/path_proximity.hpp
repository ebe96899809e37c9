#pragma once
/// \file path_proximity.hpp
/// How far a point of the floor plan is from the walk: the horizontal distance to the nearest
/// of its straight pieces (consecutive camera or body positions), so that obstacles added to the
/// world can be kept off the path. Segments are bucketed on a grid, so a query looks only at
/// the pieces near it.
#include <Eigen/Core>
#include <unordered_map>
#include <vector>

namespace raymcl::sim {

class PathProximity {
 public:
  /// `pieces`: polylines (map x, y); consecutive points of one polyline are joined, separate
  /// polylines are not (a kidnap breaks the walk). `reach_m`: the farthest distance queries need
  /// exactly; farther ones may report anything ≥ reach_m. Precondition: reach_m > 0.
  PathProximity(const std::vector<std::vector<Eigen::Vector2d>>& pieces, double reach_m);

  /// Distance (m) from p to the nearest segment, or +infinity when none lies within reach_m.
  double distance(const Eigen::Vector2d& p) const;

 private:
  struct Segment {
    Eigen::Vector2d a, b;
  };
  long long key(long long col, long long row) const { return col * 1'000'003LL + row; }

  double cell_ = 1.0;
  std::vector<Segment> segments_;
  std::unordered_map<long long, std::vector<int>> buckets_;
};

/// Distance from p to the segment ab.
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b);

}  // namespace raymcl::sim
