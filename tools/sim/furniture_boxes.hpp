#pragma once
/// \file furniture_boxes.hpp
/// The furniture boxes of an extruded map (raymcl-map extrude --boxes LIST.yaml, maps/README.md)
/// found again in its mesh, so that a simulated world can have some of them displaced or
/// removed while the localizer keeps the map as it was. raymcl::add_box writes each box as its
/// own closed solid of 12 triangles on its 8 corners; those triangles are the box.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/triangle_mesh.hpp"

namespace raymcl::sim {

struct FurnitureBox {
  std::string name;                    ///< From the list ("boxes[i]" when unnamed).
  Eigen::AlignedBox3f box;             ///< Its corners (map frame).
  std::vector<std::size_t> triangles;  ///< Its triangles in the mesh.
  Eigen::Matrix<std::uint8_t, 3, 1> colour{140, 100, 60};  ///< Its vertex colour in the mesh.
  bool movable = false;  ///< Stands on the floor, is at most max_height tall, and neither rests
                         ///< on another box nor has one or the ceiling on it (a desk; not a door
                         ///< lintel, a pillar, or a cabinet with a television on it).
};

/// Reads the box list at `list_path` and finds each box in `map`'s mesh (triangles whose three
/// vertices lie within 1 mm of its corners, facing out of it). Throws std::runtime_error naming the
/// list and the box when a box is not in the mesh (the map was not extruded with this list).
std::vector<FurnitureBox> find_furniture_boxes(const Map& map, const std::string& list_path,
                                               double max_height_m);

/// `mesh` without the triangles marked in `drop` (same size as mesh.triangles); vertices kept.
TriangleMesh without_triangles(const TriangleMesh& mesh, const std::vector<char>& drop);

}  // namespace raymcl::sim
