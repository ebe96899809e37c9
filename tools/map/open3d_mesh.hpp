#pragma once
/// \file open3d_mesh.hpp
/// Private to the map tool's Open3D library: raymcl::TriangleMesh ↔ open3d::geometry::TriangleMesh
/// (float ↔ double vertices, 8-bit ↔ [0, 1] colours), and Open3D's logging kept quiet.
#include <open3d/geometry/TriangleMesh.h>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl::map_tool {

/// Open3D's form of a mesh (vertex colours when the mesh has them).
open3d::geometry::TriangleMesh to_open3d(const TriangleMesh& mesh);

/// The project's form: triangles with a repeated vertex index are dropped (counted in
/// degenerate_dropped), as marching cubes and edge collapses can leave them.
TriangleMesh from_open3d(const open3d::geometry::TriangleMesh& mesh);

/// Open3D prints warnings and progress on stdout; the tools speak for themselves (its errors
/// still arrive, as exceptions). Idempotent.
void quiet_open3d();

}  // namespace raymcl::map_tool
