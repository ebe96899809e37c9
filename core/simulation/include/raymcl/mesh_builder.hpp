#pragma once
/// \file mesh_builder.hpp
/// Building synthetic maps: a 2D occupancy grid extruded into a 3D wall mesh (greedy-merged so
/// the triangle count follows the number of wall runs, not of pixels), and boxes for furniture.
/// I/O-free: reading map_server PGM/YAML files lives in tools/map.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl {

/// A 2D occupancy grid in the map's XY plane, values as in ROS nav_msgs/OccupancyGrid.
struct OccupancyGrid {
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;
  static constexpr std::int8_t kUnknown = -1;

  int width = 0;                                     ///< Cells along map x (default 0: set it).
  int height = 0;                                    ///< Cells along map y (default 0: set it).
  double resolution = 0.05;                          ///< Cell edge length, m (default 0.05).
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< Map x, y of cell (0, 0)'s outer corner
                                                     ///< (default 0, 0).
  double origin_yaw = 0.0;  ///< Grid rotation about `origin`, rad, as map_server's origin yaw
                            ///< (default 0).
  std::vector<std::int8_t> cells;  ///< Row-major, row 0 = bottom (smallest map y), column 0 =
                                   ///< smallest x; kFree/kOccupied/kUnknown (default empty).

  /// A grid of the given size with every cell set to `value`.
  static OccupancyGrid filled(int width, int height, double resolution, std::int8_t value);

  std::int8_t at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
  std::int8_t& at(int x, int y) { return cells[static_cast<std::size_t>(y) * width + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  /// Sets every cell of the rectangle [x0, x1) × [y0, y1) (clipped to the grid) to `value`.
  void fill(int x0, int y0, int x1, int y1, std::int8_t value);
};

/// How extrude_occupancy_grid builds the mesh. Unknown cells (and the outside of the grid) are
/// empty space with neither floor nor walls unless `unknown_is_occupied`; walls facing them are
/// still emitted, so occupied regions stay closed solids. Wall tops make the map look solid from
/// above (top-down views, a camera above the walls of a ceiling-less map). With `colors`,
/// vertices are not shared between surfaces of different kinds.
struct ExtrudeOptions {
  double wall_height = 2.5;  ///< Height of walls and ceiling above the floor, m (default 2.5).
  double floor_z = 0.0;      ///< Map z of the floor, m (default 0).
  bool floor = true;         ///< Floor (normal +z) over the free cells (default on).
  bool ceiling = true;       ///< Ceiling (normal -z) over the free cells (default on).
  bool wall_tops = true;     ///< Caps on occupied columns (normal +z) (default on).
  bool unknown_is_occupied = false;  ///< Unknown cells and the outside are solid (default off).
  bool colors = true;  ///< Per-vertex RGB by surface kind, for simulated RGB (default on).
  Eigen::Matrix<std::uint8_t, 3, 1> floor_color{150, 140, 125};    ///< Floor (default warm grey).
  Eigen::Matrix<std::uint8_t, 3, 1> wall_color{225, 220, 205};     ///< Walls (default off-white).
  Eigen::Matrix<std::uint8_t, 3, 1> ceiling_color{245, 245, 245};  ///< Ceiling (default white).
  Eigen::Matrix<std::uint8_t, 3, 1> top_color{90, 90, 90};  ///< Wall tops (default dark grey).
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
