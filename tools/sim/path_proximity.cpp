#include "path_proximity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raymcl::sim {

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

PathProximity::PathProximity(const std::vector<std::vector<Eigen::Vector2d>>& pieces,
                             double reach_m)
    : cell_(reach_m) {
  if (!(reach_m > 0.0)) throw std::invalid_argument("PathProximity: reach must be positive");
  for (const auto& piece : pieces) {
    for (std::size_t i = 0; i < piece.size(); ++i) {
      // A lone point is a segment of zero length.
      if (i + 1 < piece.size() || piece.size() == 1)
        segments_.push_back({piece[i], piece[std::min(i + 1, piece.size() - 1)]});
    }
  }
  // Each segment goes into every bucket its bounding box touches; a query within reach then
  // finds it in the 3 × 3 buckets around the point.
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    const Eigen::Vector2d lo = segments_[s].a.cwiseMin(segments_[s].b) / cell_;
    const Eigen::Vector2d hi = segments_[s].a.cwiseMax(segments_[s].b) / cell_;
    for (auto col = static_cast<long long>(std::floor(lo.x()));
         col <= static_cast<long long>(std::floor(hi.x())); ++col)
      for (auto row = static_cast<long long>(std::floor(lo.y()));
           row <= static_cast<long long>(std::floor(hi.y())); ++row)
        buckets_[key(col, row)].push_back(static_cast<int>(s));
  }
}

double PathProximity::distance(const Eigen::Vector2d& p) const {
  const auto col = static_cast<long long>(std::floor(p.x() / cell_));
  const auto row = static_cast<long long>(std::floor(p.y() / cell_));
  double nearest = std::numeric_limits<double>::infinity();
  for (long long c = col - 1; c <= col + 1; ++c)
    for (long long r = row - 1; r <= row + 1; ++r) {
      const auto it = buckets_.find(key(c, r));
      if (it == buckets_.end()) continue;
      for (const int s : it->second)
        nearest = std::min(nearest, point_segment_distance(p, segments_[s].a, segments_[s].b));
    }
  return nearest <= cell_ ? nearest : std::numeric_limits<double>::infinity();
}

}  // namespace raymcl::sim
