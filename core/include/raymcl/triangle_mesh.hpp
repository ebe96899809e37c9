#pragma once
/// \file triangle_mesh.hpp
/// A triangle mesh in the map frame (metres, Z up): what the engine builds its Embree scene
/// from. Reading and writing files is raymcl::mesh_io's job (raymcl/mesh_io.hpp).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace raymcl {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;                  ///< Map frame, metres.
  std::vector<Eigen::Vector3i> triangles;                 ///< Indices into `vertices`, CCW.
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;  ///< Per-vertex RGB, empty when absent.
  std::size_t degenerate_dropped =
      0;  ///< Triangles removed by load/cleanup (zero area, bad index).

  /// Axis-aligned bounds; both zero for an empty mesh.
  Eigen::AlignedBox3f bounds() const;
  /// Appends another mesh (indices shifted). Colours are kept only if both have them.
  void append(const TriangleMesh& other);
  /// Removes triangles of (near-)zero area or with out-of-range indices; returns how many.
  std::size_t drop_degenerate(float min_area = 1e-10f);
};

}  // namespace raymcl
