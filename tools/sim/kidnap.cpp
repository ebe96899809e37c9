#include "kidnap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "text_format.hpp"

namespace raymcl::sim {

KidnapTarget choose_kidnap_target(const FreeSpacePlanner& planner, const std::vector<int>& cells,
                                  const Eigen::Vector2d& from, double min_distance_m,
                                  RandomStream& rng) {
  std::vector<int> far;
  for (const int c : cells)
    if ((planner.centre(c) - from).norm() >= min_distance_m) far.push_back(c);
  if (far.empty())
    throw std::runtime_error(tools::format(
        "no free space %.1f m away from (%.2f, %.2f) to kidnap the camera to (--kidnap-distance)",
        min_distance_m, from.x(), from.y()));
  KidnapTarget target;
  const double u = rng.uniform();
  target.cell = far[std::min(far.size() - 1, static_cast<std::size_t>(u * far.size()))];
  target.heading = rng.uniform(-M_PI, M_PI);
  return target;
}

}  // namespace raymcl::sim
