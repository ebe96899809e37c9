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
  double cell_size = 0.25;      ///< Grid resolution over map x, y (m).
  double min_height = 1.0;      ///< Lowest camera height above the floor that must be clear (m).
  double max_height = 1.8;      ///< Highest camera height above the floor that must be clear (m).
  double wall_margin = 0.3;     ///< Minimum horizontal clearance from any surface (m).
  int clearance_rays = 16;      ///< Horizontal rays per height tested for the margin.
  double max_floor_drop = 3.0;  ///< Reach of the downward floor probes from the lowest camera
                                ///< position (m); must be at least min_height.
};

/// One free cell: its centre and the floor height under it.
struct FreeCell {
  double x = 0.0;
  double y = 0.0;
  double floor_z = 0.0;
};

class FreeSpace {
 public:
  /// Scans the map's XY bounds on a grid (in parallel, deterministic). A cell is free when a
  /// vertical ray down its centre finds a near-horizontal floor (either winding: two-sided meshes
  /// report either twin) such that: nothing lies between the floor and max_height (+5 cm) above
  /// it; above that is a ceiling, or open sky with the camera still below the map's top; the floor
  /// is flat (±10 cm) at ±0.7·wall_margin around the centre (no wall tops, table edges); at camera
  /// heights min_height..max_height, `clearance_rays` horizontal rays find nothing nearer than
  /// wall_margin; and one-sided surfaces around the camera don't all show their backs (inside a
  /// solid). The highest floor that qualifies is the cell's floor.
  FreeSpace(const Map& map, const FreeSpaceOptions& options = {});

  const std::vector<FreeCell>& cells() const { return cells_; }
  bool empty() const { return cells_.empty(); }
  /// Free area (m²): cells × cell_size².
  double area() const;
  const FreeSpaceOptions& options() const { return options_; }

  /// A uniformly random free (x, y) with its floor height: a random cell, jittered within it.
  /// Precondition: !empty().
  FreeCell sample(RandomStream& rng) const;

  /// True when (x, y) lies in a free cell (camera heights floor+min_height .. floor+max_height
  /// above it are clear).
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
