#pragma once
/// \file map_slice.hpp
/// A horizontal cut through the mesh: the segments where its triangles cross the plane z = h,
/// i.e. the walls and furniture a camera at that height would see, as a floor plan. Shared by
/// raymcl-view (PNG pictures) and raymcl-web (the live view in a browser).
#include <Eigen/Core>
#include <vector>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl::tools {

struct Segment2 {
  Eigen::Vector2d a, b;  ///< Map x, y (m).
};

/// One segment per triangle that crosses z = height (triangles lying in the plane, or touching
/// it at a single vertex, give none).
std::vector<Segment2> slice_mesh(const TriangleMesh& mesh, double height);

}  // namespace raymcl::tools
