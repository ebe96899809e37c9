#pragma once
/// \file kidnap.hpp
/// Kidnapping (docs/filter.md recovery: "a kidnapped camera must be found again"): at given times
/// the body is carried off to a random place of the free space, far away, facing any way, and the
/// walk goes on from there. The VO of that step does not see the jump (simulation.cpp).
#include <Eigen/Core>
#include <vector>

#include "free_space_planner.hpp"
#include "raymcl/random.hpp"

namespace raymcl::sim {

struct KidnapOptions {
  std::vector<double> times_s;   ///< --kidnap T[,T...] (repeatable): seconds after the first
                                 ///< frame, increasing (none).
  double min_distance_m = 10.0;  ///< --kidnap-distance: the body lands at least this far (m)
                                 ///< from where it was, horizontally (10).
};

/// One jump, as it shows in the frames.
struct KidnapEvent {
  int frame = 0;        ///< First frame at the new place (the jump is just before it).
  double time_s = 0.0;  ///< Time of the jump, seconds after the first frame.
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< Walk position just before (map x, y).
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< Walk position just after.
  double distance_m = 0.0;          ///< Horizontal body displacement from frame − 1 to frame (m).
  double heading_change_rad = 0.0;  ///< Body heading change over those frames, in (−π, π].
};

/// Where a kidnapped body lands: a cell and a heading.
struct KidnapTarget {
  int cell = -1;         ///< Index into planner.cells().
  double heading = 0.0;  ///< Heading of the walk on landing, uniform in [−π, π) (rad).
};

/// A cell drawn uniformly among `cells` whose centre lies at least min_distance_m from `from`,
/// and a uniform heading; both from `rng`. Throws std::runtime_error when no cell is that far.
KidnapTarget choose_kidnap_target(const FreeSpacePlanner& planner, const std::vector<int>& cells,
                                  const Eigen::Vector2d& from, double min_distance_m,
                                  RandomStream& rng);

}  // namespace raymcl::sim
