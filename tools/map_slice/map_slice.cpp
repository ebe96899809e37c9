#include "map_slice.hpp"

namespace raymcl::tools {

std::vector<Segment2> slice_mesh(const TriangleMesh& mesh, double height) {
  std::vector<Segment2> segments;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    Eigen::Vector3d v[3];
    double d[3];
    for (int k = 0; k < 3; ++k) {
      v[k] = mesh.vertices[static_cast<std::size_t>(t[k])].cast<double>();
      d[k] = v[k].z() - height;
    }
    // Points where edges change side; a vertex exactly on the plane counts once, for the edge
    // that starts at it (so a triangle with one vertex on the plane and the others on both sides
    // yields that vertex and one edge crossing).
    Eigen::Vector2d points[3];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3;
      if (d[k] == 0.0) {
        points[n++] = v[k].head<2>();
      } else if ((d[k] < 0.0 && d[j] > 0.0) || (d[k] > 0.0 && d[j] < 0.0)) {
        const double s = d[k] / (d[k] - d[j]);
        points[n++] = (v[k] + s * (v[j] - v[k])).head<2>();
      }
    }
    if (n == 2 && (points[0] - points[1]).squaredNorm() > 0.0)
      segments.push_back({points[0], points[1]});
  }
  return segments;
}

}  // namespace raymcl::tools
