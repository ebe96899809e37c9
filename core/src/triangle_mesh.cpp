#include "raymcl/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>

namespace raymcl {

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  if (vertices.empty())
    return Eigen::AlignedBox3f(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero());
  Eigen::AlignedBox3f box;  // Starts empty; each vertex extends it.
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::append(const TriangleMesh& other) {
  // An empty mesh is neutral: appending to it keeps the other's colours.
  const bool this_empty = vertices.empty();
  const bool keep_colors = (this_empty || colors.size() == vertices.size()) &&
                           !other.colors.empty() && other.colors.size() == other.vertices.size();
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t.array() + offset);
  if (keep_colors) {
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  } else {
    colors.clear();
  }
  degenerate_dropped += other.degenerate_dropped;
}

std::size_t TriangleMesh::drop_degenerate(float min_area) {
  const int n = static_cast<int>(vertices.size());
  const auto keep = [&](const Eigen::Vector3i& t) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= n) return false;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    // Double precision: float cross products of large map coordinates lose small triangles.
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d e1 = vertices[t[1]].cast<double>() - a;
    const Eigen::Vector3d e2 = vertices[t[2]].cast<double>() - a;
    const double area = 0.5 * e1.cross(e2).norm();
    return std::isfinite(area) && area >= static_cast<double>(min_area);
  };
  const auto old_size = triangles.size();
  triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                 [&](const Eigen::Vector3i& t) { return !keep(t); }),
                  triangles.end());
  const std::size_t dropped = old_size - triangles.size();
  degenerate_dropped += dropped;
  return dropped;
}

}  // namespace raymcl
