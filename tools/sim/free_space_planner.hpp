#pragma once
/// \file free_space_planner.hpp
/// Shortest walks through the free-space grid: A* over 8-connected free cells, kept towards the
/// middle of corridors, then shortened to straight segments that SegmentClearance accepts.
#include <Eigen/Core>
#include <vector>

#include "raymcl/free_space.hpp"
#include "segment_clearance.hpp"

namespace raymcl::sim {

class FreeSpacePlanner {
 public:
  /// Both references must outlive this object. Precondition: !free_space.empty().
  FreeSpacePlanner(const FreeSpace& free_space, const SegmentClearance& clearance);

  const std::vector<FreeCell>& cells() const { return free_space_.cells(); }
  /// Connected component of a cell (cells of one component reach each other).
  int component(int cell) const { return component_[static_cast<std::size_t>(cell)]; }
  /// Number of cells in a cell's component.
  std::size_t component_size(int cell) const {
    return component_sizes_[static_cast<std::size_t>(component(cell))];
  }
  /// Distance (m) from a cell centre to the nearest non-free cell (grid estimate).
  double wall_distance(int cell) const { return wall_distance_[static_cast<std::size_t>(cell)]; }
  Eigen::Vector2d centre(int cell) const;

  /// Waypoints (cell centres, map x, y) from cell `from` to cell `to`, the first being `from`
  /// and the last `to`, every consecutive pair clear; empty when there is no such walk.
  std::vector<Eigen::Vector2d> plan(int from, int to) const;

 private:
  int index(int col, int row) const { return grid_[static_cast<std::size_t>(row) * cols_ + col]; }

  const FreeSpace& free_space_;
  const SegmentClearance& clearance_;
  double cell_size_ = 0.25;
  double min_x_ = 0.0, min_y_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<int> grid_;       ///< Cell index or -1, cols_ × rows_.
  std::vector<int> col_, row_;  ///< Grid position of each cell.
  std::vector<int> component_;
  std::vector<std::size_t> component_sizes_;
  std::vector<double> wall_distance_;
};

}  // namespace raymcl::sim
