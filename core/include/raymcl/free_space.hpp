#pragma once
/// \file free_space.hpp
/// Where a hand-held or robot-mounted camera can be: cells of the floor plan with floor below,
/// ceiling or open sky above, and clearance from walls. Used for global initialisation,
/// recovery and generated simulator paths.
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

struct FreeSpaceOptions {
  double cell_size = 0.25;     ///< Grid resolution over map x, y (m).
  double min_height = 1.0;     ///< Lowest camera height above the floor that must be clear (m).
  double max_height = 1.8;     ///< Highest camera height above the floor that must be clear (m).
  double wall_margin = 0.3;    ///< Minimum horizontal clearance from any surface (m).
  int clearance_rays = 16;     ///< Horizontal rays per height tested for the margin.
  double max_floor_drop = 3.0;  ///< A floor must be within this distance below min height (m).
};

/// One free cell: its centre and the floor height under it.
struct FreeCell {
  double x = 0.0;
  double y = 0.0;
  double floor_z = 0.0;
};

class FreeSpace {
 public:
  /// Scans the map's XY bounds on a grid. Walls are found with downward/upward/horizontal rays.
  FreeSpace(const Map& map, const FreeSpaceOptions& options = {});

  const std::vector<FreeCell>& cells() const { return cells_; }
  bool empty() const { return cells_.empty(); }
  /// Free area (m²): cells × cell_size².
  double area() const;
  const FreeSpaceOptions& options() const { return options_; }

  /// A uniformly random free (x, y) with its floor height: a random cell, jittered within it.
  /// Precondition: !empty().
  FreeCell sample(RandomStream& rng) const;

  /// True when (x, y) lies in a free cell and z is within [floor+min_height-tol, floor+max_height+tol].
  bool contains(double x, double y) const;
  /// Floor height under (x, y) if it is free; NaN otherwise.
  double floor_at(double x, double y) const;

 private:
  FreeSpaceOptions options_;
  std::vector<FreeCell> cells_;
  // Dense lookup over the bounds: index into cells_ or -1.
  std::vector<int> grid_;
  int grid_w_ = 0, grid_h_ = 0;
  double origin_x_ = 0.0, origin_y_ = 0.0;
};

}  // namespace raymcl
