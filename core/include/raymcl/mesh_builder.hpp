#pragma once
/// \file mesh_builder.hpp
/// Building synthetic maps: a 2D occupancy grid extruded into a 3D wall mesh (greedy-merged so
/// the triangle count follows the number of wall runs, not of pixels), and boxes for furniture.
/// I/O-free: reading map_server PGM/YAML files lives in tools/map.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "raymcl/mesh.hpp"

namespace raymcl {

/// A 2D occupancy grid in the map's XY plane, values as in ROS nav_msgs/OccupancyGrid.
struct OccupancyGrid {
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;
  static constexpr std::int8_t kUnknown = -1;

  int width = 0;                               ///< Cells along map x.
  int height = 0;                              ///< Cells along map y.
  double resolution = 0.05;                    ///< Cell edge length (m).
  /// Map (x, y) of the outer corner of cell (0, 0) (default 0, 0).
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double origin_yaw = 0.0;  ///< Rotation of the grid about `origin` (rad, map_server's origin yaw).
  /// Row-major, row 0 = bottom (smallest map y), column 0 = smallest map x; each value is one of
  /// kFree, kOccupied, kUnknown. Size width × height.
  std::vector<std::int8_t> cells;

  /// A grid of the given size with every cell set to `value`.
  static OccupancyGrid filled(int width, int height, double resolution, std::int8_t value);

  std::int8_t at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
  std::int8_t& at(int x, int y) { return cells[static_cast<std::size_t>(y) * width + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  /// Sets every cell of the rectangle [x0, x1) × [y0, y1) (clipped to the grid) to `value`.
  void fill(int x0, int y0, int x1, int y1, std::int8_t value);
};

struct ExtrudeOptions {
  double wall_height = 2.5;  ///< Height of walls and of the ceiling above the floor (m).
  double floor_z = 0.0;      ///< Map z of the floor (m).
  bool floor = true;         ///< Emit a floor (normal +z) over the free cells.
  bool ceiling = true;       ///< Emit a ceiling (normal -z) over the free cells at wall_height.
  /// Cap occupied columns at wall_height (normal +z), so the map looks solid from above
  /// (top-down views, a camera above the walls when there is no ceiling).
  bool wall_tops = true;
  /// Treat unknown cells (and the outside of the grid) as solid. Off: they are empty space with
  /// neither floor nor walls, so walls facing them are still emitted (closed solids).
  bool unknown_is_occupied = false;
  /// Give every vertex an RGB colour per surface kind (for simulated RGB images); vertices are
  /// then not shared between surfaces of different kinds.
  bool colors = true;
  Eigen::Matrix<std::uint8_t, 3, 1> floor_color{150, 140, 125};    ///< Floor (default warm grey).
  Eigen::Matrix<std::uint8_t, 3, 1> wall_color{225, 220, 205};     ///< Wall sides (default off-white).
  Eigen::Matrix<std::uint8_t, 3, 1> ceiling_color{245, 245, 245};  ///< Ceiling (default white).
  Eigen::Matrix<std::uint8_t, 3, 1> top_color{90, 90, 90};         ///< Wall tops (default dark grey).
};

/// Extrudes a grid into a wall mesh. Occupied cells become solid columns of wall_height; only
/// their faces towards non-occupied cells are emitted, merged along each straight run into one
/// quad. Floor, ceiling and wall tops are merged into maximal rectangles (greedy meshing). All
/// faces point into free space (floor +z, ceiling -z, walls away from the occupied cell).
/// Preconditions (else std::invalid_argument): width, height > 0, cells.size() == width·height,
/// resolution > 0, wall_height > 0, every cell one of kFree/kOccupied/kUnknown.
TriangleMesh extrude_occupancy_grid(const OccupancyGrid& grid, const ExtrudeOptions& options = {});

/// Default colour of boxes added by add_box (brown, furniture).
inline const Eigen::Matrix<std::uint8_t, 3, 1> kBoxColor{140, 100, 60};

/// Appends a closed box (8 vertices, 12 triangles) with outward normals: furniture, pillars.
/// Colours are added when the mesh has one per vertex (an empty mesh counts), so the mesh stays
/// consistent. Precondition: box.min() < box.max() on every axis (else std::invalid_argument).
void add_box(TriangleMesh& mesh, const Eigen::AlignedBox3f& box,
             const Eigen::Matrix<std::uint8_t, 3, 1>& color = kBoxColor);

/// A closed box room (12 triangles, no colours) with inward normals: floor +z, ceiling -z.
/// Precondition as add_box.
TriangleMesh make_box_room(const Eigen::AlignedBox3f& room);

}  // namespace raymcl
