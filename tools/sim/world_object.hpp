#pragma once
/// \file world_object.hpp
/// Things raymcl-sim adds to the world that the map does not have: people, tables, cabinets,
/// shelves, and boxes of the map's furniture put somewhere else. Each stands upright on the
/// floor, turned about the vertical by its yaw; its footprint is the rectangle it covers.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl::sim {

enum class ObjectKind {
  kPerson,    ///< An upright octagonal prism (an elliptic body outline), clothing colour.
  kTable,     ///< A top 4 cm thick on four 5 × 5 cm legs: a camera sees under it.
  kCabinet,   ///< A solid box.
  kShelf,     ///< A solid box, tall and shallow.
  kMovedBox,  ///< A box of the map's furniture list, displaced (the same size and colour).
};

/// "person", "table", "cabinet", "shelf" or "moved".
const char* object_kind_name(ObjectKind kind);

struct WorldObject {
  ObjectKind kind = ObjectKind::kCabinet;
  std::string name;  ///< The box's name for kMovedBox, else the kind's name.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< Footprint centre (map x, y).
  double floor_z = 0.0;                              ///< Height of the floor it stands on.
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< Width (its own x), depth (y), height (m).
  double yaw = 0.0;                                  ///< Turn of its own x from map x (rad).
  Eigen::Matrix<std::uint8_t, 3, 1> colour{140, 100, 60};  ///< Vertex colour.

  /// Footprint corners (map x, y), counter-clockwise.
  std::array<Eigen::Vector2d, 4> footprint() const;
  /// Radius of the circle around the centre that holds the footprint.
  double footprint_radius() const { return 0.5 * size.head<2>().norm(); }
};

/// Appends the object's closed, outward-facing triangles to `mesh` (with colours when the mesh
/// has them, as raymcl::add_box does).
void append_object(TriangleMesh& mesh, const WorldObject& object);

}  // namespace raymcl::sim
