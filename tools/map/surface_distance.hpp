#pragma once
/// \file surface_distance.hpp
/// How far apart two surfaces are: points sampled uniformly by area on one mesh, and their
/// closest-point distances to the other (a uniform grid over the triangles). What `raymcl-map
/// simplify --max-error` bounds, and what the tests measure fused maps against their source with
/// (chamfer distance: the mean of both directions).
#include <cstdint>
#include <vector>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl::map_tool {

/// `count` points on the mesh, each triangle chosen with probability proportional to its area
/// and the point uniform in it, from RandomStream(seed). Empty for a mesh without area. With
/// `triangles`, the index of each point's triangle goes there.
std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, std::size_t count,
                                            std::uint64_t seed,
                                            std::vector<std::size_t>* triangles = nullptr);

/// The closest point of a triangle to p (Ericson, Real-Time Collision Detection, §5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Distances to one mesh, up to a cap: farther points report `max_distance` (what lies beyond is
/// "not there" for every use here, and the cap bounds the grid search).
class SurfaceDistance {
 public:
  /// Builds the grid (cells of about a typical triangle's size). Precondition: max_distance > 0,
  /// a non-empty mesh (else std::invalid_argument).
  SurfaceDistance(const TriangleMesh& mesh, double max_distance);
  /// min(distance from p to the surface, max_distance).
  double distance(const Eigen::Vector3d& p) const;
  /// distance() of every point, in parallel.
  std::vector<double> distances(const std::vector<Eigen::Vector3d>& points) const;
  double max_distance() const { return max_distance_; }

 private:
  std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) const;
  std::vector<Eigen::Vector3d> a_, b_, c_;  ///< Triangle corners.
  double max_distance_, cell_;
  Eigen::Vector3d origin_;
  Eigen::Array3i cells_;
  std::vector<std::int64_t> cell_start_;  ///< CSR: triangles of cell n at [start[n], start[n+1]).
  std::vector<std::uint32_t> cell_triangles_;
};

/// Summary of a set of distances.
struct DistanceStats {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};
DistanceStats distance_stats(std::vector<double> distances);

}  // namespace raymcl::map_tool
