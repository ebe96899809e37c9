#pragma once
/// \file mesh_pieces.hpp
/// Dropping the small connected pieces of a fused mesh: flying pixels at depth edges and
/// single noisy frames leave specks that no building has and that the localizer would ray-cast.
#include <cstddef>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl::map_tool {

struct PiecesRemoved {
  std::size_t pieces = 0;     ///< Connected pieces dropped.
  std::size_t triangles = 0;  ///< Their triangles.
};

/// Removes every piece of fewer than `min_triangles` triangles connected through shared edges
/// (Open3D's ClusterConnectedTriangles) and the vertices left unused. min_triangles <= 1 keeps all.
PiecesRemoved remove_small_pieces(TriangleMesh& mesh, std::size_t min_triangles);

}  // namespace raymcl::map_tool
