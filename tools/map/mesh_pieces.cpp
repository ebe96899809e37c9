#include "mesh_pieces.hpp"

#include <vector>

#include "open3d_mesh.hpp"

namespace raymcl::map_tool {

PiecesRemoved remove_small_pieces(TriangleMesh& mesh, std::size_t min_triangles) {
  PiecesRemoved removed;
  if (min_triangles <= 1 || mesh.triangles.empty()) return removed;
  quiet_open3d();
  const auto [piece_of, piece_sizes, piece_areas] = to_open3d(mesh).ClusterConnectedTriangles();
  for (const std::size_t n : piece_sizes)
    if (n < min_triangles) {
      ++removed.pieces;
      removed.triangles += n;
    }
  if (removed.pieces == 0) return removed;
  // Keep the big pieces' triangles, then renumber the vertices they use (colours follow).
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size() - removed.triangles);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (piece_sizes[static_cast<std::size_t>(piece_of[t])] >= min_triangles)
      kept.push_back(mesh.triangles[t]);
  std::vector<int> new_index(mesh.vertices.size(), -1);
  TriangleMesh out;
  out.degenerate_dropped = mesh.degenerate_dropped;
  const bool coloured = mesh.colors.size() == mesh.vertices.size();
  for (Eigen::Vector3i& t : kept) {
    for (int k = 0; k < 3; ++k) {
      int& n = new_index[static_cast<std::size_t>(t[k])];
      if (n < 0) {
        n = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
        if (coloured) out.colors.push_back(mesh.colors[static_cast<std::size_t>(t[k])]);
      }
      t[k] = n;
    }
  }
  out.triangles = std::move(kept);
  mesh = std::move(out);
  return removed;
}

}  // namespace raymcl::map_tool
