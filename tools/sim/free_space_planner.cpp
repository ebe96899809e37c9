#include "free_space_planner.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <stdexcept>

namespace raymcl::sim {

namespace {

constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
// Walking within this distance of a wall costs extra (up to kWallPenalty times the length), so
// walks keep to the middle of corridors and doorways, as people do.
constexpr double kWallComfort = 1.0;
constexpr double kWallPenalty = 2.0;
constexpr double kMaxFloorStep = 0.1;

}  // namespace

FreeSpacePlanner::FreeSpacePlanner(const FreeSpace& free_space, const SegmentClearance& clearance)
    : free_space_(free_space), clearance_(clearance), cell_size_(free_space.options().cell_size) {
  const auto& cells = free_space.cells();
  if (cells.empty()) throw std::invalid_argument("FreeSpacePlanner: no free space");
  min_x_ = std::numeric_limits<double>::infinity();
  min_y_ = min_x_;
  double max_x = -min_x_, max_y = -min_x_;
  for (const FreeCell& c : cells) {
    min_x_ = std::min(min_x_, c.x), max_x = std::max(max_x, c.x);
    min_y_ = std::min(min_y_, c.y), max_y = std::max(max_y, c.y);
  }
  cols_ = static_cast<int>(std::lround((max_x - min_x_) / cell_size_)) + 1;
  rows_ = static_cast<int>(std::lround((max_y - min_y_) / cell_size_)) + 1;
  grid_.assign(static_cast<std::size_t>(cols_) * rows_, -1);
  col_.resize(cells.size());
  row_.resize(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    col_[i] = static_cast<int>(std::lround((cells[i].x - min_x_) / cell_size_));
    row_[i] = static_cast<int>(std::lround((cells[i].y - min_y_) / cell_size_));
    grid_[static_cast<std::size_t>(row_[i]) * cols_ + col_[i]] = static_cast<int>(i);
  }

  // Neighbours that a walk may step between: free, on one floor, no corner cutting.
  const auto neighbour = [&](int cell, int k) -> int {
    const int c = col_[cell] + kDx[k], r = row_[cell] + kDy[k];
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return -1;
    const int n = index(c, r);
    if (n < 0 || std::abs(cells[n].floor_z - cells[cell].floor_z) > kMaxFloorStep) return -1;
    if (k >= 4 &&
        (index(col_[cell] + kDx[k], row_[cell]) < 0 || index(col_[cell], row_[cell] + kDy[k]) < 0))
      return -1;
    return n;
  };

  // Components by breadth-first search.
  component_.assign(cells.size(), -1);
  for (std::size_t seed = 0; seed < cells.size(); ++seed) {
    if (component_[seed] >= 0) continue;
    const int label = static_cast<int>(component_sizes_.size());
    std::size_t size = 0;
    std::deque<int> queue{static_cast<int>(seed)};
    component_[seed] = label;
    while (!queue.empty()) {
      const int cell = queue.front();
      queue.pop_front();
      ++size;
      for (int k = 0; k < 8; ++k) {
        const int n = neighbour(cell, k);
        if (n >= 0 && component_[n] < 0) {
          component_[n] = label;
          queue.push_back(n);
        }
      }
    }
    component_sizes_.push_back(size);
  }

  // Distance to the nearest non-free cell: multi-source Dijkstra over the 8-neighbour grid.
  wall_distance_.assign(cells.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (int k = 0; k < 8; ++k) {
      const int c = col_[i] + kDx[k], r = row_[i] + kDy[k];
      if (c < 0 || r < 0 || c >= cols_ || r >= rows_ || index(c, r) < 0) {
        const double d = (k < 4 ? 1.0 : M_SQRT2) * cell_size_;
        if (d < wall_distance_[i]) wall_distance_[i] = d;
      }
    }
    if (std::isfinite(wall_distance_[i])) open.push({wall_distance_[i], static_cast<int>(i)});
  }
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d > wall_distance_[cell]) continue;
    for (int k = 0; k < 8; ++k) {
      const int c = col_[cell] + kDx[k], r = row_[cell] + kDy[k];
      if (c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
      const int n = index(c, r);
      if (n < 0) continue;
      const double nd = d + (k < 4 ? 1.0 : M_SQRT2) * cell_size_;
      if (nd < wall_distance_[n]) {
        wall_distance_[n] = nd;
        open.push({nd, n});
      }
    }
  }
}

Eigen::Vector2d FreeSpacePlanner::centre(int cell) const {
  const FreeCell& c = free_space_.cells()[static_cast<std::size_t>(cell)];
  return {c.x, c.y};
}

std::vector<Eigen::Vector2d> FreeSpacePlanner::plan(int from, int to) const {
  const auto& cells = free_space_.cells();
  if (from < 0 || to < 0 || component(from) != component(to)) return {};
  if (from == to) return {centre(from)};

  // A* (Hart, Nilsson, Raphael 1968) with a wall-proximity surcharge; the Euclidean heuristic
  // stays admissible because the surcharge only adds cost.
  const std::size_t n = cells.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const Eigen::Vector2d goal = centre(to);
  cost[from] = 0.0;
  open.push({(centre(from) - goal).norm(), from});
  while (!open.empty()) {
    const int cell = open.top().second;
    open.pop();
    if (closed[cell]) continue;
    closed[cell] = 1;
    if (cell == to) break;
    for (int k = 0; k < 8; ++k) {
      const int c = col_[cell] + kDx[k], r = row_[cell] + kDy[k];
      if (c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
      const int next = index(c, r);
      if (next < 0 || closed[next] ||
          std::abs(cells[next].floor_z - cells[cell].floor_z) > kMaxFloorStep)
        continue;
      if (k >= 4 && (index(col_[cell] + kDx[k], row_[cell]) < 0 ||
                     index(col_[cell], row_[cell] + kDy[k]) < 0))
        continue;
      const double step = (k < 4 ? 1.0 : M_SQRT2) * cell_size_;
      const double closeness = std::max(0.0, 1.0 - wall_distance_[next] / kWallComfort);
      const double g = cost[cell] + step * (1.0 + kWallPenalty * closeness);
      if (g < cost[next]) {
        cost[next] = g;
        parent[next] = cell;
        open.push({g + (centre(next) - goal).norm(), next});
      }
    }
  }
  if (parent[to] < 0) return {};
  std::vector<int> chain;
  for (int cell = to; cell >= 0; cell = parent[cell]) chain.push_back(cell);
  std::reverse(chain.begin(), chain.end());

  // Shortcut: from each anchor, the farthest cell of the chain still reachable in a clear line.
  std::vector<Eigen::Vector2d> waypoints{centre(chain.front())};
  std::size_t anchor = 0;
  while (anchor + 1 < chain.size()) {
    if (!clearance_.clear(centre(chain[anchor]), centre(chain[anchor + 1]))) return {};
    std::size_t reach = anchor + 1;
    while (reach + 1 < chain.size() &&
           clearance_.clear(centre(chain[anchor]), centre(chain[reach + 1])))
      ++reach;
    waypoints.push_back(centre(chain[reach]));
    anchor = reach;
  }
  return waypoints;
}

}  // namespace raymcl::sim
