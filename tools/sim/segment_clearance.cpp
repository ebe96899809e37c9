#include "segment_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raymcl::sim {

namespace {
// 32 directions: a wall corner can hide between rays by at most ~10 % of the margin.
constexpr int kStationRays = 32;
}  // namespace

SegmentClearance::SegmentClearance(const Map& map, const FreeSpace& free_space,
                                   const ClearanceOptions& options)
    : map_(map), free_space_(free_space), options_(options) {}

bool SegmentClearance::clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double floor_a = free_space_.floor_at(a.x(), a.y());
  const double floor_b = free_space_.floor_at(b.x(), b.y());
  if (std::isnan(floor_a) || std::isnan(floor_b)) return false;
  const Eigen::Vector2d ab = b - a;
  const double length = ab.norm();
  if (length == 0.0) return true;

  // The grid: every quarter cell along the way is free, on the same floor.
  const double step = 0.25 * free_space_.options().cell_size;
  const int samples = static_cast<int>(std::ceil(length / step));
  for (int i = 1; i < samples; ++i) {
    const Eigen::Vector2d p = a + ab * (static_cast<double>(i) / samples);
    const double floor = free_space_.floor_at(p.x(), p.y());
    if (std::isnan(floor) || std::abs(floor - floor_a) > options_.max_floor_step_m) return false;
  }
  if (std::abs(floor_b - floor_a) > options_.max_floor_step_m) return false;

  // Ray casting: a ribbon of rays swept along the segment, as wide as twice the margin.
  const Eigen::Vector2d side = Eigen::Vector2d(-ab.y(), ab.x()) / length;
  const std::vector<double>& heights = options_.heights_m;
  const double offsets[5] = {0.0, -0.5, 0.5, -1.0, 1.0};
  for (const double h : heights) {
    for (const double o : offsets) {
      const Eigen::Vector2d start = a + side * (o * options_.margin_m);
      const Eigen::Vector3f origin(static_cast<float>(start.x()), static_cast<float>(start.y()),
                                   static_cast<float>(floor_a + h));
      const Eigen::Vector3f direction(static_cast<float>(ab.x()), static_cast<float>(ab.y()),
                                      static_cast<float>(floor_b - floor_a));
      if (map_.occluded(origin, direction, 1.0f)) return false;
    }
  }

  // Stations along the way: nothing within the margin in any horizontal direction.
  if (options_.margin_m <= 0.0) return true;
  const int stations = static_cast<int>(std::ceil(length / std::max(0.1, 0.5 * options_.margin_m)));
  for (int i = 0; i <= stations; ++i) {
    const double s = static_cast<double>(i) / stations;
    const Eigen::Vector2d p = a + ab * s;
    for (const double h : heights) {
      const Eigen::Vector3d camera(p.x(), p.y(), floor_a + s * (floor_b - floor_a) + h);
      if (horizontal_clearance(camera, kStationRays, options_.margin_m) < options_.margin_m)
        return false;
    }
  }
  return true;
}

double SegmentClearance::horizontal_clearance(const Eigen::Vector3d& p, int rays,
                                              double range) const {
  double nearest = std::numeric_limits<double>::infinity();
  const Eigen::Vector3f origin = p.cast<float>();
  for (int j = 0; j < rays; ++j) {
    const double angle = 2.0 * M_PI * (j + 0.5) / rays;
    const Eigen::Vector3f d(static_cast<float>(std::cos(angle)),
                            static_cast<float>(std::sin(angle)), 0.f);
    nearest =
        std::min(nearest, static_cast<double>(map_.cast_ray(origin, d, static_cast<float>(range))));
  }
  return nearest;
}

}  // namespace raymcl::sim
