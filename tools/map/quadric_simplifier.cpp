#include "quadric_simplifier.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "open3d_mesh.hpp"

namespace raymcl::map_tool {

namespace {

TriangleMesh decimate(const open3d::geometry::TriangleMesh& mesh, std::size_t target,
                      double boundary_weight) {
  const auto simplified = mesh.SimplifyQuadricDecimation(
      static_cast<int>(std::min<std::size_t>(target, std::numeric_limits<int>::max())),
      std::numeric_limits<double>::infinity(), boundary_weight);
  simplified->RemoveUnreferencedVertices();
  return from_open3d(*simplified);
}

}  // namespace

SurfaceErrorMeter::SurfaceErrorMeter(const TriangleMesh& original, std::size_t samples,
                                     std::uint64_t seed, double cap)
    : samples_(samples),
      seed_(seed),
      cap_(cap),
      to_original_(original, cap),
      on_original_(sample_surface(original, samples, seed + 1)) {}

SurfaceError SurfaceErrorMeter::measure(const TriangleMesh& simplified) const {
  SurfaceError e;
  if (simplified.triangles.empty()) {
    // Nothing left: every point of the original is "beyond the cap" away.
    e.original_to_simplified = distance_stats(std::vector<double>(samples_, cap_));
    return e;
  }
  const SurfaceDistance to_simplified(simplified, cap_);
  e.simplified_to_original =
      distance_stats(to_original_.distances(sample_surface(simplified, samples_, seed_)));
  e.original_to_simplified = distance_stats(to_simplified.distances(on_original_));
  return e;
}

SimplifyResult simplify_mesh(const TriangleMesh& mesh, const SimplifySettings& s) {
  const bool budget = s.max_triangles > 0, bound = s.max_error_m > 0.0;
  if (budget == bound)
    throw std::invalid_argument("simplify: give a triangle budget or an error bound (one)");
  if (mesh.triangles.empty()) throw std::invalid_argument("simplify: the mesh has no triangles");
  quiet_open3d();
  const open3d::geometry::TriangleMesh input = to_open3d(mesh);
  // Distances beyond a few times the bound only say "too far"; the cap keeps the grid small.
  const double cap = bound ? 4.0 * s.max_error_m : 0.25;
  const SurfaceErrorMeter meter(mesh, s.error_samples, s.seed, cap);
  SimplifyResult result;
  if (budget) {
    result.mesh = mesh.triangles.size() <= s.max_triangles
                      ? mesh
                      : decimate(input, s.max_triangles, s.boundary_weight);
    result.decimations = mesh.triangles.size() <= s.max_triangles ? 0 : 1;
    result.error = meter.measure(result.mesh);
    return result;
  }
  // Bisection over log(triangle count): `fits` keeps the bound (the input itself does), `fails`
  // does not (or is the floor of 4 triangles).
  std::size_t fits = mesh.triangles.size(), fails = 4;
  TriangleMesh best = mesh;
  SurfaceError best_error;  // The input itself: no error.
  auto attempt = [&](std::size_t target) {
    TriangleMesh candidate = decimate(input, target, s.boundary_weight);
    ++result.decimations;
    const SurfaceError error = meter.measure(candidate);
    if (error.p99() <= s.max_error_m) {
      fits = std::min(target, std::max<std::size_t>(candidate.triangles.size(), 1));
      best = std::move(candidate);
      best_error = error;
      return true;
    }
    fails = target;
    return false;
  };
  if (fails < fits && !attempt(fails)) {
    while (static_cast<double>(fits) > (1.0 + s.search_precision) * static_cast<double>(fails) &&
           fits > fails + 1) {
      const auto middle = static_cast<std::size_t>(
          std::llround(std::sqrt(static_cast<double>(fits) * static_cast<double>(fails))));
      attempt(std::clamp(middle, fails + 1, fits - 1));
    }
  }
  result.mesh = std::move(best);
  result.error = best_error;
  return result;
}

}  // namespace raymcl::map_tool
