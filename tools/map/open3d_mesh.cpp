#include "open3d_mesh.hpp"

#include <open3d/utility/Logging.h>

#include <algorithm>
#include <cmath>

namespace raymcl::map_tool {

open3d::geometry::TriangleMesh to_open3d(const TriangleMesh& mesh) {
  open3d::geometry::TriangleMesh out;
  out.vertices_.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) out.vertices_.push_back(v.cast<double>());
  out.triangles_.assign(mesh.triangles.begin(), mesh.triangles.end());
  if (mesh.colors.size() == mesh.vertices.size())
    for (const auto& c : mesh.colors) out.vertex_colors_.push_back(c.cast<double>() / 255.0);
  return out;
}

TriangleMesh from_open3d(const open3d::geometry::TriangleMesh& mesh) {
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices_.size());
  for (const auto& v : mesh.vertices_) out.vertices.push_back(v.cast<float>());
  out.triangles.reserve(mesh.triangles_.size());
  for (const auto& t : mesh.triangles_) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++out.degenerate_dropped;
      continue;
    }
    out.triangles.push_back(t);
  }
  if (mesh.HasVertexColors())
    for (const auto& c : mesh.vertex_colors_) {
      const Eigen::Vector3d scaled = (255.0 * c).array().round().min(255.0).max(0.0);
      out.colors.push_back(scaled.cast<std::uint8_t>());
    }
  return out;
}

void quiet_open3d() { open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error); }

}  // namespace raymcl::map_tool
