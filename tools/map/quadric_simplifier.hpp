#pragma once
/// \file quadric_simplifier.hpp
/// Fewer triangles for the same surface: quadric-error edge collapses (Garland & Heckbert 1997,
/// Open3D's SimplifyQuadricDecimation), to a triangle budget or to the fewest triangles whose
/// surface stays within an error bound of the original. See tools/map/README.md "simplify".
#include <cstddef>
#include <cstdint>

#include "raymcl/triangle_mesh.hpp"
#include "surface_distance.hpp"

namespace raymcl::map_tool {

struct SimplifySettings {
  std::size_t max_triangles = 0;    ///< --triangles: at most this many; 0 = no budget (then
                                    ///< max_error_m must be set).
  double max_error_m = 0.0;         ///< --max-error: the surface error (below) stays within this
                                    ///< (m); 0 = no bound. Only one of the two is used.
  double boundary_weight = 1000.0;  ///< Weight of the planes that hold open borders in place.
                                    ///< Fused meshes have many borders; at Open3D's 1 they erode
                                    ///< (tools/map/README.md "simplify" has the figures).
  std::size_t error_samples =
      100000;                     ///< Points sampled on each surface to measure the error
                                  ///< (the 99th percentile is steady to a few % with this many).
  double search_precision = 0.1;  ///< With max_error_m: the triangle count found is within this
                                  ///< fraction of the fewest that keep the bound.
  std::uint64_t seed = 1;         ///< Keys the surface sampling.
};

/// The distance between two surfaces, both ways, at sampled points (capped at `cap`).
struct SurfaceError {
  DistanceStats simplified_to_original;  ///< From points on the simplified surface.
  DistanceStats original_to_simplified;  ///< From points on the original.
  /// The error simplify bounds: the larger of the two 99th percentiles (the worst 1 % of the
  /// surface is allowed to be further off: slivers along open borders, single collapsed spikes).
  double p99() const { return std::max(simplified_to_original.p99, original_to_simplified.p99); }
};

/// Measures simplified versions of one original: its sample points and distance grid are made
/// once.
class SurfaceErrorMeter {
 public:
  /// `samples` points on each surface, from streams keyed by `seed`; distances capped at `cap`.
  SurfaceErrorMeter(const TriangleMesh& original, std::size_t samples, std::uint64_t seed,
                    double cap);
  SurfaceError measure(const TriangleMesh& simplified) const;

 private:
  std::size_t samples_;
  std::uint64_t seed_;
  double cap_;
  SurfaceDistance to_original_;
  std::vector<Eigen::Vector3d> on_original_;
};

struct SimplifyResult {
  TriangleMesh mesh;    ///< The simplified mesh.
  SurfaceError error;   ///< Its distance from the original.
  int decimations = 0;  ///< Decimation runs it took (1 for a budget; a search for an error bound).
};

/// Simplifies `mesh`. With a budget: one decimation to max_triangles (the input as it is when it
/// already fits). With an error bound: a bisection on the triangle count (log scale) for the
/// fewest whose p99 error stays within max_error_m. Throws std::invalid_argument for settings
/// with neither or both, and for an empty mesh.
SimplifyResult simplify_mesh(const TriangleMesh& mesh, const SimplifySettings& settings);

}  // namespace raymcl::map_tool
